// A participant killed mid-run (SIGKILL) is named at once, the others are stopped, nothing
// is left behind, and the recording stays valid and gap-free.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <random>

#include "process.hpp"

namespace cosim::testing {
namespace {

struct Victim {
  std::string role;
  int domain;
};

void PrintTo(const Victim& v, std::ostream* out) { *out << v.role; }

class Crash : public ::testing::TestWithParam<Victim> {};

/// Steps 0..n-1 of vehicle_state, each once: no gaps.
void expect_gap_free(const std::string& db_path) {
  const auto rows = table_bits(db_path, "vehicle_state");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i][0], std::to_string(i)) << "gap before row " << i;
  }
}

TEST_P(Crash, AKilledParticipantIsNamedAndTheRecordingStaysComplete) {
  const Victim& victim = GetParam();
  const std::string dir = fresh_dir("crash-" + victim.role);
  const std::string scenario =
      long_run_scenario(dir, "crash-" + victim.role, "logger: { commit_interval_s: 0.1 }\n");
  BackgroundProcess run =
      start_process(COSIM_BINARY, {"run", scenario, "--out", dir, "--domain",
                                   std::to_string(victim.domain), "--realtime-factor", "2"});
  // A random step between 20 and 120, from a seed that is printed and may be set
  // (COSIM_TEST_SEED=N), so a failure can be replayed.
  const char* given = std::getenv("COSIM_TEST_SEED");
  const unsigned seed = given != nullptr ? static_cast<unsigned>(std::strtoul(given, nullptr, 10))
                                         : std::random_device{}();
  std::mt19937 draw(seed);
  const long long at_step = 20 + static_cast<long long>(draw() % 100);
  std::cout << "crash test: seed " << seed << " (COSIM_TEST_SEED=" << seed
            << " replays it): killed after step " << at_step << std::endl;
  SCOPED_TRACE("seed " + std::to_string(seed) + ", killed after step " + std::to_string(at_step));
  const int pid =
      wait_until_under_way(run, scenario, "cosim-" + victim.role, dir + "/run.db", at_step);
  ASSERT_GT(pid, 0);
  const auto killed_at = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const ProcessResult r = run.wait();
  const double ended_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();

  EXPECT_EQ(r.exit_code, 1) << r.err;  // a documented code, whatever killed it
  EXPECT_NE(r.err.find("participant " + victim.role + " (role " + victim.role + ", pid " +
                       std::to_string(pid) + ") killed by signal 9"),
            std::string::npos)
      << r.err;
  // The launcher sees the death at once (waitpid) and names it (checked above), then stops
  // the others with SIGTERM; normally all are gone 0.6-0.9 s after the kill. On a machine
  // loaded by a parallel ctest a survivor has been seen to need the SIGKILL after its 2 s
  // grace (the launcher logs which), so the bound allows for that grace.
  EXPECT_LT(ended_after_s, 3.0) << "the run took too long to end:\n" << r.err;
  std::cout << "run ended " << ended_after_s << " s after the kill\n";
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  EXPECT_EQ(integrity_check(dir + "/run.db"), "ok");
  expect_gap_free(dir + "/run.db");
  EXPECT_GE(recorded_rows(dir + "/run.db"), victim.role == "logger" ? 1 : at_step);
  // What a crash may cost the recording: the block of its samples the killed participant
  // had not sent to the logger yet (docs/recording.md), at most 64 steps. The survivors,
  // stopped by the launcher, say how far they got ("interrupted at step N"); in lockstep
  // the victim had computed to within a step of them, and the recording holds every topic
  // up to at most a block and a step before that.
  if (victim.role == "motor" || victim.role == "vehicle" || victim.role == "terrain") {
    long long reached = -1;
    const std::string said = " interrupted at step ";
    for (std::size_t at = r.err.find(said); at != std::string::npos; at = r.err.find(said, at + 1))
      reached = std::max(reached, std::atoll(r.err.c_str() + at + said.size()));
    ASSERT_GE(reached, at_step) << "no survivor said how far it got:\n" << r.err;
    EXPECT_GE(recorded_rows(dir + "/run.db"), reached - 64 - 2)
        << "the recording lost more than the killed participant's last block";
    std::cout << "survivors reached step " << reached << "; recorded "
              << recorded_rows(dir + "/run.db") << " steps\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Services, Crash,
                         ::testing::Values(Victim{"motor", 134}, Victim{"vehicle", 135},
                                           Victim{"terrain", 136}, Victim{"logger", 137},
                                           Victim{"orchestrator", 64}),
                         [](const auto& test) { return test.param.role; });

TEST(Crash, AKilledComponentIsNamedByItsNameAndKindAndTheRecordingStaysComplete) {
  // A component of a registered kind is supervised as the paper's roles are.
  const std::string dir = fresh_dir("crash-component");
  const std::string scenario = dir + "/camera.yaml";
  std::ofstream(scenario) << R"(scenario: crash-component
components:
  vehicle: { kind: vehicle, period_ms: 10 }
  motor:
    kind: motor
    period_ms: 10
    parameters: { max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }
  terrain: { kind: terrain, period_ms: 10 }
  camera: { kind: position_sensor, period_ms: 50, parameters: { noise_std_m: 0.002, seed: 3 } }
connections:
  - { from: vehicle.shaft_speed_radps, to: motor.shaft_speed_radps }
  - { from: vehicle.position_m, to: [terrain.position_m, camera.position_m] }
  - { from: motor.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: terrain.slope_rad, to: vehicle.slope_rad }
  - { from: terrain.rolling_coefficient, to: vehicle.rolling_coefficient }
drive: { cutoff_s: 500 }
end: { max_time_s: 600, stop_when_at_rest: false }
logger: { commit_interval_s: 0.1 }
)";
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", scenario, "--out", dir, "--domain", "189", "--realtime-factor", "2"});
  const int pid = wait_until_under_way(run, scenario, "cosim-component", dir + "/run.db", 40);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const ProcessResult r = run.wait();
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("participant camera (role position_sensor, pid " + std::to_string(pid) +
                       ") killed by signal 9"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  EXPECT_EQ(integrity_check(dir + "/run.db"), "ok");
  expect_gap_free(dir + "/run.db");
  EXPECT_GT(table_bits(dir + "/run.db", "camera_state").size(), 0u);
}

/// Seconds since local midnight of a log line's "[HH:MM:SS.mmm]" stamp, for the first line
/// containing `needle`; -1 if there is none.
double log_stamp_of(const std::string& log, const std::string& needle) {
  const std::size_t at = log.find(needle);
  if (at == std::string::npos) return -1;
  const std::size_t line = log.rfind('\n', at) == std::string::npos ? 0 : log.rfind('\n', at) + 1;
  int h = 0, m = 0, sec = 0, ms = 0;
  if (std::sscanf(log.c_str() + line, "[%d:%d:%d.%d]", &h, &m, &sec, &ms) != 4) return -1;
  return h * 3600.0 + m * 60.0 + sec + ms / 1000.0;
}

double now_since_local_midnight() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm local{};
  localtime_r(&t, &local);
  const double fraction =
      std::chrono::duration<double>(now.time_since_epoch()).count() - static_cast<double>(t);
  return local.tm_hour * 3600.0 + local.tm_min * 60.0 + local.tm_sec + fraction;
}

