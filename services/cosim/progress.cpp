#include "cosim/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace cosim {

bool stderr_is_terminal() {
  const char* term = std::getenv("TERM");
  return isatty(STDERR_FILENO) == 1 && (term == nullptr || std::strcmp(term, "dumb") != 0);
}

ProgressDisplay::ProgressDisplay(std::string label, SimTimeNs end_ns, SimTimeNs step_ns)
    : label_(std::move(label)), end_ns_(end_ns), step_ns_(step_ns), enabled_(stderr_is_terminal()) {}

ProgressDisplay::~ProgressDisplay() { finish(); }

void ProgressDisplay::update(SimTimeNs reached_ns) {
  if (!enabled_ || reached_ns < 0) return;
  const auto now = Clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double wall_s = std::chrono::duration<double>(now - start_).count();
  const double sim_s = to_seconds(reached_ns);
  const double steps_per_s = wall_s > 0 ? sim_s / to_seconds(step_ns_) / wall_s : 0.0;
  const double sim_per_wall = wall_s > 0 ? sim_s / wall_s : 0.0;
  const double left_s = sim_per_wall > 0 ? (to_seconds(end_ns_) - sim_s) / sim_per_wall : 0.0;
  std::fprintf(stderr,
               "\r\033[K%s: t = %.2f s of at most %.2f s, %.0f steps/s, at most %.0f s left",
               label_.c_str(), sim_s, to_seconds(end_ns_), steps_per_s, left_s);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressDisplay::finish() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace cosim
