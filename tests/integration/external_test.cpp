// Roles played by other processes: `exec:` command lines the launcher starts, and
// `external` participants that join by themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cosim/host.hpp"
#include "cosim/scenario.hpp"
#include "process.hpp"
#include "status_report.hpp"
#include "terrain/terrain_participant.hpp"

namespace cosim::testing {
namespace {

std::vector<std::string> terrain_args(int domain, const std::string& run_id,
                                      const std::string& scenario) {
  return {"--scenario", scenario, "--domain", std::to_string(domain), "--run-id", run_id};
}

TEST(ExecParticipant, ACommandLineStartedBySupervisedLauncherPlaysTheRole) {
  const std::string dir = fresh_dir("exec-terrain");
  const std::string scenario = flat_with_terrain(
      dir,
      "  exec: \"{bindir}/cosim-terrain --scenario {scenario} --domain {domain} --run-id "
      "{run_id}\"\n");
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir, "--domain", "124"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(table_bits(dir + "/run.db", "vehicle_state"),
            table_bits(flat_reference_db(), "vehicle_state"));
}

TEST(ExecParticipant, ACommandThatCannotStartFailsTheRunNamingIt) {
  const std::string dir = fresh_dir("exec-missing");
  const std::string scenario = flat_with_terrain(dir, "  exec: \"./no-such-program {domain}\"\n");
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir, "--domain", "125"});
  // Checked before anything starts: one line naming the key and the program, exit code 2.
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("terrain.exec: cannot run `"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no-such-program`: no such file"), std::string::npos) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

/// The terrain, whose model throws at `at_step`.
class ThrowingTerrain final : public SteppedParticipant {
 public:
  ThrowingTerrain(SteppedParticipant& inner, Step at_step) : inner_(inner), at_step_(at_step) {}
  const std::string& role() const override { return inner_.role(); }
  const std::string& name() const override { return inner_.name(); }
  SimTimeNs period_ns() const override { return inner_.period_ns(); }
  std::string missing_inputs(SimTimeNs time_ns) const override {
    return inner_.missing_inputs(time_ns);
  }
  StepResult step(Step n, SimTimeNs time_ns) override {
    if (n == at_step_) throw std::domain_error("floor lookup out of range at step 7");
    return inner_.step(n, time_ns);
  }

 private:
  SteppedParticipant& inner_;
  Step at_step_;
};

TEST(ExternalParticipant, WhoseModelThrowsFailsTheRunWithTheModelsMessage) {
  const std::string dir = fresh_dir("external-throws");
  const std::string scenario = flat_with_terrain(dir, "  implementation: external\n");
  BackgroundProcess run =
      start_process(COSIM_BINARY, {"run", scenario, "--out", dir, "--domain", "105", "--run-id",
                                   "throws"});
  // This test plays the terrain in its own process, through the host the services use; its
  // model throws on the DDS receive thread that takes step 7.
  const Scenario sc = load_scenario(scenario);
  int exit_code = -1;
  {
    ParticipantHost host(sc, HostOptions{105, "throws", 0.0, {}}, "terrain", "terrain");
    InputPort<VehicleKinematics>* kinematics = nullptr;
    auto terrain = make_terrain_participant(sc, host.output<TerrainState>(), kinematics);
    host.input(*kinematics);
    ThrowingTerrain throwing(*terrain, 7);
    exit_code = host.run(throwing);
  }
  EXPECT_EQ(exit_code, kExitFailed);
  const ProcessResult r = run.wait();
  EXPECT_NE(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("the model failed: floor lookup out of range at step 7"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  // The steps before it are recorded.
  EXPECT_GE(recorded_rows(dir + "/run.db", "terrain_state"), 7);
}

TEST(ExternalParticipant, ThatNeverJoinsFailsTheRunAfterTheTimeoutNamingTheRole) {
  const std::string dir = fresh_dir("external-missing");
  const std::string scenario =
      flat_with_terrain(dir, "  implementation: external\n", "timeouts: { join_s: 1 }\n");
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir, "--domain", "126"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("participant terrain (role terrain) never joined"), std::string::npos)
      << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

TEST(ExternalParticipant, ThatJoinsWithoutItsOutputIsNamedWithWhatItsPeersLack) {
  // A "terrain" that reports itself ready but never creates its terrain_state writer: the
  // others join and wait for it, and the orchestrator names what the first of them lacks.
  const std::string dir = fresh_dir("external-lacking");
  const std::string scenario =
      flat_with_terrain(dir, "  implementation: external\n", "timeouts: { join_s: 4 }\n");
  DdsParticipant terrain(88, "terrain", {}, {}, run_partitions("lacking", false));
  const auto status =
      report_status(terrain, "lacking", "terrain", ParticipantState::ready, -1, 200'000'000);
  const ProcessResult r =
      run_cosim({"run", scenario, "--out", dir, "--domain", "88", "--run-id", "lacking"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("participant logger (role logger) joined but never matched its peers "
                       "within 4 s: terrain_state has no writer"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

TEST(ExternalParticipant, ThatJoinsIsAdmittedAndGivesTheBuiltInResult) {
  const std::string dir = fresh_dir("external-joins");
  const std::string scenario = flat_with_terrain(dir, "  implementation: external\n");
  BackgroundProcess terrain =
      start_process(service_binary("cosim-terrain"), terrain_args(127, "joins", scenario));
  const ProcessResult r =
      run_cosim({"run", scenario, "--out", dir, "--domain", "127", "--run-id", "joins"});
  const ProcessResult t = terrain.wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(table_bits(dir + "/run.db", "vehicle_state"),
            table_bits(flat_reference_db(), "vehicle_state"));
  // The recording says who played each participant: every one's GUID prefix, and the
  // process id of those the launcher started (not of the external terrain).
  const auto participants =
      nlohmann::json::parse(recorded_metadata(dir + "/run.db", "participants"));
  ASSERT_EQ(participants.size(), 4u) << participants.dump();
  for (const auto& p : participants) {
    EXPECT_EQ(p.value("guid_prefix", "").size(), 24u) << p.dump();
    if (p["name"] == "terrain") {
      EXPECT_EQ(p["implementation"], "external") << p.dump();
      EXPECT_FALSE(p.contains("pid")) << p.dump();
    } else {
      EXPECT_GT(p.value("pid", 0), 0) << p.dump();
    }
  }
}

TEST(ExternalParticipant, ASecondClaimantOfATakenRoleIsRefusedAndTheRunGoesOn) {
  const std::string dir = fresh_dir("external-twice");
  const std::string scenario = flat_with_terrain(dir, "  implementation: external\n");
  BackgroundProcess first =
      start_process(service_binary("cosim-terrain"), terrain_args(128, "twice", scenario));
  BackgroundProcess second =
      start_process(service_binary("cosim-terrain"), terrain_args(128, "twice", scenario));
  const ProcessResult r =
      run_cosim({"run", scenario, "--out", dir, "--domain", "128", "--run-id", "twice"});
  const ProcessResult a = first.wait();
  const ProcessResult b = second.wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Either may have claimed the role first; the other is told it was refused.
  const ProcessResult& refused = a.exit_code == 5 ? a : b;
  const ProcessResult& admitted = a.exit_code == 5 ? b : a;
  EXPECT_EQ(refused.exit_code, 5) << a.err << b.err;
  EXPECT_EQ(admitted.exit_code, 0) << admitted.err;
  // The refused one says so itself. (The orchestrator also logs the refusal when it sees the
  // second claim before the run ends; a late claimant may only learn it from START.)
  EXPECT_NE(refused.err.find("refused by the orchestrator: role terrain is already taken"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(table_bits(dir + "/run.db", "vehicle_state"),
            table_bits(flat_reference_db(), "vehicle_state"));
}

}  // namespace
}  // namespace cosim::testing

namespace cosim::testing {
namespace {

/// The role-form flat floor with the motor section given as `motor_section` (its keys).
std::string flat_with_motor(const std::string& dir, const std::string& motor_section) {
  std::string scenario = read_text(source_path("tests/fixtures/role_form/flat.yaml"));
  const auto start = scenario.find("motor:\n");
  const auto end = scenario.find("\n\n", start);
  scenario.replace(start, end - start, "motor:\n" + motor_section);
  const std::string path = dir + "/scenario.yaml";
  std::ofstream(path) << scenario;
  return path;
}

TEST(BuiltinProgram, RefusesAMotorLeftToAnotherProgramWithoutItsModel) {
  const std::string dir = fresh_dir("motor-unconfigured");
  // The scenario leaves the motor to someone else and gives no torque-speed line: started
  // by hand, cosim-motor would run with no torque.
  const std::string bare = flat_with_motor(dir, "  implementation: external\n  period_ms: 200");
  BackgroundProcess motor = start_process(service_binary("cosim-motor"), terrain_args(62, "bare", bare));
  const ProcessResult r = motor.wait();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("scenario.yaml: motor: cosim-motor cannot play this motor: it is "
                       "`implementation: external/exec` and the scenario gives no torque-speed line"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // With the line given it may play it (as an external participant started by hand).
  const std::string full = flat_with_motor(
      dir, "  implementation: external\n  period_ms: 200\n  max_tractive_force_n: 2.8\n"
           "  wheel_torque_slope_nm_per_mps: 0.0284");
  BackgroundProcess played = start_process(service_binary("cosim-motor"), terrain_args(62, "full", full));
  const ProcessResult run = run_cosim({"run", full, "--out", dir + "/out", "--domain", "62", "--run-id", "full"});
  const ProcessResult m = played.wait();
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(table_bits(dir + "/out/run.db", "vehicle_state"),
            table_bits(flat_reference_db(), "vehicle_state"));
}

}  // namespace
}  // namespace cosim::testing
