#pragma once
// A one-line progress display for `cosim run` on a terminal: sim time reached, steps per
// second, and an estimate of the time left. Silent when stderr is not a terminal, so CI
// logs stay clean.
#include <chrono>
#include <string>

#include "cosim/sim_time.hpp"

namespace cosim {

/// Whether stderr is a terminal that draws progress lines (not TERM=dumb).
bool stderr_is_terminal();

class ProgressDisplay {
 public:
  /// `end_ns`: the latest the run can end (it may end earlier, e.g. at rest).
  ProgressDisplay(std::string label, SimTimeNs end_ns, SimTimeNs step_ns);
  ~ProgressDisplay();
  bool enabled() const { return enabled_; }
  /// Redraws at most ten times a second.
  void update(SimTimeNs reached_ns);
  /// Clears the line.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  SimTimeNs end_ns_;
  SimTimeNs step_ns_;
  bool enabled_;
  bool drawn_ = false;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_{};
};

}  // namespace cosim
