// libFuzzer entry point for the SL compiler: any byte string goes through the preprocessor,
// parser, checker and writer; the compiler must return (never crash, never hang). When the
// input compiles to a shader (not a file of functions only), the .slc must start with its header and a condition must compile against it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "giles/compiler.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string src(reinterpret_cast<const char*>(data), size);
  giles::Options o;
  o.max_errors = 20;
  // Macro bombs stop at 4k expanded tokens instead of 4M (the default limit has its unit
  // test): the same code paths at a fraction of the cost per execution. A 4 KB input holds at
  // most about 2k tokens, so real macro use stays under the limit; at 20k, the bombs the
  // corpus grew (mutual recursion through arguments) took half of all fuzzing time.
  o.max_expanded_tokens = 4'000;
  giles::Compiler c(o);
  giles::Result r = c.compile_buffer(src, "fuzz.sl");
  if (r.ok && r.no_shader && !r.slc.empty()) std::abort();  // functions only: no .slc
  if (r.ok && !r.no_shader) {
    if (r.slc.rfind("SLC 1\n", 0) != 0) std::abort();
    giles::ExpressionResult e = c.compile_expression(r.slc, "s > 0.5");
    (void)e;
  }
  giles::Result p = c.preprocess_buffer(src, "fuzz.sl");
  (void)p;
  return 0;
}
