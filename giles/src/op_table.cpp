// Decodes slander/opcodes.def's rows for giles (see op_table.h).
#include "op_table.h"

namespace giles {

namespace {
struct OpRow {
  const char* name;
  const char* sig;
  unsigned flags;
};

#define OP(name, sig, flags) {#name, sig, flags},
const OpRow kOps[] = {
#include "slander/opcodes.def"
};
#undef OP
}  // namespace

const std::map<std::string, std::string>& op_signatures() {
  static const std::map<std::string, std::string> m = [] {
    std::map<std::string, std::string> r;
    for (const OpRow& o : kOps) {
      std::string s;
      for (const char* p = o.sig; *p; ++p)
        if (*p != ' ') s += *p;
      r[o.name] = s;
    }
    return r;
  }();
  return m;
}

}  // namespace giles
