#pragma once
// Simulation time: an integer count of nanoseconds. No floating-point time in the protocol;
// doubles appear only when a model needs a step length in seconds for its arithmetic.
#include <cstdint>

namespace cosim {

using SimTimeNs = std::int64_t;  ///< instant or duration in simulated nanoseconds
using Step = std::int64_t;       ///< index of a participant's own step (time = step * period)

constexpr SimTimeNs kNanosPerSecond = 1'000'000'000;

/// A duration in seconds, for model arithmetic only (never compared or accumulated as time).
constexpr double to_seconds(SimTimeNs ns) { return static_cast<double>(ns) / 1e9; }

/// The step of a producer with period `producer_period_ns` whose sample holds at `time_ns`
/// (zero-order hold: the latest producer step that is not later than `time_ns`).
constexpr Step held_step(SimTimeNs time_ns, SimTimeNs producer_period_ns) {
  return time_ns / producer_period_ns;
}

}  // namespace cosim
