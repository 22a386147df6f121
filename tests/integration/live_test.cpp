// `cosim topics`, `cosim participants` and `cosim echo` against a live distributed run.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "process.hpp"

namespace cosim::testing {
namespace {

using Clock = std::chrono::steady_clock;

/// The paper's flat floor at 50 ms for every role, running long enough to be watched.
std::string write_long_scenario(const std::string& dir, const std::string& extra = {}) {
  const std::string path = dir + "/live.yaml";
  std::ofstream(path) << R"(scenario: live-flat
drivetrain: { gear_ratio: 9.21, efficiency: 1.0, wheel_radius_m: 0.024 }
motor: { period_ms: 50, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }
vehicle: { period_ms: 50, mass_kg: 1.2, gravity_mps2: 9.81 }
terrain:
  period_ms: 50
  segments: [{ start_m: 0, slope_deg: 0.0, rolling_coefficient: 0.136 }]
drive: { power_on_s: 0, cutoff_s: 15, supply_voltage_v: 6.0 }
end: { max_time_s: 300, stop_when_at_rest: false }
)" << extra;
  return path;
}

/// A distributed `cosim run` in the background (5x real time); interrupted with SIGINT and
/// reaped on leaving the scope unless the test did so itself.
class LiveRun {
 public:
  LiveRun(const std::string& name, int domain, const std::string& extra_yaml = {})
      : dir_(fresh_dir(name)), scenario_(write_long_scenario(dir_, extra_yaml)), run_id_(name) {
    process_ = start_process(COSIM_BINARY,
                             {"run", scenario_, "--out", dir_, "--domain", std::to_string(domain),
                              "--realtime-factor", "5", "--run-id", run_id_});
  }
  ~LiveRun() {
    if (!reaped_) interrupt();
  }
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  /// Sends SIGINT and waits for the run to end.
  ProcessResult interrupt() {
    kill(process_.pid, SIGINT);
    reaped_ = true;
    return process_.wait();
  }
  const std::string& dir() const { return dir_; }
  const std::string& scenario() const { return scenario_; }
  const std::string& run_id() const { return run_id_; }

