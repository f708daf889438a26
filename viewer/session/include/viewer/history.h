// Time travel: the session records, at every stop, where execution stood and the grids of every
// inspected and watched variable (all of the object's grids, with mask and raster positions).
// Memory is bounded: when the recorded bytes pass the limit the oldest stops are dropped. Going
// back shows a recorded stop (inspectors and overlay follow); going forward to the newest stop
// is the live state again.
#pragma once

#include <cstddef>
#include <deque>
#include <string>
#include <vector>

#include "viewer/grid_stats.h"
#include "viewer/grid_values.h"

namespace buffy::viewer {

struct RecordedVariable {
  std::string var;  // inspector variable or watch expression
  bool watch = false;
  std::vector<GridValues> grids;
  GridStats stats;
  std::string error;
};

struct RecordedStop {
  int number = 0;  // 1, 2, ... since the last reset (kept when older stops are dropped)
  std::string file;
  int line = 0;
  std::string status;  // stop reason name
  int reason = 0;      // the session's StopReason
  std::vector<std::string> stack;
  std::vector<std::string> stack_shaders;  // per stack entry: the shader it runs in
  std::vector<RecordedVariable> variables;
  std::size_t bytes() const;
};

class History {
 public:
  explicit History(std::size_t limit_bytes = std::size_t(256) << 20) : limit_(limit_bytes) {}
  void clear();
  // Adds the newest stop (and views it); drops the oldest while over the limit (never the newest).
  void record(RecordedStop stop);
  std::size_t size() const { return stops_.size(); }
  std::size_t bytes() const { return bytes_; }
  std::size_t limit() const { return limit_; }
  void set_limit(std::size_t bytes);
  int dropped() const { return dropped_; }
  // The stop being viewed: index into [0, size()); size()-1 is the newest (live).
  std::size_t index() const { return index_; }
  bool live() const { return stops_.empty() || index_ + 1 == stops_.size(); }
  bool back();     // one stop older; false at the oldest
  bool forward();  // one stop newer; false at the newest
  bool seek(std::size_t index);
  const RecordedStop* current() const { return stops_.empty() ? nullptr : &stops_[index_]; }
  const RecordedStop& at(std::size_t i) const { return stops_[i]; }
  // Replaces the newest stop's variables (an inspector added at the live stop is recorded there).
  void update_newest(std::vector<RecordedVariable> variables);

 private:
  std::deque<RecordedStop> stops_;
  std::size_t limit_;
  std::size_t bytes_ = 0;
  std::size_t index_ = 0;
  int dropped_ = 0;
};

}  // namespace buffy::viewer
