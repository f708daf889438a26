// run_to_out_of_range (range_watch.h). The predicate runs before every instruction; it looks at
// the watched symbol only after an instruction that names it among its operands, so a run costs
// one symbol copy per write of the variable, not per instruction.
#include "range_watch.h"

#include <slander/builtin_rows.h>
#include <slander/debug.h>
#include <slander/opcodes.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "session_messages.h"

namespace buffy::viewer {

namespace {

std::string instruction_text(const slander::Program& p, int pc) {
  const slander::Instruction& in = p.code()[std::size_t(pc)];
  std::string out(slander::op_name(in.op));
  if (in.op == slander::Op::op_call && in.builtin >= 0)
    out += " " + slander::builtin_rows()[std::size_t(in.builtin)].id;
  for (int a : in.args)
    if (a >= 0 && a < int(p.symbols().size())) out += " " + p.symbols()[std::size_t(a)].name;
  return out;
}

// "x@half.2" -> "x"; temporaries stay as they are.
std::string source_name(const std::string& symbol) {
  if (symbol.empty() || symbol[0] == '$') return symbol;
  return symbol.substr(0, symbol.find_first_of("@."));
}

}  // namespace

RangeRun run_to_out_of_range(slander::Execution& x, const std::string& symbol, int index,
                             int component, float lo, float hi, const std::vector<float>& raster,
                             int grid) {
  RangeRun run;
  const slander::Program& prog = x.program();
  const int sym = prog.find_symbol(symbol);
  std::optional<slander::SymbolValues> base = x.values(symbol);
  if (sym < 0 || !base) {
    run.error = true;
    run.message = fmt::format("no variable '{}' in shader {}", source_name(symbol), prog.name());
    return run;
  }
  const int ncomp = base->type.ncomp();
  int element = 0, comp = component;
  if (index >= 0) {
    if (base->type.is_array())
      element = index;
    else if (ncomp == 3 && comp < 0)
      comp = index;
  }
  if (base->type.base == slander::BaseType::String ||
      element >= std::max(1, base->type.elements()) || comp >= ncomp) {
    run.error = true;
    run.message = fmt::format("'{}' cannot be range-checked", source_name(symbol));
    return run;
  }
  const int c0 = comp >= 0 ? comp : 0, c1 = comp >= 0 ? comp + 1 : ncomp;
  const int n = x.npoints();
  std::vector<int> points;
  // Points whose checked value changed since the last look and is now outside [lo, hi].
  auto check = [&](const slander::Execution& e, int written_pc) {
    if (written_pc < 0 || written_pc >= int(prog.code().size())) return false;
    const auto& args = prog.code()[std::size_t(written_pc)].args;
    if (std::find(args.begin(), args.end(), sym) == args.end()) return false;
    std::optional<slander::SymbolValues> now = e.values(symbol);
    if (!now) return false;
    points.clear();
    for (int i = 0; i < n; ++i) {
      const int p = now->npoints == 1 ? 0 : i;
      bool out = false;
      for (int c = c0; c < c1; ++c) {
        const float v = now->at(p, c, element), was = base->at(p, c, element);
        if (v != was && std::isfinite(v) && (v < lo || v > hi)) out = true;
      }
      if (out) points.push_back(i);
    }
    base = std::move(now);
    return !points.empty();
  };
  int last_pc = x.pc(), hit_pc = -1;
  const std::function<bool(const slander::Execution&)> pred = [&](const slander::Execution& e) {
    const int executed = last_pc;
    last_pc = e.pc();
    if (!check(e, executed)) return false;
    hit_pc = executed;
    return true;
  };
  const slander::StopReason r = x.run_until(pred);
  if (r == slander::StopReason::Error) {
    run.error = true;
    for (const auto& d : x.errors()) run.message += slander::format_diagnostic(d);
    trim_newlines(run.message);
    if (run.message.empty()) run.message = "the shader stopped with a runtime error";
    return run;
  }
  if (r == slander::StopReason::Finished && check(x, last_pc))
    hit_pc = last_pc;  // the last instruction
  run.breakpoint = r == slander::StopReason::Breakpoint;
  if (hit_pc < 0) return run;
  FaultInfo f;
  f.range = true;
  f.nan = false;
  f.lo = lo, f.hi = hi;
  f.grid = grid;
  const slander::CodeLocation loc = prog.location(hit_pc);
  f.file = loc.file >= 0 && loc.file < int(prog.files().size())
               ? prog.files()[std::size_t(loc.file)]
               : std::string();
  f.line = loc.line;
  f.pc = hit_pc;
  f.instruction = instruction_text(prog, hit_pc);
  f.variable = source_name(symbol);
  f.points = points;
  for (int p : points)
    if (std::size_t(p) * 2 + 1 < raster.size())
      f.raster.insert(f.raster.end(), {raster[std::size_t(p) * 2], raster[std::size_t(p) * 2 + 1]});
  PointValue value{f.variable, slander::type_name(base->type), {}};
  const int p0 = base->npoints == 1 ? 0 : points.front();
  for (int c = c0; c < c1; ++c) value.values.push_back(base->at(p0, c, element));
  f.operands.push_back(std::move(value));
  run.hit = std::move(f);
  return run;
}

}  // namespace buffy::viewer