 private:
  std::string dir_, scenario_, run_id_;
  BackgroundProcess process_;
  bool reaped_ = false;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The cells of a table line: columns are separated by two or more spaces.
std::vector<std::string> cells_of(const std::string& line) {
  static const std::regex separator(" {2,}");
  return {std::sregex_token_iterator(line.begin(), line.end(), separator, -1),
          std::sregex_token_iterator()};
}

/// The rows of a table whose first cell is `key`, by that key (the header included).
std::map<std::string, std::vector<std::string>> rows_by(const std::string& out,
                                                        std::size_t key_column) {
  std::map<std::string, std::vector<std::string>> rows;
  for (const std::string& line : lines_of(out)) {
    const std::vector<std::string> cells = cells_of(line);
    if (cells.size() > key_column) rows[cells[key_column]] = cells;
  }
  return rows;
}

// Columns of `cosim participants`.
enum Column { kRun, kName, kRole, kState, kPeriod, kLastStep, kSimTime, kWaiting };

bool stepping(const std::map<std::string, std::vector<std::string>>& rows) {
  for (const char* name : {"motor", "vehicle", "terrain"}) {
    const auto row = rows.find(name);
    if (row == rows.end() || row->second.size() <= kLastStep) return false;
    if (row->second[kState] != "running" || row->second[kLastStep] == "-") return false;
  }
  return true;
}

/// Runs `cosim participants` until motor, vehicle and terrain report a completed step.
ProcessResult participants_once_stepping(int domain) {
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  ProcessResult r;
  do {
    r = run_cosim({"participants", "--domain", std::to_string(domain), "--seconds", "1"});
    if (r.exit_code != 0 || stepping(rows_by(r.out, kName))) break;
  } while (Clock::now() < deadline);
  return r;
}

/// A writers/readers cell "N (a, b, c)" as N and the names.
std::pair<int, std::set<std::string>> endpoint_cell(const std::string& cell) {
  std::smatch m;
  if (!std::regex_match(cell, m, std::regex(R"((\d+)(?: \((.*)\))?)"))) return {-1, {}};
  std::set<std::string> names;
  std::stringstream in(m[2].str());
  for (std::string name; std::getline(in, name, ',');) names.insert(name.substr(name[0] == ' '));
  return {std::stoi(m[1].str()), names};
}

using Names = std::set<std::string>;

void expect_topic(const std::map<std::string, std::vector<std::string>>& rows,
                  const std::string& topic, const std::string& type, const Names& writers,
                  const Names& readers, const std::string& run_id) {
  const auto row = rows.find(topic);
  ASSERT_NE(row, rows.end()) << topic;
  ASSERT_EQ(row->second.size(), 5u) << topic;
  EXPECT_EQ(row->second[1], type) << topic;
  EXPECT_EQ(row->second[4], run_id) << topic;  // the run's partition
  const auto [writer_count, writer_names] = endpoint_cell(row->second[2]);
  EXPECT_EQ(writer_names, writers) << topic;
  EXPECT_EQ(writer_count, static_cast<int>(writers.size())) << topic;
  const auto [reader_count, reader_names] = endpoint_cell(row->second[3]);
  for (const std::string& reader : readers) {
    EXPECT_EQ(reader_names.count(reader), 1u) << topic << " " << reader;
  }
  EXPECT_GE(reader_count, static_cast<int>(readers.size())) << topic;
}

void check_topics(const ProcessResult& r, const std::string& run_id) {
  ASSERT_EQ(r.exit_code, 0) << r.err;
  SCOPED_TRACE(r.out);
  const auto rows = rows_by(r.out, 0);
  const Names stepped{"logger", "motor", "terrain", "vehicle"};
  expect_topic(rows, "vehicle_kinematics", "cosim::VehicleKinematics", {"vehicle"},
               {"motor", "terrain"}, run_id);
  expect_topic(rows, "motor_state", "cosim::MotorState", {"motor"}, {"vehicle"}, run_id);
  expect_topic(rows, "terrain_state", "cosim::TerrainState", {"terrain"}, {"vehicle"}, run_id);
  expect_topic(rows, "vehicle_state", "cosim::VehicleState", {"vehicle"}, {}, run_id);
  // The logger takes the built-in participants' samples in blocks (docs/recording.md).
  expect_topic(rows, "vehicle_kinematics_record", "cosim::VehicleKinematicsBatch", {"vehicle"},
               {"logger"}, run_id);
  expect_topic(rows, "motor_state_record", "cosim::MotorStateBatch", {"motor"}, {"logger"}, run_id);
  expect_topic(rows, "terrain_state_record", "cosim::TerrainStateBatch", {"terrain"}, {"logger"},
               run_id);
  expect_topic(rows, "vehicle_state_record", "cosim::VehicleStateBatch", {"vehicle"}, {"logger"},
               run_id);
  expect_topic(rows, "participant_status", "cosim::ParticipantStatus", stepped, {"orchestrator"},
               run_id);
  expect_topic(rows, "run_control", "cosim::RunControl", {"orchestrator"}, stepped, run_id);
}

void check_participants(const ProcessResult& r, const std::string& run_id) {
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = rows_by(r.out, kName);
  ASSERT_TRUE(stepping(rows)) << r.out;
  for (const char* name : {"motor", "vehicle", "terrain"}) {
    const std::vector<std::string>& row = rows.at(name);
    EXPECT_EQ(row[kRun], run_id) << r.out;
    EXPECT_EQ(row[kRole], name) << r.out;
    EXPECT_GE(std::stoll(row[kLastStep]), 0) << r.out;
    EXPECT_NE(row[kSimTime], "-") << r.out;
  }
  ASSERT_EQ(rows.count("logger"), 1u) << r.out;
  EXPECT_EQ(rows.at("logger")[kRole], "logger") << r.out;
  // The logger records rather than steps: running from START until it commits.
  EXPECT_TRUE(rows.at("logger")[kState] == "ready" || rows.at("logger")[kState] == "running")
      << r.out;
}

/// The echoed vehicle_state lines as table_bits() rows (doubles as bit patterns).
std::vector<std::vector<std::string>> echoed_rows(const ProcessResult& r) {
  const std::vector<std::string> keys{"step",
                                      "sim_time_ns",
                                      "vehicle_id",
                                      "position_m",
                                      "velocity_mps",
                                      "acceleration_mps2",
                                      "tractive_force_n",
                                      "rolling_resistance_n",
                                      "grade_resistance_n",
                                      "aero_drag_n",
                                      "inertia_force_n"};
  std::vector<std::vector<std::string>> rows;
  for (const std::string& line : lines_of(r.out)) {
    const auto object = nlohmann::ordered_json::parse(line);
    EXPECT_TRUE(object.is_object()) << line;
    std::vector<std::string> row, order;
    for (const auto& [key, value] : object.items()) {
      order.push_back(key);
      row.push_back(json_cell_bits(value));
    }
    EXPECT_EQ(order, keys) << line;
    rows.push_back(row);
  }
  return rows;
}

void check_echo(const ProcessResult& r) {
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = echoed_rows(r);
  ASSERT_EQ(rows.size(), 5u) << r.out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(std::stoll(rows[i][0]), std::stoll(rows[i - 1][0]) + 1) << r.out;
  }
  for (const auto& row : rows) {
    EXPECT_EQ(std::stoll(row[1]), std::stoll(row[0]) * 50'000'000) << r.out;
    EXPECT_EQ(row[2], "ev1");
  }
}

void check_status_echo(const ProcessResult& r, const std::string& run_id) {
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<std::string> names;
  for (const std::string& line : lines_of(r.out)) {
    const auto status = nlohmann::ordered_json::parse(line);
    EXPECT_EQ(status.begin().key(), "run_id") << line;
    EXPECT_EQ(status.at("run_id"), run_id) << line;
    EXPECT_TRUE(status.at("state").is_string()) << line;
    names.insert(status.at("name").get<std::string>());
  }
  // Each one's current state arrives on joining, then every change and progress report.
  EXPECT_EQ(names, (std::set<std::string>{"logger", "motor", "terrain", "vehicle"})) << r.out;
}

TEST(LiveCommands, TopicsParticipantsAndEchoLookIntoARunningRun) {
  LiveRun run("live-commands", 150);
  check_participants(participants_once_stepping(150), run.run_id());
  // One command at a time: Fast DDS 2.9 discovers slowly (seconds) when many participants
  // join a domain at the same instant, and each of these joins with two (discovery.hpp).
  check_topics(run_cosim({"topics", "--domain", "150", "--seconds", "2"}), run.run_id());
  const ProcessResult echoed =
      run_cosim({"echo", "vehicle_state", "--domain", "150", "--count", "5", "--seconds", "30"});
  check_echo(echoed);
  check_status_echo(
      run_cosim({"echo", "participant_status", "--domain", "150", "--seconds", "1.5"}),
      run.run_id());
  const ProcessResult this_run =
      run_cosim({"participants", "--domain", "150", "--seconds", "1", "--run-id", run.run_id()});
  EXPECT_EQ(rows_by(this_run.out, kName).count("vehicle"), 1u) << this_run.out;
  const ProcessResult other_run =
      run_cosim({"participants", "--domain", "150", "--seconds", "0.5", "--run-id", "another-run"});
  EXPECT_EQ(other_run.out, "domain 150: no participant status\n");

  const ProcessResult r = run.interrupt();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_TRUE(processes_matching(run.scenario()).empty()) << "a process was left running";
  // What echo printed is what the logger recorded, bit for bit.
  const auto recorded = table_bits(run.dir() + "/run.db", "vehicle_state");
  for (const auto& row : echoed_rows(echoed)) {
    const auto same_step = std::find_if(recorded.begin(), recorded.end(),
                                        [&](const auto& rec) { return rec[0] == row[0]; });
    ASSERT_NE(same_step, recorded.end()) << "step " << row[0] << " not recorded";
    EXPECT_EQ(*same_step, row);
  }
}

TEST(LiveCommands, TwoRunsOnOneDomainAreListedApartAndEachCanBePicked) {
  // Two runs on one domain, told apart by their vehicles: run B drives ev7 alone.
  LiveRun a("live-run-a", 83);
  LiveRun b("live-run-b", 83, "vehicles: [ev7]\n");
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  // Each run's participants under its run id, both in one listing.
  std::set<std::string> runs;
  while (runs.size() < 2 && Clock::now() < deadline) {
    runs.clear();
    const ProcessResult all = run_cosim({"participants", "--domain", "83", "--seconds", "1"});
    ASSERT_EQ(all.exit_code, 0) << all.err;
    for (const std::string& line : lines_of(all.out)) {
      const std::vector<std::string> cells = cells_of(line);
      if (cells.size() > kRole && cells[kName] == "vehicle") runs.insert(cells[kRun]);
    }
  }
  EXPECT_EQ(runs, (std::set<std::string>{a.run_id(), b.run_id()}));
  // `topics` has a row per topic and run; with --run-id, that run's rows only.
  const ProcessResult topics = run_cosim({"topics", "--domain", "83", "--seconds", "2"});
  ASSERT_EQ(topics.exit_code, 0) << topics.err;
  std::set<std::string> state_runs;
  for (const std::string& line : lines_of(topics.out)) {
    const std::vector<std::string> cells = cells_of(line);
    if (cells.size() == 5 && cells[0] == "vehicle_state") state_runs.insert(cells[4]);
  }
  EXPECT_EQ(state_runs, (std::set<std::string>{a.run_id(), b.run_id()})) << topics.out;
  const ProcessResult only_b =
      run_cosim({"topics", "--domain", "83", "--seconds", "2", "--run-id", b.run_id()});
  ASSERT_EQ(only_b.exit_code, 0) << only_b.err;
  check_topics(only_b, b.run_id());
  EXPECT_EQ(only_b.out.find(a.run_id()), std::string::npos) << only_b.out;
  // echo --run-id: that run's samples only.
  const ProcessResult echoed = run_cosim({"echo", "vehicle_state", "--domain", "83", "--run-id",
                                          b.run_id(), "--count", "20", "--seconds", "30"});
  ASSERT_EQ(echoed.exit_code, 0) << echoed.err;
  const auto rows = echoed_rows(echoed);
  ASSERT_EQ(rows.size(), 20u) << echoed.out;
  for (const auto& row : rows) EXPECT_EQ(row[2], "ev7") << echoed.out;
}

TEST(LiveCommands, EchoOfABatchedTopicPrintsItsSamplesOneByOne) {
  LiveRun run("live-batched", 106, "network: { samples: batched }\n");
  const ProcessResult echoed = run_cosim(
      {"echo", "vehicle_state_batch", "--domain", "106", "--count", "5", "--seconds", "30"});
  check_echo(echoed);
  const ProcessResult r = run.interrupt();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const auto recorded = table_bits(run.dir() + "/run.db", "vehicle_state");
  for (const auto& row : echoed_rows(echoed)) {
    EXPECT_NE(std::find(recorded.begin(), recorded.end(), row), recorded.end())
        << "step " << row[0] << " was echoed but not recorded as echoed";
  }
}

TEST(LiveCommands, EchoOfAnUnknownTopicIsOneLineAndExitCode2) {
  const ProcessResult r = run_cosim({"echo", "wheel_state", "--domain", "151"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err,
            "echo: unknown topic 'wheel_state' (known: vehicle_kinematics, motor_state, "
            "terrain_state, vehicle_state, vehicle_kinematics_batch, motor_state_batch, "
            "terrain_state_batch, vehicle_state_batch, participant_status, run_control; a "
            "component's NAME_state with --scenario FILE)\n");
}

TEST(LiveCommands, AnEmptyDomainHasNoTopicsParticipantsOrSamples) {
  const ProcessResult topics = run_cosim({"topics", "--domain", "152", "--seconds", "0.5"});
  EXPECT_EQ(topics.exit_code, 0) << topics.err;
  EXPECT_EQ(topics.out, "domain 152: 0 participant(s), 0 topic(s)\n");
  const ProcessResult participants =
      run_cosim({"participants", "--domain", "152", "--seconds", "0.5"});
  EXPECT_EQ(participants.exit_code, 0) << participants.err;
  EXPECT_EQ(participants.out, "domain 152: no participant status\n");
  const ProcessResult echo =
      run_cosim({"echo", "motor_state", "--domain", "152", "--seconds", "0.5"});
  EXPECT_EQ(echo.exit_code, 0) << echo.err;
  EXPECT_EQ(echo.out, "");
}

}  // namespace
}  // namespace cosim::testing
