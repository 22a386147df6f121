// A participant that stops answering mid-run is named, with the step it is stuck on.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <sstream>

#include "process.hpp"

namespace cosim::testing {
namespace {

TEST(Hang, AParticipantThatStopsAnsweringIsNamedWithTheStepItIsStuckOn) {
  const std::string dir = fresh_dir("hang");
  const std::string scenario = long_run_scenario(
      dir, "long-flat",
      "logger: { commit_interval_s: 0.05 }\ntimeouts: { step_s: 1, liveliness_s: 30 }\n");
  // A frozen process also stops renewing its DDS lease; with the default liveliness_s
  // (0.6 s) it would be reported as lost. The long lease here makes this test about a
  // participant that is alive but does not deliver (a deadlocked external model, say).
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", scenario, "--out", dir, "--domain", "129", "--realtime-factor", "1"});
  // Once the run is under way, freeze the motor.
  const int motor = wait_until_under_way(run, scenario, "cosim-motor", dir + "/run.db", 20);
  ASSERT_GT(motor, 0);
  ASSERT_EQ(kill(motor, SIGSTOP), 0);

  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("motor (role motor) has not delivered motor_state step"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("vehicle waits for motor_state step"), std::string::npos) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  // The recording is complete up to the last finished step, without gaps.
  const long long rows = recorded_rows(dir + "/run.db");
  EXPECT_GE(rows, 20);
  // Steps 0 .. rows - 1, each once: no gap.
  EXPECT_EQ(query_integer(dir + "/run.db",
                          "SELECT COUNT(DISTINCT step) FROM vehicle_state WHERE step < " +
                              std::to_string(rows),
                          -1),
            rows);
  // The last line names what the recording holds (read from it), not the step the
  // orchestrator saw stuck: the others may have recorded more.
  long long last = -1;
  for (const char* table : {"vehicle_state", "vehicle_kinematics", "motor_state", "terrain_state"})
    last = std::max(last, query_integer(dir + "/run.db",
                                        std::string("SELECT MAX(step) FROM ") + table, -1));
  EXPECT_NE(r.err.find("holds every topic up to t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", last step " + std::to_string(last) + " (outcome \"aborted: "),
            std::string::npos)
      << r.err;
}

TEST(Hang, AParticipantStuckAfterTheRunEndedIsStoppedAndTheRunKeepsItsResult) {
  // The motor's host prefix runs the motor, then turns into a process that never exits:
  // what a participant stuck in its teardown looks like to the launcher (Fast DDS 2.9 can
  // deadlock deleting a secured participant). Its command line keeps the scenario's path.
  const std::string dir = fresh_dir("hang-after-end");
  const std::string scenario = dir + "/lingering.yaml";
  std::ofstream(scenario) << R"(scenario: lingering
motor: { period_ms: 200, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284, host: lingering }
vehicle: { period_ms: 200 }
terrain: { period_ms: 200 }
end: { max_time_s: 2 }
hosts:
  lingering: { launch: "bash -c '\"$0\" \"$@\"; exec -a \"lingering $*\" sleep 600'" }
)";
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "89"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("participant motor (role motor, host lingering, pid "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("had not exited 10 s after the run ended; stopping it"), std::string::npos)
      << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  EXPECT_EQ(query_integer(dir + "/out/run.db", "SELECT COUNT(*) FROM vehicle_state", -1), 11);
}

}  // namespace
}  // namespace cosim::testing
