#include "test_util.h"

#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace ribtest {

Result cat(std::string_view rib, const ribparse::ParseOptions& opts,
           const ribparse::WriterOptions& wopts, std::string_view name) {
  std::ostringstream os;
  ribparse::CollectingSink sink;
  Result r;
  {
    ribparse::RibWriter writer(os, wopts);
    ribparse::Parser parser(writer, sink, opts);
    parser.parse_string(rib, name);
    r.ok = parser.finish();
    r.errors = parser.error_count();
  }
  r.out = os.str();
  r.diags = sink.text();
  return r;
}

std::string gzip(std::string_view data) {
  z_stream zs{};
  deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&zs, uLong(data.size())) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = uInt(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = uInt(out.size());
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, std::string_view text) {
  std::ofstream f(path, std::ios::binary);
  f.write(text.data(), std::streamsize(text.size()));
}

std::string temp_dir(const std::string& tag) {
  namespace fs = std::filesystem;
  fs::path p = fs::temp_directory_path() /
               ("ribparse_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

}  // namespace ribtest
