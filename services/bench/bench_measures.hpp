#pragma once
// One run of each kind the benchmark measures. Every DDS run gets its own domain from the
// context (domain_base .. domain_base + 29, in turn); each function throws
// std::runtime_error, naming the log file, when its run fails.
#include <map>
#include <string>

#include "bench/bench_process.hpp"
#include "bench/bench_stats.hpp"
#include "cosim/sim_time.hpp"

namespace cosim::bench {

inline constexpr int kBenchDomains = 30;

struct BenchContext {
  std::string cosim_binary;                      ///< the `cosim` CLI
  std::string node_binary;                       ///< cosim-bench-node
  std::string flat_scenario;                     ///< configs/paper/flat.yaml
  std::string work_dir;                          ///< scenarios, run folders, logs, step times
  std::map<std::string, std::string> child_env;  ///< for every process started (ProcessSpec)
  int domain_base = 200;
  int runs = 0;  ///< runs started so far (names their files and picks their domain)

  int next_domain() { return domain_base + runs % kBenchDomains; }
  /// A fresh file stem for the next run, "work_dir/NNN-tag".
  std::string next_stem(const std::string& tag);
  /// child_env with `extra`.
  std::map<std::string, std::string> env(std::map<std::string, std::string> extra = {}) const;
};

/// The raw limit: Fast DDS ping-pong between this process and a cosim-bench-node echo, with
/// the project's step-data QoS and a project type (VehicleKinematics). How each end learns
/// of a sample: a thread blocked in a wait set, or Fast DDS's receive thread itself (a
/// listener, one thread wake-up per hop fewer, and what the participants' hosts use).
enum class RttMode { wait_set, listener };
struct RttRun {
  Distribution round_trip_us;
  /// CPU (user + system, both processes, every thread) per measured round trip, µs.
  double cpu_us_per_round_trip = 0.0;
};
/// With `echoes` > 1, the fan-out round trip: each ping is read by that many echoes, each
/// answering on its own topic, and a round trip ends with the last answer. With two, it is
/// the raw form of a flat step's traffic (the vehicle's kinematics read by the motor and the
/// terrain, their two answers read by the vehicle): three writes and four deliveries.
RttRun measure_round_trip(BenchContext& context, int round_trips, int warmup, RttMode mode,
                          int echoes = 1);

/// The paper's flat floor at `period_ms` for every participant, to `max_time_s` without
/// stopping at rest, with `vehicles` vehicles (v0001, ...) and the logger on or off.
struct FlatScenario {
  double period_ms = 1.0;
  double max_time_s = 10.0;
  int vehicles = 1;
  bool logger = true;
  bool batched = false;  ///< `network.samples: batched`
  /// The scenario it starts from; "": the context's flat_scenario. Its FMUs (`fmu:`) are
  /// taken from `fmu_dir` (the build's exported FMUs) under their file names.
  std::string source;
  std::string fmu_dir;
};
/// Writes it beside the run's other files; returns its path.
std::string write_flat_scenario(const BenchContext& context, const FlatScenario& flat,
                                const std::string& stem);

/// `cosim run` of one scenario, timed by the vehicle's COSIM_STEP_TIMES record.
struct CosimRun {
  long steps = 0;
  double steps_per_s = 0.0;                 ///< (steps - 1) / (last completion - first completion)
  Distribution step_us;                     ///< intervals between consecutive step completions
  double to_first_step_s = 0.0;             ///< from fork/exec of `cosim run` to step 0 completed
  double command_s = 0.0;                   ///< the whole command
  long long recorded_rows = 0;              ///< rows of the four step tables (0: not recorded)
  double recorded_rows_per_s = 0.0;         ///< rows / (last write to run.db - step 0 began)
  std::map<std::string, MemoryUse> memory;  ///< when sampled
  /// CPU (user + system) of the whole command, the launcher and every participant, start-up
  /// included, s; and that per step, µs.
  double cpu_s = 0.0;
  double cpu_us_per_step = 0.0;
};
/// A `cosim run` of `flat` in the context's next domain, with the run id bench_run_id of it.
CosimRun run_cosim(BenchContext& context, const FlatScenario& flat, const std::string& mode,
                   bool sample_memory, const std::string& tag);
/// The run id (and DDS partition) of the run_cosim run in `domain`.
inline std::string bench_run_id(int domain) { return "bench-" + std::to_string(domain); }

/// What recording alone costs: the four step tables of `flat.vehicles` vehicles over
/// `steps` steps written straight into a Recorder (a run.db, as the logger writes it), in
/// this process, without DDS: the bound on what a logger can record.
struct RecorderRun {
  long long rows = 0;                ///< rows found in the recording afterwards
  double rows_per_s = 0.0;           ///< rows / (first row to the finished recording)
  double us_per_vehicle_step = 0.0;  ///< one vehicle's four rows of one step
};
RecorderRun measure_recorder(BenchContext& context, const FlatScenario& flat, long steps);

/// The benchmark federation (federation_participants.hpp): a hub and participants - 1
/// spokes as separate cosim-bench-node processes, admitted and started by this process.
struct FederationRun {
  long steps = 0;
  double steps_per_s = 0.0;
  Distribution step_us;  ///< the hub's step completion intervals
};
FederationRun run_federation(BenchContext& context, int participants, long steps);

}  // namespace cosim::bench
