// `network.samples: batched`: a writer's samples of one advance travel as one DDS sample on
// `<topic>_batch`. The recordings must not change: the same tables, bit for bit, as per
// vehicle and in one process, for a fleet larger than one batch and for producers whose
// periods differ (a batch then carries steps nobody needs). Domains 100-103.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

/// The paper's flat floor for `vehicles` vehicles: the motor as `motor_keys` say, the
/// vehicle and the terrain at `period_ms`, for `max_time_s`, with `network:` = `network`.
struct Fleet {
  int vehicles;
  std::string network;
  double max_time_s;
  std::string motor_keys = "period_ms: 1";
  int period_ms = 1;
};
std::string fleet_scenario(const std::string& dir, const std::string& name, const Fleet& f) {
  std::ostringstream ids;
  for (int i = 1; i <= f.vehicles; ++i) ids << (i > 1 ? ", " : "") << "ev" << i;
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << "scenario: " << name << "\nvehicles: [" << ids.str() << "]\n"
                      << "motor: { " << f.motor_keys
                      << ", max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }\n"
                      << "vehicle: { period_ms: " << f.period_ms << " }\n"
                      << "terrain: { period_ms: " << f.period_ms << " }\n"
                      << "drive: { cutoff_s: 0.05 }\n"
                      << "end: { max_time_s: " << f.max_time_s << ", stop_when_at_rest: false }\n"
                      << (f.network.empty() ? "" : "network: " + f.network + "\n");
  return path;
}

/// `cosim run SCENARIO --out OUT EXTRA...`, which must succeed; returns OUT/run.db.
std::string run_ok(const std::string& scenario, const std::string& out,
                   const std::vector<std::string>& extra) {
  std::vector<std::string> args{"run", scenario, "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  const ProcessResult r = run_cosim(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out + "/run.db";
}

TEST(Batched, AFleetLargerThanOneBatchRecordsWhatPerVehicleAndInProcessRecord) {
  const std::string dir = fresh_dir("batched-fleet");
  // 260 vehicles: each step of each topic is a full batch of 256 and one of 4.
  const std::string batched = fleet_scenario(dir, "batched", {260, "{ samples: batched }", 0.08});
  const std::string per_vehicle = fleet_scenario(dir, "per-vehicle", {260, "", 0.08});
  const std::string b = run_ok(batched, dir + "/b", {"--domain", "100"});
  const std::string p = run_ok(per_vehicle, dir + "/p", {"--domain", "101"});
  const std::string i = run_ok(batched, dir + "/i", {"--mode", "in-process"});
  // Each of the four tables holds 81 steps of 260 vehicles.
  expect_tables_identical(b, i, 81 * 260 - 1);
  expect_tables_identical(b, p, 81 * 260 - 1);
  EXPECT_EQ(integrity_check(b), "ok");
}

TEST(Batched, ProducersAtDifferentPeriodsRecordWhatInProcessRecords) {
  // The motor at 1 ms, the vehicle and the terrain at 10 ms: the vehicle needs every tenth
  // motor step, and takes the others out of the batches and drops them.
  const std::string dir = fresh_dir("batched-multirate");
  const std::string scenario =
      fleet_scenario(dir, "multirate",
                     {3, "{ samples: batched }", 0.5,
                      "model: dynamic, period_ms: 1, armature_inductance_h: 0.005", 10});
  const std::string d = run_ok(scenario, dir + "/d", {"--domain", "102"});
  const std::string i = run_ok(scenario, dir + "/i", {"--mode", "in-process"});
  // 51 steps of 3 vehicles at 10 ms (501 in motor_state).
  expect_tables_identical(d, i, 51 * 3 - 1);
}

}  // namespace
}  // namespace cosim::testing
