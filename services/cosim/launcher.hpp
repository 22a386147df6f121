#pragma once
// `cosim run`: starts a scenario's processes, supervises them, and collects the results.
#include <map>
#include <string>
#include <vector>

#include "cosim/scenario.hpp"
#include "cosim/summary.hpp"

namespace cosim {

struct RunOptions {
  std::vector<std::string> scenario_paths;
  std::string out_dir;
  std::string mode = "distributed";  ///< or "in-process"
  int domain_id = -1;                ///< -1: chosen from the process id
  double realtime_factor = 0.0;
  std::string log_level = "info";
  std::string service_log_level = "warn";
  std::string run_id;  ///< "" : generated; external participants must be told it
  /// The run's participants meet in DDS's default partition instead of the run id's (for
  /// participants written before runs had partitions; such a run must have its domain to
  /// itself).
  bool default_partition = false;
  std::string
      secure_dir;  ///< `--secure DIR`: DDS-Security for every participant ("" : the scenario's)
};

/// Runs every scenario in turn; returns the exit code (host.hpp's ExitCode).
int run_scenarios(const RunOptions& options);

/// Runs one scenario as separate processes over DDS; returns the exit code. With
/// `scenario.security` enabled, every participant (and the launcher's own) joins under
/// DDS-Security; check_security_identities must have accepted the scenario.
/// Checks the DDS-Security identity of every participant the launcher would start for
/// `scenario` in `domain_id`, and its own (cosim-launcher); throws SecurityError.
void check_security_identities(const Scenario& scenario, int domain_id);

/// Runs `scenario` as supervised processes; `pids` (if given) gets the process id of each
/// participant started on this machine, by participant name.
int run_distributed(const Scenario& scenario, const std::string& db_path, const RunOptions& options,
                    int domain_id, std::map<std::string, long long>* pids = nullptr);

}  // namespace cosim
