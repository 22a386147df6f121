#pragma once
// `--mode in-process`: the same participant classes, driven by the same LockstepRunner,
// exchanging samples through memory instead of DDS. It is the reference that the
// distributed run must match bit for bit.
#include <functional>
#include <string>

#include "cosim/scenario.hpp"

namespace cosim {

/// Runs the scenario to its end and writes the recording to `db_path`.
/// Returns the final instant of the run. Throws on a deadlock (naming who waits for what).
/// `on_progress` (optional) is told the vehicle's sim time as it advances.
SimTimeNs run_in_process(const Scenario& scenario, const std::string& db_path,
                         double realtime_factor,
                         const std::function<void(SimTimeNs)>& on_progress = {});

}  // namespace cosim
