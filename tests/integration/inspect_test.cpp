// `cosim info`, `cosim export` and `cosim replay` on real recordings.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cosim/dds.hpp"
#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kTables{"vehicle_kinematics", "motor_state", "terrain_state",
                                       "vehicle_state"};

/// A recording of the paper's upslope, made once for the whole suite.
const std::string& recording() {
  static const std::string path = [] {
    const std::string dir = fresh_dir("inspect-recording");
    const ProcessResult r = run_cosim(
        {"run", source_path("configs/paper/upslope.yaml"), "--out", dir, "--mode", "in-process"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir + "/run.db";
  }();
  return path;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, separator)) out.push_back(item);
  return out;
}

/// A CSV cell as table_bits() writes it: doubles as their bit pattern.
std::string as_bits(const std::string& cell, bool is_double) {
  if (!is_double) return cell;
  return double_bits(std::strtod(cell.c_str(), nullptr));
}

TEST(Export, CsvOfEveryTableEqualsTheDatabaseBitForBit) {
  for (const std::string& table : kTables) {
    const std::string out = fresh_dir("export-" + table) + "/t.csv";
    const ProcessResult r = run_cosim({"export", recording(), "--topic", table, "--out", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(out);
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line, ',');
    EXPECT_EQ(header[0], "step");
    EXPECT_EQ(header[1], "sim_time_ns");
    EXPECT_EQ(header[2], "vehicle_id");
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) {
      std::vector<std::string> row;
      const std::vector<std::string> cells = split(line, ',');
      for (std::size_t c = 0; c < cells.size(); ++c) row.push_back(as_bits(cells[c], c > 2));
      rows.push_back(row);
    }
    EXPECT_EQ(rows, table_bits(recording(), table)) << table;
  }
}

