// Helpers for slander tests: load .slc text written inline, make grids over [0,1]², run.
#pragma once

#include <memory>
#include <string>

#include "slander/debug.h"
#include "slander/grid.h"
#include "slander/program.h"
#include "slander/shading_engine.h"

namespace slander::test {

// Loads or fails the test with the diagnostics.
std::shared_ptr<const Program> load(const std::string& text, const std::string& name = "test.slc");
// Loads expecting failure; returns the diagnostics text.
std::string load_errors(const std::string& text, const std::string& name = "test.slc");
// A nu×nv grid with u,v,s,t over [0,1], du,dv set, P = (u, v, 0), N = Ng = (0,0,1), I = P - E.
std::unique_ptr<ShadingGrid> plane_grid(int nu, int nv);
// The complete example of docs/bytecode.md (the fenced block after "## Complete example"), or ""
// when the document has none.
std::string bytecode_doc_example();

}  // namespace slander::test
