// FMUs as components (kind fmu): FMI 2.0 and 3.0 co-simulation FMUs built by the tests
// (tests/fmus), alone or beside the paper's system, each in its own cosim-fmu process or
// in the launcher's: bit-identical tables, the FMI reference tools' timing, the FMU's
// metadata in the recording, and every refusal and failure named in one line.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

std::string fmu(const std::string& name) {
  return std::string(COSIM_TEST_FMU_DIR) + "/" + name + ".fmu";
}

/// Writes `text` to DIR/NAME.yaml and returns its path.
std::string write_scenario(const std::string& dir, const std::string& name,
                           const std::string& text) {
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

/// FMUs alone, no vehicle: a first-order lag decaying from y0 (FMI 2.0), a gain reading it
/// in the same step (direct feedthrough), and the FMI 3.0 lag driven by the gain.
std::string fmus_alone() {
  return "scenario: fmus_alone\n"
         "components:\n"
         "  lag:\n"
         "    kind: fmu\n"
         "    fmu: " +
         fmu("FirstOrderLag") +
         "\n"
         "    period_ms: 10\n"
         "    parameters: { T: 0.5, y0: 1.0 }\n"
         "  gain:\n"
         "    kind: fmu\n"
         "    fmu: " +
         fmu("Gain") +
         "\n"
         "    period_ms: 10\n"
         "    parameters: { k: 3 }\n"
         "  lag3:\n"
         "    kind: fmu\n"
         "    fmu: " +
         fmu("FirstOrderLag3") +
         "\n"
         "    period_ms: 20\n"
         "    parameters: { T: 0.25, unused_count: 7 }\n"
         "connections:\n"
         "  - { from: lag.y, to: gain.u }\n"
         "  - { from: gain.y, to: lag3.u }\n"
         "end:\n"
         "  max_time_s: 2.0\n";
}

/// Runs a scenario whose only component is the given FMU section and returns the result.
ProcessResult run_one(const std::string& dir, const std::string& component_text,
                      const std::vector<std::string>& extra = {}) {
  const std::string path = write_scenario(dir, "one",
                                          "scenario: one\ncomponents:\n  probe:\n    kind: fmu\n" +
                                              component_text + "end:\n  max_time_s: 1.0\n");
  std::vector<std::string> args{"run", path, "--out", dir + "/out"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_cosim(args);
}

const std::vector<std::string> kAloneTables{"lag_state", "gain_state", "lag3_state"};

/// One in-process run of fmus_alone(), shared by the tests that read it.
const std::string& alone_in_process() {
  static const std::string dir = [] {
    const std::string d = fresh_dir("fmu-alone-in-process");
    const ProcessResult r = run_cosim({"run", write_scenario(d, "alone", fmus_alone()), "--out",
                                       d + "/out", "--mode", "in-process"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d + "/out";
  }();
  return dir;
}

TEST(Fmu, FmusAloneRunDistributedBitIdenticalToInProcess) {
  const std::string dir = fresh_dir("fmu-alone-distributed");
  const ProcessResult r = run_cosim({"run", write_scenario(dir, "alone", fmus_alone()), "--out",
                                     dir + "/out", "--domain", "110"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_tables_identical(dir + "/out/run.db", alone_in_process() + "/run.db", 50, kAloneTables);
  // Each FMU was its own cosim-fmu process.
  const std::string participants = recorded_metadata(dir + "/out/run.db", "participants");
  EXPECT_NE(participants.find("\"role\":\"fmu\""), std::string::npos) << participants;
}

TEST(Fmu, CheckListsAnFmusPortsWithTheirUnitsAndWiring) {
  const std::string dir = fresh_dir("fmu-check");
  const ProcessResult r = run_cosim({"check", write_scenario(dir, "alone", fmus_alone())});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("lag: kind fmu, every 10 ms, builtin\n"
                       "  in  u [1] = 0.0 (the FMU's start value)\n"
                       "  out y [1] -> gain.u\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  in  u [1] <- lag.y\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  out y [1] (depends on u enable) -> lag3.u\n"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("lag3: kind fmu, every 20 ms"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/out"));
  // A bad scenario: one line, exit 2, as `cosim run` says it.
  const ProcessResult bad = run_one(dir, "    fmu: " + fmu("Fmi1") + "\n    period_ms: 10\n");
  const ProcessResult checked = run_cosim({"check", dir + "/one.yaml"});
  EXPECT_EQ(checked.exit_code, 2);
  EXPECT_EQ(checked.err, bad.err);
}

TEST(Fmu, TheRowOfStepNHoldsTheOutputsAtNTimesThePeriod) {
  const std::string db = alone_in_process() + "/run.db";
  // The lag holds y(0) = y0 = 1 and decays exactly: y_n = exp(-n h / T).
  const auto lag = query_rows(db, "SELECT step, sim_time_ns, y FROM lag_state ORDER BY step");
  ASSERT_EQ(lag.size(), 201u);
  for (const auto& row : lag) {
    EXPECT_EQ(row[1], row[0] * 1e7);
    EXPECT_NEAR(row[2], std::exp(-row[0] * 0.01 / 0.5), 1e-12) << "step " << row[0];
  }
  // The gain reads the lag's output of the same step (direct feedthrough, evaluated in the
  // chain's order), and counts its steps.
  const auto gain =
      query_rows(db,
                 "SELECT g.step, g.y, l.y, g.calls FROM gain_state g JOIN lag_state l "
                 "ON l.step = g.step ORDER BY g.step");
  ASSERT_EQ(gain.size(), 201u);
  for (const auto& row : gain) {
    EXPECT_EQ(row[1], 3.0 * row[2]) << "step " << row[0];
    EXPECT_EQ(row[3], row[0]) << "step " << row[0];
  }
  // FMI 3.0 at 20 ms: its input is the gain's output at its own instants; its Int32 and
  // Boolean outputs arrive as numbers.
  const auto lag3 = query_rows(db, "SELECT step, y, steps, settled FROM lag3_state ORDER BY step");
  ASSERT_EQ(lag3.size(), 101u);
  double y = 0.0;
  for (const auto& row : lag3) {
    EXPECT_NEAR(row[1], y, 1e-12) << "step " << row[0];
    EXPECT_EQ(row[2], row[0]);
    EXPECT_TRUE(row[3] == 0.0 || row[3] == 1.0);
    const double u = 3.0 * std::exp(-(2.0 * row[0]) * 0.01 / 0.5);  // the gain at t = 20 ms n
    y = u + (y - u) * std::exp(-0.02 / 0.25);
  }
}

TEST(Fmu, TheRecordingNamesEachFmuAndTheSummaryHasNoVehicle) {
  const std::string db = alone_in_process() + "/run.db";
  EXPECT_EQ(recorded_metadata(db, "lag.model_name"), "FirstOrderLag");
  EXPECT_EQ(recorded_metadata(db, "lag.fmi_version"), "2.0");
  EXPECT_EQ(recorded_metadata(db, "lag.guid"), "{3f1c9a62-5b7e-4d28-9a41-0c6e2b8d7f01}");
  EXPECT_EQ(recorded_metadata(db, "lag.generation_tool"), "cosim tests");
  EXPECT_EQ(recorded_metadata(db, "lag3.fmi_version"), "3.0");
  EXPECT_FALSE(recorded_metadata(db, "lag3.instantiation_token").empty());
  EXPECT_EQ(recorded_metadata(db, "lag.fmu"), fmu("FirstOrderLag"));
  EXPECT_EQ(recorded_metadata(db, "outcome"), "completed");
  const std::string text = read_text(alone_in_process() + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(text);
  EXPECT_TRUE(summary.at("vehicles").empty());
  EXPECT_EQ(summary.at("steps"), 201);
  EXPECT_EQ(summary.at("sim_time_s"), 2.0);
}

/// configs/examples/camera_cruise.yaml with the FMI 2.0 lag between the PI controller's
/// duty and the motor, 10 s of it.
std::string camera_with_lag(const std::string& dir) {
  std::string s = read_text(source_path("configs/examples/camera_cruise.yaml"));
  s = std::regex_replace(
      s, std::regex("  - \\{ from: cruise.duty, to: motor.duty \\}"),
      "  - { from: cruise.duty, to: lag.u }\n  - { from: lag.y, to: motor.duty }");
  s = std::regex_replace(
      s, std::regex("\nconnections:\n"),
      "\n  lag:\n    kind: fmu\n    fmu: " + fmu("FirstOrderLag") +
          "\n    period_ms: 10\n    parameters: { T: 0.2, y0: 0.6 }\n\nconnections:\n");
  s = std::regex_replace(s, std::regex("max_time_s: 20"), "max_time_s: 10");
  EXPECT_NE(s.find("to: lag.u"), std::string::npos);
  return write_scenario(dir, "camera_lag", s);
}

TEST(Fmu, ALagBetweenTheControllerAndTheMotorRunsDistributedAsInProcess) {
  const std::string dir = fresh_dir("fmu-camera-lag");
  const std::string scenario = camera_with_lag(dir);
  const ProcessResult local =
      run_cosim({"run", scenario, "--out", dir + "/local", "--mode", "in-process"});
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const ProcessResult spread =
      run_cosim({"run", scenario, "--out", dir + "/spread", "--domain", "111"});
  ASSERT_EQ(spread.exit_code, 0) << spread.err;
  expect_tables_identical(dir + "/spread/run.db", dir + "/local/run.db", 500);
  expect_tables_identical(
      dir + "/spread/run.db", dir + "/local/run.db", 150,
      {"lag_state", "cruise_state", "camera_state", "pack_state", "motor_supply"});
  // The motor's duty is the lag's output: the lag moves from y0 towards the duty asked.
  const auto rows =
      query_rows(dir + "/local/run.db", "SELECT step, y FROM lag_state ORDER BY step");
  ASSERT_GT(rows.size(), 500u);
  EXPECT_EQ(rows[0][1], 0.6);
}

TEST(Fmu, AnFmuThatCannotBePlayedIsRefusedInOneLineBeforeAnythingStarts) {
  struct Case {
    std::string section;
    std::string cause;
  };
  const std::vector<Case> cases{
      {"    fmu: " + fmu("NotAZip") + "\n    period_ms: 10\n", "not a zip archive"},
      {"    fmu: " + fmu("NoModelDescription") + "\n    period_ms: 10\n",
       "the archive has no modelDescription.xml"},
      {"    fmu: " + fmu("NoBinary") + "\n    period_ms: 10\n",
       "no binary for this platform (binaries/linux64/FirstOrderLag.so); the FMU holds no "
       "binaries"},
      {"    fmu: " + fmu("NoCoSimulation") + "\n    period_ms: 10\n", "no CoSimulation element"},
      {"    fmu: " + fmu("Fmi1") + "\n    period_ms: 10\n", "fmiVersion \"1.0\" is not supported"},
      {"    fmu: " + fmu("StringInput") + "\n    period_ms: 10\n",
       "variable \"label\" (modelDescription.xml line"},
      {"    fmu: no/such.fmu\n    period_ms: 10\n", "no such file"},
      {"    fmu: " + fmu("FirstOrderLag") + "\n    period_ms: 10\n    parameters: { T: 0 }\n",
       "components.probe.parameters.T: must be in [0.001, 100]"},
      {"    fmu: " + fmu("FirstOrderLag") + "\n    period_ms: 10\n    parameters: { Tau: 1 }\n",
       "no variable of the FMU is named `Tau`; did you mean `T`?"},
      {"    fmu: " + fmu("FirstOrderLag") + "\n    period_ms: 10\n    parameters: { u: 1 }\n",
       "`u` is an input of the FMU, not a parameter"},
      {"    fmu: " + fmu("FailAt") + "\n    period_ms: 10\n    parameters: { fail_step: 2.5 }\n",
       "must be a whole number"},
      {"    period_ms: 10\n", "missing `fmu`"},
  };
  for (const Case& c : cases) {
    const std::string dir = fresh_dir("fmu-refused");
    const ProcessResult r = run_one(dir, c.section);
    EXPECT_EQ(r.exit_code, 2) << c.section << r.err;
    EXPECT_NE(r.err.find(c.cause), std::string::npos)
        << "expected: " << c.cause << "\ngot: " << r.err;
    EXPECT_NE(r.err.find(dir + "/one.yaml: components.probe"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out/run.db")) << c.section;
  }
}

TEST(Fmu, PortsCarryTheirUnitsAndFeedthroughIntoTheStructuresChecks) {
  const std::string dir = fresh_dir("fmu-structure");
  // The lag's output is dimensionless; the vehicle's speed is not.
  const std::string units =
      write_scenario(dir, "units",
                     "scenario: units\ncomponents:\n"
                     "  a:\n    kind: fmu\n    fmu: " +
                         fmu("FirstOrderLag") +
                         "\n    period_ms: 10\n"
                         "  b:\n    kind: fmu\n    fmu: " +
                         fmu("FirstOrderLag") +
                         "\n    period_ms: 10\n"
                         "  s:\n    kind: speed_controller\n    period_ms: 10\n"
                         "    parameters: { profile_time_s: [0], profile_speed_mps: [1] }\n"
                         "connections:\n  - { from: a.y, to: s.measured_speed_mps }\n  - { from: "
                         "s.duty, to: b.u }\n");
  ProcessResult r = run_cosim({"run", units, "--out", dir + "/units"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("unit mismatch: `a.y` is in 1, `s.measured_speed_mps` in m/s"),
            std::string::npos)
      << r.err;
  // Two gains feeding each other through their direct feedthrough: an algebraic loop.
  const std::string loop = write_scenario(
      dir, "loop",
      "scenario: loop\ncomponents:\n"
      "  g1:\n    kind: fmu\n    fmu: " +
          fmu("Gain") +
          "\n    period_ms: 10\n"
          "  g2:\n    kind: fmu\n    fmu: " +
          fmu("Gain") +
          "\n    period_ms: 10\n"
          "connections:\n  - { from: g1.y, to: g2.u }\n  - { from: g2.y, to: g1.u }\n");
  r = run_cosim({"run", loop, "--out", dir + "/loop"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("algebraic loop"), std::string::npos) << r.err;
  // The lag's output depends on its state alone: the same pair through lags is no loop.
  const std::string lags =
      write_scenario(dir, "lags",
                     "scenario: lags\ncomponents:\n"
                     "  g:\n    kind: fmu\n    fmu: " +
                         fmu("Gain") +
                         "\n    period_ms: 10\n"
                         "  l:\n    kind: fmu\n    fmu: " +
                         fmu("FirstOrderLag") +
                         "\n    period_ms: 10\n"
                         "    parameters: { y0: 1 }\n"
                         "connections:\n  - { from: g.y, to: l.u }\n  - { from: l.y, to: g.u }\n"
                         "end:\n  max_time_s: 0.5\n");
  r = run_cosim({"run", lags, "--out", dir + "/lags", "--mode", "in-process"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

/// A chain, lag -> gain -> an FMU that fails (or crashes) at step 42 of 100: in step, so
/// that the others have completed the steps before it.
std::string failing(const std::string& dir, const std::string& which, const std::string& key) {
  return write_scenario(
      dir, which,
      "scenario: " + which +
          "\ncomponents:\n"
          "  lag:\n    kind: fmu\n    fmu: " +
          fmu("FirstOrderLag") +
          "\n    period_ms: 10\n"
          "  g:\n    kind: fmu\n    fmu: " +
          fmu("Gain") +
          "\n    period_ms: 10\n"
          "  boom:\n    kind: fmu\n    fmu: " +
          fmu(which) +
          "\n    period_ms: 10\n"
          "    parameters: { " +
          key +
          ": 42 }\n"
          "connections:\n  - { from: lag.y, to: g.u }\n  - { from: g.y, to: boom.u }\n"
          "end:\n  max_time_s: 1.0\n");
}

TEST(Fmu, AnFmuReturningErrorEndsTheRunNamingItsStepAndLastMessage) {
  const std::string dir = fresh_dir("fmu-fail");
  const std::string scenario = failing(dir, "FailAt", "fail_step");
  for (const std::string mode : {"distributed", "in-process"}) {
    const std::string out = dir + "/" + mode;
    const ProcessResult r =
        run_cosim({"run", scenario, "--out", out, "--mode", mode, "--domain", "138"});
    EXPECT_EQ(r.exit_code, 1) << mode << r.err;
    EXPECT_NE(r.err.find("FMU boom at step 42 (t = 0.42 s): fmi2DoStep returned Error (the FMU's "
                         "last message: FailAt: failing on purpose at step 42)"),
              std::string::npos)
        << mode << r.err;
    // The steps done are kept, and the recording says why the run ended.
    ASSERT_TRUE(fs::exists(out + "/run.db")) << mode;
    EXPECT_EQ(integrity_check(out + "/run.db"), "ok");
    const auto rows = query_rows(out + "/run.db", "SELECT MAX(step), COUNT(*) FROM boom_state");
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_GE(rows[0][0], 41.0) << mode;
    EXPECT_EQ(rows[0][1], rows[0][0] + 1) << mode;
    EXPECT_NE(recorded_metadata(out + "/run.db", "outcome").find("failing on purpose at step 42"),
              std::string::npos)
        << mode << recorded_metadata(out + "/run.db", "outcome");
  }
}

TEST(Fmu, AnFmuThatCrashesTakesOnlyItsProcessAndIsNamed) {
  const std::string dir = fresh_dir("fmu-crash");
  const std::string scenario = failing(dir, "CrashAt", "crash_step");
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "139"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(std::regex_search(
      r.err, std::regex("participant boom \\(role fmu, pid [0-9]+\\) killed by signal 11")))
      << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
  ASSERT_TRUE(fs::exists(dir + "/out/run.db"));
  EXPECT_EQ(integrity_check(dir + "/out/run.db"), "ok");
}

/// Every value of `column` of `table`, ordered by step and vehicle, as bit patterns.
std::vector<std::string> column_bits(const std::string& db_path, const std::string& table,
                                     const std::string& column) {
  std::vector<std::string> out;
  for (const auto& row : query_rows(
           db_path, "SELECT \"" + column + "\" FROM " + table + " ORDER BY step, vehicle_id"))
    out.push_back(double_bits(row[0]));
  return out;
}

std::vector<std::string> columns_of(const std::string& db_path, const std::string& table) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, ("SELECT name FROM pragma_table_info('" + table + "')").c_str(), -1, &s,
                     nullptr);
  std::vector<std::string> names;
  while (s != nullptr && sqlite3_step(s) == SQLITE_ROW)
    names.emplace_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
  sqlite3_finalize(s);
  sqlite3_close(db);
  return names;
}

/// configs/examples/fmu_flat.yaml for one of the paper's floors, the FMUs from this build,
/// up to `max_time_s`.
std::string exported_floor(const std::string& dir, const std::string& floor, double slope_deg,
                           double max_time_s) {
  const std::string text = read_text(source_path("configs/examples/fmu_flat.yaml"));
  std::string s = std::regex_replace(text, std::regex("\\.\\./\\.\\./build/fmus"),
                                     std::string(COSIM_EXPORTED_FMU_DIR));
  s = std::regex_replace(s, std::regex("segment_1_slope_deg: 0.0"),
                         "segment_1_slope_deg: " + std::to_string(slope_deg));
  s = std::regex_replace(s, std::regex("max_time_s: 10.8"),
                         "max_time_s: " + nlohmann::json(max_time_s).dump());
  s = std::regex_replace(s, std::regex("scenario: fmu-flat"), "scenario: fmu-" + floor);
  return write_scenario(dir, floor, s);
}

/// The exported FMUs in place of the builtin vehicle, motor and terrain give every column
/// of the builtin floor's tables, bit for bit, distributed and in-process.
void expect_exported_floor_like_builtin(const std::string& floor, double slope_deg, int domain) {
  const std::string dir = fresh_dir("fmu-exported-" + floor);
  const ProcessResult builtin = run_cosim({"run", source_path("configs/paper/" + floor + ".yaml"),
                                           "--out", dir + "/builtin", "--mode", "in-process"});
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  std::ifstream in(dir + "/builtin/summary.json");
  const double end_s = nlohmann::json::parse(in).at("sim_time_s");
  ASSERT_GT(end_s, 5.0);
  const std::string scenario = exported_floor(dir, floor, slope_deg, end_s);
  // Which FMU table holds each builtin table's columns.
  const std::vector<std::pair<std::string, std::string>> tables{
      {"vehicle_kinematics", "vehicle_state"},
      {"vehicle_state", "vehicle_state"},
      {"motor_state", "motor_state"},
      {"terrain_state", "terrain_state"}};
  for (const std::string mode : {"in-process", "distributed"}) {
    const std::string out = dir + "/" + mode;
    const ProcessResult r = run_cosim(
        {"run", scenario, "--out", out, "--mode", mode, "--domain", std::to_string(domain)});
    ASSERT_EQ(r.exit_code, 0) << mode << r.err;
    std::size_t compared = 0;
    for (const auto& [ours, theirs] : tables) {
      for (const std::string& column : columns_of(dir + "/builtin/run.db", ours)) {
        if (column == "vehicle_id") continue;
        const std::vector<std::string> expected =
            column_bits(dir + "/builtin/run.db", ours, column);
        ASSERT_GT(expected.size(), 50u) << ours << "." << column;
        EXPECT_EQ(column_bits(out + "/run.db", theirs, column), expected)
            << floor << " " << mode << ": " << theirs << "." << column << " against the builtin "
            << ours << "." << column;
        compared += expected.size();
      }
    }
    EXPECT_GT(compared, 1000u);
  }
}

TEST(FmuExported, OnTheFlatFloorTheyAreTheBuiltinModelsBitForBit) {
  expect_exported_floor_like_builtin("flat", 0.0, 144);
}
TEST(FmuExported, OnTheUpslopeTheyAreTheBuiltinModelsBitForBit) {
  expect_exported_floor_like_builtin("upslope", 3.0, 146);
}
TEST(FmuExported, OnTheDownslopeTheyAreTheBuiltinModelsBitForBit) {
  expect_exported_floor_like_builtin("downslope", -3.0, 147);
}

}  // namespace
}  // namespace cosim::testing
