// User range checks (range_check.h): the counts, the session's commands and their state JSON.
#include "viewer/range_check.h"

#include <cmath>

#include "session_json.h"

namespace buffy::viewer {

std::size_t count_out_of_range(std::span<const GridValues* const> grids, DisplayRange range) {
  std::size_t count = 0;
  for (const GridValues* g : grids)
    for (int p = 0; p < g->npoints(); ++p) {
      if (!g->is_active(p)) continue;
      bool out = false;
      for (int c = 0; c < g->channels; ++c) {
        const float v = g->value(p, c);
        if (std::isfinite(v) && (v < range.lo || v > range.hi)) out = true;
      }
      count += out;
    }
  return count;
}

void add_range_state(const Inspector& in, nlohmann::json& out) {
  if (!in.range_check) return;
  out["range"] = {in.check.lo, in.check.hi};
  out["out_of_range"] = in.stats.out_of_range;
}

bool DebugSession::set_range_check(const std::string& var, float lo, float hi) {
  if (!(lo <= hi)) {
    report("range " + var + ": the range is empty (LO must not exceed HI)");
    return false;
  }
  Inspector& in = add_inspector(var);
  in.range_check = true;
  in.check = {lo, hi};
  refresh_inspectors();
  if (history_.live()) history_.update_newest(recorded_variables());
  const Inspector* now = find_inspector(var);
  if (now && !now->error.empty()) {
    report("range " + var + ": " + now->error);
    return false;
  }
  return true;
}

bool DebugSession::clear_range_check(const std::string& var) {
  Inspector* in = find_inspector(var);
  if (!in || !in->range_check) return false;
  in->range_check = false;
  in->stats.out_of_range = 0;
  return true;
}

bool DebugSession::run_to_range(const std::string& var) {
  const Inspector* in = find_inspector(var);
  if (!in || !in->range_check) {
    report("range: " + var + " has no range check (range VAR LO HI first)");
    return false;
  }
  if (!ready_to_run()) return false;
  if (!history_.live()) return history_seek(history_.size() - 1);
  if (stop_ == StopReason::Finished && !reset()) return false;
  const DisplayRange range = in->check;
  std::string error;
  const StopReason reason = engine_->run_to_range(var, range.lo, range.hi, breakpoints_, error);
  stop_ = reason;
  location_ = engine_->location();
  stack_ = engine_->call_stack();
  fault_ = reason == StopReason::Range ? engine_->fault() : std::nullopt;
  uninit_ = engine_->uninitialised_reads();
  refresh_inspectors();
  if (reason == StopReason::Error) {
    report(error.empty() ? "run to range failed" : error);
    return false;
  }
  record_stop();
  return true;
}

}  // namespace buffy::viewer
