#pragma once
// Opt-in wall-clock record of a participant's steps, for the benchmark (services/bench,
// deploy/run-bench.sh). When the environment variable COSIM_STEP_TIMES names a file,
// StepTimes wraps a participant: it stamps the wall clock when step 0 begins and when each
// step completes into a buffer allocated up front, and writes the file when destroyed.
// Otherwise participant() is the participant itself and nothing is recorded. Model code
// never sees the wall clock: only this wrapper, around the model's step, reads it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cosim/lockstep.hpp"

namespace cosim {

class StepTimes {
 public:
  static constexpr const char* kEnvironmentVariable = "COSIM_STEP_TIMES";

  /// Records to `path`, or to $COSIM_STEP_TIMES when `path` is null; "" records nothing.
  /// `last_step` sizes the buffer (steps beyond it are still recorded, with allocation).
  StepTimes(SteppedParticipant& participant, Step last_step, const char* path = nullptr);
  ~StepTimes();
  StepTimes(const StepTimes&) = delete;
  StepTimes& operator=(const StepTimes&) = delete;

  /// What to run: a recording wrapper, or the participant itself.
  SteppedParticipant& participant();
  bool recording() const { return recorder_ != nullptr; }

 private:
  class Recorder;
  SteppedParticipant& participant_;
  std::unique_ptr<Recorder> recorder_;
};

/// A file written by StepTimes. Times are CLOCK_REALTIME nanoseconds since the epoch, so
/// they compare across processes and with file modification times.
struct StepTimesRecord {
  std::string role;
  std::string name;
  SimTimeNs period_ns = 0;
  std::int64_t begin_ns = 0;               ///< when step 0 began (its phase A)
  std::vector<std::int64_t> completed_ns;  ///< [n]: when step n completed
};

/// Reads a file written by StepTimes; throws std::runtime_error naming the file.
StepTimesRecord read_step_times(const std::string& path);

/// CLOCK_REALTIME now, in nanoseconds since the epoch (the clock StepTimes uses).
std::int64_t wall_clock_ns();

}  // namespace cosim