// No launcher supervises an external participant: its death is seen through DDS, when its
// participant lease (timeouts.liveliness_s, 0.6 s) runs out.
TEST(Crash, AKilledExternalParticipantIsNamedWithinOneSecond) {
  const std::string dir = fresh_dir("crash-external");
  const std::string scenario = long_run_scenario(
      dir, "crash-external", "logger: { commit_interval_s: 0.1 }\n", ", implementation: external");
  const std::string domain = "143";
  BackgroundProcess terrain = start_process(
      service_binary("cosim-terrain"),
      {"--scenario", scenario, "--domain", domain, "--run-id", "ext", "--realtime-factor", "2"});
  BackgroundProcess run =
      start_process(COSIM_BINARY, {"run", scenario, "--out", dir, "--domain", domain, "--run-id",
                                   "ext", "--realtime-factor", "2"});
  const int pid = wait_until_under_way(run, scenario, "cosim-terrain", dir + "/run.db", 20);
  ASSERT_EQ(pid, terrain.pid);
  const double killed_at = now_since_local_midnight();
  const auto killed = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  terrain.wait();
  const ProcessResult r = run.wait();
  const double ended_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();

  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string named = "participant terrain (role terrain) was lost ";
  const double named_at = log_stamp_of(r.err, named);
  ASSERT_GE(named_at, 0) << r.err;
  // The log stamps have millisecond resolution; allow for that and a midnight wrap.
  const double named_after_s = std::fmod(named_at - killed_at + 86400.0, 86400.0);
  std::cout << "named " << named_after_s << " s after the kill; run ended " << ended_after_s
            << " s after it\n";
  EXPECT_LT(named_after_s, 1.0) << r.err;
  EXPECT_LT(ended_after_s, 2.5) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  EXPECT_EQ(integrity_check(dir + "/run.db"), "ok");
  expect_gap_free(dir + "/run.db");
  EXPECT_GE(recorded_rows(dir + "/run.db"), 20);
}

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, EndsEveryProcessWithinTwoSecondsKeepingTheData) {
  const int signal_number = GetParam();
  const std::string dir = fresh_dir("interrupt-" + std::to_string(signal_number));
  const std::string scenario = long_run_scenario(dir, "interrupted");
  BackgroundProcess run =
      start_process(COSIM_BINARY, {"run", scenario, "--out", dir, "--domain",
                                   std::to_string(signal_number == SIGINT ? 138 : 139),
                                   "--realtime-factor", "2"});
  ASSERT_GT(wait_until_under_way(run, scenario, "cosim-vehicle", dir + "/run.db", 1), 0);
  const auto sent_at = std::chrono::steady_clock::now();
  ASSERT_EQ(kill(run.pid, signal_number), 0);
  const ProcessResult r = run.wait();
  const double ended_after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent_at).count();
  EXPECT_EQ(r.exit_code, 130) << r.err;  // distinct from failure (1) and timeouts (3)
  EXPECT_LT(ended_after_s, 2.0);
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  EXPECT_EQ(integrity_check(dir + "/run.db"), "ok");
  expect_gap_free(dir + "/run.db");
  EXPECT_GE(recorded_rows(dir + "/run.db"), 1);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& test) {
                           return test.param == SIGINT ? "SIGINT" : "SIGTERM";
                         });

}  // namespace
}  // namespace cosim::testing
