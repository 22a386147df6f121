// End-to-end: `cosim run` over real processes and Fast DDS, against the in-process
// reference and the paper. Each test has its own DDS domain (kDomain...), so tests may
// run in parallel.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_summary(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "summary.json");
  return json::parse(in);
}

ProcessResult run(const std::string& scenario, const std::string& out,
                  std::vector<std::string> extra) {
  std::vector<std::string> args{"run", source_path(scenario), "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_cosim(args);
}

struct PaperFloor {
  std::string file;
  int domain;
  double top_speed_mps;
  double powered_distance_m;
  double tractive_n, rolling_n, grade_n;
  double paper_convention_deceleration_s;  ///< < 0: the paper's figure is not reproducible
};

void PrintTo(const PaperFloor& floor, std::ostream* out) { *out << floor.file; }

class PaperFloorRun : public ::testing::TestWithParam<PaperFloor> {};

TEST_P(PaperFloorRun, DistributedRunMatchesInProcessBitForBitAndThePaper) {
  const PaperFloor& floor = GetParam();
  const std::string name = fs::path(floor.file).stem().string();
  const std::string distributed = fresh_dir(name + "-distributed");
  const std::string in_process = fresh_dir(name + "-in-process");

  const ProcessResult d = run(floor.file, distributed, {"--domain", std::to_string(floor.domain)});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const ProcessResult p = run(floor.file, in_process, {"--mode", "in-process"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  expect_tables_identical(distributed + "/run.db", in_process + "/run.db");

  const json s = read_summary(distributed);
  EXPECT_EQ(s["mode"], "distributed");
  const json& v = s["vehicles"]["ev1"];
  EXPECT_NEAR(v["top_speed_mps"].get<double>(), floor.top_speed_mps, 0.05 * floor.top_speed_mps);
  const double powered_m =
      v["distance_m"]["acceleration"].get<double>() + v["distance_m"]["cruising"].get<double>();
  EXPECT_NEAR(powered_m, floor.powered_distance_m, 0.01 * floor.powered_distance_m);
  EXPECT_NEAR(v["steady_state_forces_n"]["tractive"].get<double>(), floor.tractive_n, 0.05);
  EXPECT_NEAR(v["steady_state_forces_n"]["rolling"].get<double>(), floor.rolling_n, 0.05);
  EXPECT_NEAR(v["steady_state_forces_n"]["grade"].get<double>(), floor.grade_n, 0.05);
  if (floor.paper_convention_deceleration_s > 0) {
    EXPECT_NEAR(v["deceleration_time_paper_convention_s"].get<double>(),
                floor.paper_convention_deceleration_s,
                0.01 * floor.paper_convention_deceleration_s);
  }
  EXPECT_NE(d.out.find("top speed"), std::string::npos) << "no results table printed";
}

// Paper, section 5 and Table 2. The upslope's 0.42973 s deceleration time does not follow
// from its equations (README, "Against the paper"), so it is not asserted.
INSTANTIATE_TEST_SUITE_P(
    Paper, PaperFloorRun,
    ::testing::Values(PaperFloor{"configs/paper/flat.yaml", 110, 1.0, 9.12, 1.6, 1.6, 0.0, 0.76},
                      PaperFloor{"configs/paper/upslope.yaml", 111, 0.5, 4.45, 2.2, 1.6, 0.6, -1},
                      PaperFloor{"configs/paper/downslope.yaml", 112, 1.5, 13.81, 1.0, 1.6, -0.6,
                                 1.1524}),
    [](const auto& test) { return fs::path(test.param.file).stem().string(); });

TEST(DistributedRun, AFinishedRecordingIsOneFileInEitherMode) {
  // The write-ahead log is checkpointed into run.db and removed at the end; reading the
  // recording (the summary, `cosim info`) leaves nothing beside it either.
  for (const bool distributed : {false, true}) {
    const std::string out = fresh_dir(distributed ? "one-file-distributed" : "one-file-in-process");
    std::vector<std::string> args{"run", source_path("configs/paper/flat.yaml"), "--out", out};
    if (distributed) {
      args.insert(args.end(), {"--domain", "188"});
    } else {
      args.insert(args.end(), {"--mode", "in-process"});
    }
    const ProcessResult r = run_cosim(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // A distributed run says where to look at it live.
    if (distributed) {
      EXPECT_NE(r.err.find("paper-flat: DDS domain 188, run id "), std::string::npos) << r.err;
    }
    ASSERT_EQ(run_cosim({"info", out + "/run.db"}).exit_code, 0);
    ASSERT_TRUE(fs::is_regular_file(out + "/run.db"));
    EXPECT_GT(fs::file_size(out + "/run.db"), 4096u);
    for (const char* suffix : {"-wal", "-shm", "-journal"})
      EXPECT_FALSE(fs::exists(out + "/run.db" + suffix))
          << suffix << " distributed " << distributed;
  }
}

TEST(DistributedRun, TwoRunsGiveBitIdenticalRecordings) {
  const std::string first = fresh_dir("repeat-1");
  const std::string second = fresh_dir("repeat-2");
  ASSERT_EQ(run("configs/paper/downslope.yaml", first, {"--domain", "113"}).exit_code, 0);
  ASSERT_EQ(run("configs/paper/downslope.yaml", second, {"--domain", "114"}).exit_code, 0);
  expect_tables_identical(first + "/run.db", second + "/run.db");
}

TEST(DistributedRun, MultiRateDynamicMotorMatchesInProcessAndQuasiStaticSteadyState) {
  const std::string distributed = fresh_dir("multirate-distributed");
  const std::string in_process = fresh_dir("multirate-in-process");
  const std::string file = "configs/examples/dynamic_motor_multirate.yaml";
  const ProcessResult d = run(file, distributed, {"--domain", "115"});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  ASSERT_EQ(run(file, in_process, {"--mode", "in-process"}).exit_code, 0);
  expect_tables_identical(distributed + "/run.db", in_process + "/run.db");

  // The motor steps ten times per vehicle step, up to the run's final instant.
  const auto vehicle_rows = table_bits(distributed + "/run.db", "vehicle_state");
  const auto motor_rows = table_bits(distributed + "/run.db", "motor_state");
  EXPECT_EQ(motor_rows.size(), 10 * (vehicle_rows.size() - 1) + 1);
  // The dynamic motor's steady state is the quasi-static line: same top speed (flat 1.0132).
  const json s = read_summary(distributed);
  EXPECT_NEAR(s["vehicles"]["ev1"]["top_speed_mps"].get<double>(), 1.0132, 0.005);
}

TEST(DistributedRun, RealtimeFactorPacesTheRunWithoutChangingIt) {
  const std::string paced = fresh_dir("paced");
  const std::string reference = fresh_dir("paced-reference");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run("configs/paper/flat.yaml", paced, {"--domain", "116", "--realtime-factor", "20"})
                .exit_code,
            0);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(run("configs/paper/flat.yaml", reference, {"--mode", "in-process"}).exit_code, 0);
  expect_tables_identical(paced + "/run.db", reference + "/run.db");
  // 10.8 s of simulated time at 20x real time cannot take less than 0.54 s, and at 20x it
  // is not paced as at 1x (10.8 s): the upper bound leaves seconds for start-up on a busy
  // machine.
  EXPECT_GE(wall_s, 10.8 / 20.0 * 0.95);
  EXPECT_LT(wall_s, 8.0);
}

TEST(DistributedRun, ARunEndingAtItsMaximumTimeMatchesInProcess) {
  const std::string dir = fresh_dir("max-time");
  const std::string scenario = dir + "/max_time.yaml";
  std::ofstream(scenario) << R"(scenario: to-max-time
motor: { period_ms: 20, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }
vehicle: { period_ms: 20 }
terrain: { period_ms: 40 }
drive: { cutoff_s: 3 }
end: { max_time_s: 4.5, stop_when_at_rest: false }
)";
  const std::string distributed = fresh_dir("max-time-distributed");
  const std::string in_process = fresh_dir("max-time-in-process");
  const ProcessResult d = run_cosim({"run", scenario, "--out", distributed, "--domain", "119"});
  ASSERT_EQ(d.exit_code, 0) << d.err;
  ASSERT_EQ(run_cosim({"run", scenario, "--out", in_process, "--mode", "in-process"}).exit_code, 0);
  expect_tables_identical(distributed + "/run.db", in_process + "/run.db");
  EXPECT_EQ(table_bits(distributed + "/run.db", "vehicle_state").size(), 226u);  // 0..4.5 s
  EXPECT_EQ(table_bits(distributed + "/run.db", "terrain_state").size(), 113u);  // 40 ms
  EXPECT_DOUBLE_EQ(read_summary(distributed)["sim_time_s"].get<double>(), 4.5);
}

TEST(DistributedRun, SummaryHasTheContractFields) {
  const std::string out = fresh_dir("contract");
  ASSERT_EQ(run("configs/paper/flat.yaml", out, {"--domain", "117"}).exit_code, 0);
  const json s = read_summary(out);
  for (const char* key :
       {"scenario", "mode", "steps", "sim_time_s", "wall_time_s", "attempts", "vehicles"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(s["attempts"], 1);  // not secured: started once
  const json& v = s["vehicles"]["ev1"];
  for (const char* key : {"top_speed_mps", "distance_m", "power_off_time_s", "deceleration_time_s",
                          "deceleration_time_paper_convention_s", "steady_state_forces_n"}) {
    EXPECT_TRUE(v.contains(key)) << key;
  }
  for (const char* key : {"acceleration", "cruising", "deceleration", "total"}) {
    EXPECT_TRUE(v["distance_m"].contains(key)) << key;
  }
  for (const char* key : {"tractive", "rolling", "grade"}) {
    EXPECT_TRUE(v["steady_state_forces_n"].contains(key)) << key;
  }
  EXPECT_EQ(s["scenario"], "paper-flat");
  EXPECT_EQ(s["steps"], 55);
  EXPECT_DOUBLE_EQ(s["sim_time_s"].get<double>(), 10.8);
}

class BadScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(BadScenario, IsRefusedWithOneLineNamingFileAndKeyBeforeAnyProcessStarts) {
  const std::string file = source_path("tests/fixtures/bad_scenarios/" + GetParam() + ".yaml");
  std::ifstream in(file);
  std::string first_line;
  std::getline(in, first_line);
  const std::string key = first_line.substr(first_line.find(':') + 2);
  const std::string out = fresh_dir("bad-" + GetParam());

  const ProcessResult r = run_cosim({"run", file, "--out", out, "--domain", "118"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(fs::path(out) / "run.db"));
  EXPECT_TRUE(processes_matching(file).empty()) << "a process was left running";
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BadScenario,
                         ::testing::Values("yaml_syntax_error", "unknown_top_level_key",
                                           "unknown_nested_key_suggestion", "missing_scenario",
                                           "missing_torque_line", "mass_negative", "slope_90_deg",
                                           "period_zero", "periods_inconsistent"),
                         [](const auto& test) { return test.param; });

TEST(CommandLine, MissingScenarioFileIsAUsageError) {
  const ProcessResult r =
      run_cosim({"run", "/nonexistent/scenario.yaml", "--out", fresh_dir("missing")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/scenario.yaml"), std::string::npos) << r.err;
}

TEST(CommandLine, TwoScenariosOfOneNameAreRefusedBeforeEitherRuns) {
  const std::string dir = fresh_dir("same-name");
  const std::string copy = dir + "/flat-copy.yaml";
  fs::copy_file(source_path("configs/paper/flat.yaml"), copy);
  const ProcessResult r = run_cosim({"run", source_path("configs/paper/flat.yaml"), copy, "--out",
                                     dir + "/out", "--mode", "in-process"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind(copy + ": scenario: the name `paper-flat` is also that of ", 0), 0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out/paper-flat/run.db"));
}

TEST(CommandLine, AnOutFolderThatCannotBeMadeIsAUsageError) {
  const std::string dir = fresh_dir("out-blocked");
  std::ofstream(dir + "/file") << "in the way\n";
  const ProcessResult r = run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out",
                                     dir + "/file/out", "--mode", "in-process"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + dir + "/file/out: cannot create the folder"), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CommandLine, ARunIntoTheFolderOfAnEarlierOneRemovesWhatThatLeft) {
  const std::string dir = fresh_dir("rerun");
  const std::vector<std::string> run{
      "run", source_path("configs/paper/flat.yaml"), "--out", dir, "--mode", "in-process"};
  ASSERT_EQ(run_cosim(run).exit_code, 0);
  const ProcessResult report = run_cosim({"report", dir, "--out", dir + "/report.md"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  fs::create_directories(dir + "/figures");
  std::ofstream(dir + "/figures/stale.png") << "old\n";
  ASSERT_TRUE(fs::exists(dir + "/report.md"));
  const ProcessResult again = run_cosim(run);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find(dir + " held an earlier run: removed its run.db, summary.json, "
                                 "report.md, figures"),
            std::string::npos)
      << again.err;
  EXPECT_FALSE(fs::exists(dir + "/report.md"));
  EXPECT_FALSE(fs::exists(dir + "/figures"));
  EXPECT_TRUE(fs::exists(dir + "/run.db"));
  EXPECT_TRUE(fs::exists(dir + "/summary.json"));
}

TEST(UnitSlips, AVehicleThatNeverMovesIsWarnedOf) {
  const std::string dir = fresh_dir("never-moves");
  const std::string scenario = dir + "/heavy.yaml";
  // 1000 kg where 1.0 was meant: 2.8 N at stall against 1334 N of rolling resistance.
  std::ofstream(scenario) << "scenario: heavy\n"
                             "motor: { max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: "
                             "0.0284 }\n"
                             "vehicle: { mass_kg: 1000 }\n";
  const ProcessResult r =
      run_cosim({"run", scenario, "--out", dir + "/out", "--mode", "in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("heavy: vehicle ev1 never moved"), std::string::npos) << r.err;
  // The paper's vehicle moves: no such warning.
  const ProcessResult flat = run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out",
                                        dir + "/flat", "--mode", "in-process"});
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  EXPECT_EQ(flat.err.find("never moved"), std::string::npos) << flat.err;
}

TEST(UnitSlips, ASlopeTheMotorCannotClimbIsWarnedOfBeforeTheRun) {
  const std::string dir = fresh_dir("too-steep");
  const std::string scenario = dir + "/steep.yaml";
  // 60 degrees (the paper's vehicle holds about 13): it stops and rolls back.
  std::ofstream(scenario) << "scenario: steep\n"
                             "motor: { max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: "
                             "0.0284 }\n"
                             "terrain: { segments: [ { start_m: 0, slope_deg: 0 },\n"
                             "                       { start_m: 1, slope_deg: 60 } ] }\n";
  const ProcessResult r =
      run_cosim({"run", scenario, "--out", dir + "/out", "--mode", "in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("steep: terrain.segments[1] (60° uphill) needs 11 N to climb for "
                       "vehicle ev1, more than the motors' 2.8 N at stall"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("terrain.segments[0]"), std::string::npos) << r.err;
  // The paper's 3 degree upslope is climbed: no warning.
  const ProcessResult up = run_cosim({"run", source_path("configs/paper/upslope.yaml"), "--out",
                                      dir + "/up", "--mode", "in-process"});
  ASSERT_EQ(up.exit_code, 0) << up.err;
  EXPECT_EQ(up.err.find("needs"), std::string::npos) << up.err;
}

}  // namespace
}  // namespace cosim::testing
