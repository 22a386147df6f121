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

/// The paper's flat floor for `vehicles` vehicles, every role at `period_ms` (the motor at
/// `motor_period_ms`), for `max_time_s`, with `network:` = `network`.
std::string fleet_scenario(const std::string& dir, const std::string& name, int vehicles,
                           const std::string& network, double max_time_s,
                           const std::string& motor_keys = "period_ms: 1") {
  std::ostringstream ids;
  for (int i = 1; i <= vehicles; ++i) ids << (i > 1 ? ", " : "") << "ev" << i;
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << "scenario: " << name << "\nvehicles: [" << ids.str() << "]\n"
                      << "motor: { " << motor_keys
                      << ", max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }\n"
                      << R"(vehicle: { period_ms: 1 }
terrain: { period_ms: 1 }
drive: { cutoff_s: 0.05 }
end: { max_time_s: )" << max_time_s
                      << ", stop_when_at_rest: false }\n"
                      << (network.empty() ? "" : "network: " + network + "\n");
  return path;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Batched, AFleetLargerThanOneBatchRecordsWhatPerVehicleAndInProcessRecord) {
  const std::string dir = fresh_dir("batched-fleet");
  // 260 vehicles: each step of each topic is a full batch of 256 and one of 4.
  const std::string batched =
      fleet_scenario(dir, "batched", 260, "{ samples: batched }", 0.08);
  const std::string per_vehicle = fleet_scenario(dir, "per-vehicle", 260, "", 0.08);
  const ProcessResult b = run_cosim({"run", batched, "--out", dir + "/b", "--domain", "100"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const ProcessResult p = run_cosim({"run", per_vehicle, "--out", dir + "/p", "--domain", "101"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const ProcessResult i =
      run_cosim({"run", batched, "--out", dir + "/i", "--mode", "in-process"});
  ASSERT_EQ(i.exit_code, 0) << i.err;
  // Each of the four tables holds 81 steps of 260 vehicles.
  expect_tables_identical(dir + "/b/run.db", dir + "/i/run.db", 81 * 260 - 1);
  expect_tables_identical(dir + "/b/run.db", dir + "/p/run.db", 81 * 260 - 1);
  EXPECT_EQ(integrity_check(dir + "/b/run.db"), "ok");
}

TEST(Batched, ProducersAtDifferentPeriodsRecordWhatInProcessRecords) {
  // The motor at 1 ms, the vehicle and the terrain at 10 ms: the vehicle needs every tenth
  // motor step, and takes the others out of the batches and drops them.
  const std::string dir = fresh_dir("batched-multirate");
  const std::string scenario =
      fleet_scenario(dir, "multirate", 3, "{ samples: batched }", 0.5,
                     "model: dynamic, period_ms: 1, armature_inductance_h: 0.005");
  std::string text = read_text(scenario);
  for (const char* role : {"vehicle", "terrain"}) {
    const std::string from = std::string(role) + ": { period_ms: 1 }";
    text.replace(text.find(from), from.size(), std::string(role) + ": { period_ms: 10 }");
  }
  std::ofstream(scenario) << text;
  const ProcessResult d = run_cosim({"run", scenario, "--out", dir + "/d", "--domain", "102"});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const ProcessResult i =
      run_cosim({"run", scenario, "--out", dir + "/i", "--mode", "in-process"});
  ASSERT_EQ(i.exit_code, 0) << i.err;
  // 51 steps of 3 vehicles at 10 ms (501 in motor_state).
  expect_tables_identical(dir + "/d/run.db", dir + "/i/run.db", 51 * 3 - 1);
}

}  // namespace
}  // namespace cosim::testing
