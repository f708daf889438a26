// Shared pieces of the built-in kernels: operand views of a `call` (dst first when the built-in
// has a result), the lib batch-argument adapters, derivative helpers over the grid and simple
// templated point-wise kernels.
#pragma once

#include <string>
#include <string_view>

#include "builtin_table.h"
#include "engine_ctx.h"
#include "kernel_util.h"
#include "kernels.h"
#include "lib/lib_common.h"

namespace slander::detail {

inline lib::FloatArg farg(const Exec& x, int sym, int comp = 0) {
  return {x.d(sym) + comp * x.cs(sym), x.v(sym) ? 1 : 0};
}
inline lib::TripleArg targ(const Exec& x, int sym, int elem = 0) {
  return {farg(x, sym, elem * 3), farg(x, sym, elem * 3 + 1), farg(x, sym, elem * 3 + 2)};
}
inline lib::Mask lmask(const Exec& x) { return x.all_on ? nullptr : x.mask; }
inline int npts(const Exec& x, int dst) { return x.v(dst) ? x.n : 1; }
inline lib::FaultSink fault_sink(Exec& x) {
  return [&x](std::string_view m) { report_once(x, std::string(m)); };
}
// String operand value at point i.
inline const std::string& sval(const Exec& x, int sym, int i = 0) {
  const auto& s = x.str[sym];
  return s[x.v(sym) ? i : 0];
}

// Du/Dv of a float array over the grid (forward differences, backward on the last row/column),
// divided by du/dv. src is one component array (varying); out receives n values.
void deriv_u(const Exec& x, const float* src, float* out);
void deriv_v(const Exec& x, const float* src, float* out);
const float* grid_du(const Exec& x);
const float* grid_dv(const Exec& x);

// Token/value list of a call: pairs from args[first] on. Calls f(name, value symbol).
template <class F>
void for_tokvals(const Exec& x, const Instruction& in, int first, F&& f) {
  for (int k = first; k + 1 < static_cast<int>(in.args.size()); k += 2) {
    int tok = in.args[k];
    if (x.sym(tok).type.base != BaseType::String) continue;
    f(sval(x, tok, 0), in.args[k + 1]);
  }
}

}  // namespace slander::detail
