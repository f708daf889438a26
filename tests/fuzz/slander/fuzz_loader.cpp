// Fuzz entry for the .slc loader: load arbitrary text; when it loads, also run it over a small
// grid with an instruction budget (a valid-but-odd program must not crash the VM either).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "slander/debug.h"
#include "slander/program.h"
#include "slander/shading_engine.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  slander::CollectingSink sink;
  auto prog = slander::load_slc_text(text, "fuzz.slc", sink);
  if (!prog) return 0;
  slander::ShadingGrid grid(4, 3);
  for (int i = 0; i < grid.npoints(); ++i) {
    grid.set(slander::Global::du, i, 0.25f);
    grid.set(slander::Global::dv, i, 0.5f);
    grid.set(slander::Global::s, i, (i % 4) / 3.0f);
    grid.set(slander::Global::P, i, (i % 4) / 3.0f, (i / 4) / 2.0f, 1.0f);
  }
  slander::ShadingEngine engine(nullptr, &sink);
  engine.set_instruction_budget(20000);
  slander::ShaderInstance inst(prog);
  slander::Execution ex(engine, grid, inst);
  ex.run();
  return 0;
}
