// The debugger's fault tracker (debug_faults.h).
#include "debug_faults.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "builtin_table.h"

namespace slander::detail {

namespace {

std::uint64_t total_faults(const Exec& x) {
  std::uint64_t t = 0;
  for (const SymFaults& f : x.faults) t += std::uint64_t(f.nan) + std::uint64_t(f.inf);
  return t;
}

bool tracked_type(const Symbol& s) { return s.type.base != BaseType::String && s.type.base != BaseType::Void; }

std::string instruction_text(const Program& p, const Instruction& in) {
  std::string out(op_name(in.op));
  if (in.op == Op::op_call && in.builtin >= 0) out += " " + builtin_rows()[in.builtin].id;
  for (int a : in.args)
    if (a >= 0 && a < static_cast<int>(p.symbols().size())) out += " " + p.symbols()[a].name;
  return out;
}

}  // namespace

std::vector<FaultTracker::Operand> FaultTracker::operands(const Program& p, const Instruction& in) {
  std::vector<Operand> out;
  const std::string_view sig = op_signature(in.op);
  std::size_t ai = 0;
  for (char c : sig) {
    if (c == ' ' || c == 's' || c == 'b') continue;
    if (c == '*') {
      // call: [dst] then the row's arguments ('?' = written); token/value lists are read.
      if (in.op == Op::op_call && in.builtin >= 0) {
        const BuiltinRow& row = builtin_rows()[in.builtin];
        if (row.has_result() && ai < in.args.size()) out.push_back({in.args[ai++], true});
        for (std::size_t f = 0; ai < in.args.size(); ++ai, ++f)
          out.push_back({in.args[ai], f < row.fixed.size() && row.fixed[f].output});
      } else {
        for (; ai < in.args.size(); ++ai) out.push_back({in.args[ai], false});
      }
      break;
    }
    if (ai >= in.args.size()) break;
    if (c == 'w' || c == 'm' || c == 'r') out.push_back({in.args[ai], c != 'r'});
    ++ai;
  }
  std::erase_if(out, [&](const Operand& o) {
    return o.sym < 0 || o.sym >= static_cast<int>(p.symbols().size()) || !tracked_type(p.symbols()[o.sym]);
  });
  return out;
}

void FaultTracker::reset(const Exec& x) {
  faults.clear();
  uninit.clear();
  pc_ = -1;
  assigned_.assign(x.prog ? x.prog->symbols().size() : 0, {});
  if (!x.prog) return;
  const auto& syms = x.prog->symbols();
  for (std::size_t s = 0; s < syms.size(); ++s)
    if (syms[s].kind == SymKind::Local && syms[s].varying && syms[s].values.empty())
      assigned_[s].assign(static_cast<std::size_t>(x.n), 0);  // tracked: starts unassigned
}

// Per point: 1 = NaN, 2 = ±Inf (in any component), 0 = finite; uniform values broadcast.
void FaultTracker::classify(const Exec& x, int sym, std::vector<std::uint8_t>& per_point) const {
  const Symbol& s = x.prog->symbols()[sym];
  const int comps = s.type.ncomp() * s.type.elements();
  const bool vary = x.v(sym);
  per_point.assign(static_cast<std::size_t>(x.n), 0);
  for (int i = 0; i < (vary ? x.n : 1); ++i) {
    std::uint8_t k = 0;
    for (int c = 0; c < comps; ++c) {
      const float f = x.d(sym)[c * x.cs(sym) + i];
      if (std::isnan(f)) k = 1;
      else if (std::isinf(f) && k == 0) k = 2;
    }
    if (!vary) std::fill(per_point.begin(), per_point.end(), k);
    else per_point[i] = k;
  }
}

void FaultTracker::before(const Exec& x) {
  pc_ = x.pc;
  const Instruction& in = x.prog->code()[x.pc];
  ops_ = operands(*x.prog, in);
  mask_.assign(static_cast<std::size_t>(x.n), 1);
  if (x.mask && !x.all_on) std::copy(x.mask, x.mask + x.n, mask_.begin());
  bad_before_.clear();
  read_bad_.assign(static_cast<std::size_t>(x.n), 0);
  std::vector<std::uint8_t> k;
  for (const Operand& o : ops_) {
    bad_before_.emplace_back();
    classify(x, o.sym, o.written ? bad_before_.back() : k);
    if (!o.written)
      for (int i = 0; i < x.n; ++i)
        if (k[i] && (read_bad_[i] == 0 || k[i] == 1)) read_bad_[i] = k[i];  // NaN wins over Inf
  }
  fault_total_ = total_faults(x);
  // Reads of varying locals at active points that never assigned them.
  for (const Operand& o : ops_) {
    if (o.written) continue;  // `m` operands (component/element stores) are not a use either
    const auto& as = assigned_[static_cast<std::size_t>(o.sym)];
    if (as.empty()) continue;
    int missing = 0;
    for (int i = 0; i < x.n; ++i) missing += mask_[i] && !as[i];
    if (missing == 0) continue;
    const bool seen = std::any_of(uninit.begin(), uninit.end(), [&](const UninitRead& u) {
      return u.pc == x.pc && u.symbol == x.prog->symbols()[o.sym].name;
    });
    if (!seen) uninit.push_back({x.pc, x.prog->location(x.pc), x.prog->symbols()[o.sym].name, missing});
  }
}

bool FaultTracker::after(const Exec& x) {
  if (pc_ < 0) return false;
  const int pc = pc_;
  pc_ = -1;
  const Program& p = *x.prog;
  const Instruction& in = p.code()[pc];
  FaultReport report;
  bool produced = false;
  for (std::size_t k = 0; k < ops_.size(); ++k) {
    const Operand& o = ops_[k];
    if (!o.written) continue;
    auto& as = assigned_[static_cast<std::size_t>(o.sym)];
    if (!as.empty())
      for (int i = 0; i < x.n; ++i) as[i] |= mask_[i];
    if (produced) continue;
    std::vector<std::uint8_t> now;
    classify(x, o.sym, now);
    // Produced here: NaN where no input was NaN, Inf where no input was NaN or Inf (a copy of
    // an input's NaN is not a new one; Inf - Inf is).
    std::vector<int> points;
    bool any_nan = false;
    for (int i = 0; i < x.n; ++i) {
      if (!mask_[i] || !now[i] || bad_before_[k][i] == now[i]) continue;
      const bool fresh = now[i] == 1 ? read_bad_[i] != 1 : read_bad_[i] == 0;
      if (!fresh) continue;
      points.push_back(i);
      any_nan |= now[i] == 1;
    }
    if (points.empty()) continue;
    produced = true;
    report.symbol = p.symbols()[o.sym].name;
    report.nan = any_nan;
    report.points = std::move(points);
  }
  const std::uint64_t total = total_faults(x);
  if (!produced && total > fault_total_) {
    produced = true;
    report.zeroed = static_cast<int>(total - fault_total_);
    report.nan = true;
    for (const Operand& o : ops_)
      if (o.written) report.symbol = p.symbols()[o.sym].name;
  }
  if (!produced) return false;
  report.pc = pc;
  report.location = p.location(pc);
  report.instruction = instruction_text(p, in);
  const int at = report.points.empty() ? 0 : report.points.front();
  for (const Operand& o : ops_) {
    if (o.written) continue;
    const Symbol& s = p.symbols()[o.sym];
    FaultReport::Operand op{s.name, {}};
    if (!s.type.is_array() && s.type.ncomp() <= 3) {
      const int i = x.v(o.sym) ? at : 0;
      for (int c = 0; c < s.type.ncomp(); ++c) op.value.push_back(x.d(o.sym)[c * x.cs(o.sym) + i]);
    }
    report.operands.push_back(std::move(op));
  }
  faults.push_back(std::move(report));
  return true;
}

}  // namespace slander::detail
