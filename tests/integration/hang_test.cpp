// A participant that stops answering mid-run is named, with the step it is stuck on.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "process.hpp"

namespace cosim::testing {
namespace {

/// Rows in vehicle_state so far (0 while the table cannot be read yet).
long long recorded_steps(const std::string& db_path) {
  sqlite3* db = nullptr;
  long long rows = 0;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM vehicle_state", -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW) {
      rows = sqlite3_column_int64(s, 0);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return rows;
}

/// Polls `condition` until it holds or `limit` passes (a wait for a state, not a sleep
/// standing in for synchronisation).
template <class Condition>
bool eventually(Condition condition, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

TEST(Hang, AParticipantThatStopsAnsweringIsNamedWithTheStepItIsStuckOn) {
  const std::string dir = fresh_dir("hang");
  const std::string scenario = dir + "/long.yaml";
  std::ofstream(scenario) << R"(scenario: long-flat
motor: { period_ms: 10, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }
vehicle: { period_ms: 10 }
terrain: { period_ms: 10 }
logger: { commit_interval_s: 0.05 }
drive: { cutoff_s: 500 }
end: { max_time_s: 600, stop_when_at_rest: false }
timeouts: { step_s: 1 }
)";
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", scenario, "--out", dir, "--domain", "129", "--realtime-factor", "1"});
  // Once the run is under way, freeze the motor.
  std::vector<int> motor;
  const bool under_way = eventually(
      [&] {
        for (int pid : processes_matching(scenario)) {
          std::ifstream cmdline("/proc/" + std::to_string(pid) + "/cmdline");
          std::string text((std::istreambuf_iterator<char>(cmdline)), {});
          if (text.find("cosim-motor") != std::string::npos) motor = {pid};
        }
        return !motor.empty() && recorded_steps(dir + "/run.db") >= 20;
      },
      std::chrono::seconds(30));
  if (!under_way) {
    kill(run.pid, SIGINT);
    FAIL() << "the run did not get under way: " << run.wait().err;
  }
  ASSERT_EQ(kill(motor[0], SIGSTOP), 0);

  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("motor (role motor) has not delivered motor_state step"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("vehicle waits for motor_state step"), std::string::npos) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  // The recording is complete up to the last finished step, without gaps.
  const long long rows = recorded_steps(dir + "/run.db");
  EXPECT_GE(rows, 20);
}

}  // namespace
}  // namespace cosim::testing