TEST(Export, JsonLinesOfEveryTableEqualTheDatabaseBitForBit) {
  for (const std::string& table : kTables) {
    const ProcessResult r =
        run_cosim({"export", recording(), "--topic", table, "--format", "json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::vector<std::string>> rows;
    for (const std::string& line : split(r.out, '\n')) {
      const auto object = nlohmann::ordered_json::parse(line);
      std::vector<std::string> row;
      for (const auto& item : object.items()) row.push_back(json_cell_bits(item.value()));
      rows.push_back(row);
    }
    EXPECT_EQ(rows, table_bits(recording(), table)) << table;
  }
}

TEST(Info, NamesScenarioTopicsCountsAndWriters) {
  const ProcessResult r = run_cosim({"info", recording()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("paper-upslope"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cosim::VehicleState"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("10.4 s"), std::string::npos) << r.out;  // the run's end
  EXPECT_NE(r.out.find("53 (0 to 52): 53 vehicle_state samples of 1 vehicle(s)"),
            std::string::npos)
      << r.out;
  for (const std::string& table : kTables) EXPECT_NE(r.out.find(table), std::string::npos);
}

TEST(Info, CountsStepsAndVehiclesApartForAFleet) {
  const std::string dir = fresh_dir("info-fleet");
  ASSERT_EQ(run_cosim({"run", source_path("configs/examples/fleet_masses.yaml"), "--out", dir,
                       "--mode", "in-process"})
                .exit_code,
            0);
  const long long rows = recorded_rows(dir + "/run.db");
  const long long steps = query_integer(dir + "/run.db",
                                        "SELECT MAX(step) - MIN(step) + 1 FROM vehicle_state", -1);
  ASSERT_GT(steps, 10);
  ASSERT_EQ(rows, 3 * steps);  // three vehicles, each every step
  const ProcessResult r = run_cosim({"info", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(steps) + " (0 to " + std::to_string(steps - 1) + "): " +
                       std::to_string(rows) + " vehicle_state samples of 3 vehicle(s)"),
            std::string::npos)
      << r.out;
}

/// Recordings that cannot be read, and what the one-line error must name.
std::vector<std::pair<std::string, std::string>> unreadable_recordings() {
  const std::string dir = fresh_dir("unreadable");
  const std::string text_file = dir + "/text.db";
  std::ofstream(text_file) << "this is not a database\n";
  const std::string newer = dir + "/newer.db";
  fs::copy_file(recording(), newer);
  sqlite3* db = nullptr;
  sqlite3_open(newer.c_str(), &db);
  sqlite3_exec(db, "UPDATE metadata SET value = '99' WHERE key = 'schema_version'", nullptr,
               nullptr, nullptr);
  sqlite3_close(db);
  return {{dir + "/missing.db", "no such file"},
          {text_file, "not a cosim recording"},
          {newer, "schema version 99 is newer"}};
}

TEST(Info, ARunFolderStandsForItsRecordingAndAFolderWithoutOneIsNamed) {
  const std::string run = fs::path(recording()).parent_path().string();
  const ProcessResult info = run_cosim({"info", run});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_EQ(info.out.substr(0, info.out.find('\n')), run + "/run.db");
  const ProcessResult exported = run_cosim({"export", run, "--topic", "motor_state"});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_EQ(std::count(exported.out.begin(), exported.out.end(), '\n'),
            static_cast<long>(table_bits(recording(), "motor_state").size()) + 1);
  const std::string empty = fresh_dir("info-empty-folder");
  const ProcessResult none = run_cosim({"info", empty});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err, empty + ": a folder without run.db (give a recording or a run folder)\n");
}

TEST(Cli, AnUnknownCommandIsNamedWithTheCommandsThereAre) {
  const ProcessResult r = run_cosim({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("unknown command `frobnicate` (commands: run, sweep, check, info, export"),
            std::string::npos)
      << r.err;
}

TEST(InspectErrors, UnreadableRecordingsGiveOneLineAndExitCode2) {
  for (const auto& [path, problem] : unreadable_recordings()) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"info", path},
          std::vector<std::string>{"export", path, "--topic", "vehicle_state"}}) {
      const ProcessResult r = run_cosim(args);
      EXPECT_EQ(r.exit_code, 2) << args[0] << " " << path;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
    }
  }
}

TEST(InspectErrors, UnknownTopicIsNamedWithTheRecordedOnes) {
  const ProcessResult r = run_cosim({"export", recording(), "--topic", "wheel_state"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("wheel_state"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("motor_state"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cosim::testing

namespace cosim::testing {
namespace {

TEST(ReplayCommand, PublishesEveryRecordedSampleIntoALiveDomain) {
  DdsParticipant dds(123, "replay-test-reader");
  auto reader = dds.reader<MotorState>(QosKind::step_data);
  const ProcessResult r =
      run_cosim({"replay", recording(), "--topics", "motor_state", "--domain", "123"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> steps;
  reader->take_all(
      [&](const MotorState& s, const SampleOrigin&) { steps.push_back(std::to_string(s.step())); });
  const auto rows = table_bits(recording(), "motor_state");
  ASSERT_EQ(steps.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(steps[i], rows[i][0]);
}

TEST(ReplayCommand, LogsAsItself) {
  // Nobody reads in this domain: it warns, under its own name.
  const ProcessResult r =
      run_cosim({"replay", recording(), "--topics", "motor_state", "--domain", "109"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("[cosim/replay] no reader of motor_state in domain 109"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("[cosim/launcher]"), std::string::npos) << r.err;
}

TEST(ReplayCommand, PublishesBatchesWhenTheScenarioOfItsNetworkIsBatched) {
  const std::string dir = fresh_dir("replay-batched");
  const std::string scenario = dir + "/batched.yaml";
  std::ofstream(scenario) << "scenario: batched\nmotor: { max_tractive_force_n: 2.8, "
                             "wheel_torque_slope_nm_per_mps: 0.0284 }\n"
                             "network: { samples: batched }\n";
  DdsParticipant dds(107, "replay-test-reader");
  auto reader = dds.reader<MotorStateBatch>(QosKind::step_batch);
  const ProcessResult r = run_cosim({"replay", recording(), "--topics", "motor_state", "--domain",
                                     "107", "--network-of", scenario});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> steps;
  reader->take_all([&](const MotorStateBatch& batch, const SampleOrigin&) {
    for (const MotorState& s : batch.items()) steps.push_back(std::to_string(s.step()));
  });
  const auto rows = table_bits(recording(), "motor_state");
  ASSERT_EQ(steps.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(steps[i], rows[i][0]);
}

TEST(ReplayCommand, PublishesAComponentsTableAsSignalSamplesOfItsPortValues) {
  const std::string dir = fresh_dir("replay-component");
  ASSERT_EQ(run_cosim({"run", source_path("tests/fixtures/camera_flat.yaml"), "--out", dir,
                       "--mode", "in-process"})
                .exit_code,
            0);
  DdsParticipant dds(104, "replay-test-reader");
  auto reader = dds.reader<SignalSample>(QosKind::step_data, "camera_state");
  const ProcessResult r =
      run_cosim({"replay", dir + "/run.db", "--topics", "camera_state", "--domain", "104"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each sample as the table's row: step, time, vehicle and the port values, bit for bit.
  std::map<std::uint64_t, std::vector<std::string>> by_step;
  reader->take_all([&](const SignalSample& s, const SampleOrigin&) {
    std::vector<std::string> row{std::to_string(s.step()), std::to_string(s.sim_time_ns()),
                                 s.vehicle_id().to_string()};
    for (double v : s.values()) row.push_back(double_bits(v));
    by_step[s.step()] = row;
  });
  const auto rows = table_bits(dir + "/run.db", "camera_state");
  ASSERT_GT(rows.size(), 50u);
  ASSERT_EQ(by_step.size(), rows.size());
  std::size_t i = 0;
  for (const auto& [step, row] : by_step) EXPECT_EQ(row, rows[i++]) << "step " << step;
}

}  // namespace
}  // namespace cosim::testing
