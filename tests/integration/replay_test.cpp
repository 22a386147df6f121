// Replay: a recorded motor stands in for the live one, in lockstep.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

/// The paper's flat scenario with the motor replayed from `recording`.
std::string write_replay_scenario(const std::string& dir, const std::string& recording) {
  std::string scenario = read_text(source_path("tests/fixtures/role_form/flat.yaml"));
  const std::string model_line = "  model: quasi_static";
  const auto at = scenario.find(model_line);
  EXPECT_NE(at, std::string::npos);
  scenario.replace(at, model_line.size(), "  replay: " + recording);
  const std::string path = dir + "/replay.yaml";
  std::ofstream(path) << scenario;
  return path;
}

void exec_sql(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

TEST(Replay, RecordedMotorGivesABitIdenticalVehicleState) {
  const std::string original = fresh_dir("replay-original");
  const std::string replayed = fresh_dir("replay-replayed");
  ASSERT_EQ(run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out", original, "--domain",
                       "120"})
                .exit_code,
            0);
  const std::string scenario = write_replay_scenario(replayed, original + "/run.db");
  const ProcessResult r = run_cosim({"run", scenario, "--out", replayed, "--domain", "121"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_tables_identical(replayed + "/run.db", original + "/run.db", 40,
                          {"vehicle_state", "motor_state", "terrain_state"});
}

TEST(Replay, AMissingRecordedStepFailsTheRunNamingTopicAndStep) {
  const std::string original = fresh_dir("replay-gap-original");
  const std::string replayed = fresh_dir("replay-gap-replayed");
  ASSERT_EQ(run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out", original, "--mode",
                       "in-process"})
                .exit_code,
            0);
  exec_sql(original + "/run.db", "DELETE FROM motor_state WHERE step = 17");
  const std::string scenario = write_replay_scenario(replayed, original + "/run.db");
  const ProcessResult r = run_cosim({"run", scenario, "--out", replayed, "--domain", "122"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("motor_state"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("step 17"), std::string::npos) << r.err;
  // What was completed before the gap is kept, without gaps: steps 0..n-1, n <= 17 (how
  // many of the last steps reached the logger before it was stopped depends on timing).
  const auto rows = table_bits(replayed + "/run.db", "vehicle_state");
  EXPECT_LE(rows.size(), 17u);
  EXPECT_GT(rows.size(), 0u);  // something was kept to check for gaps
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(rows[i][0], std::to_string(i));
}

TEST(Replay, InProcessReplayMatchesTheOriginalToo) {
  const std::string original = fresh_dir("replay-inproc-original");
  const std::string replayed = fresh_dir("replay-inproc-replayed");
  ASSERT_EQ(run_cosim({"run", source_path("configs/paper/upslope.yaml"), "--out", original,
                       "--mode", "in-process"})
                .exit_code,
            0);
  std::string scenario = read_text(source_path("tests/fixtures/role_form/upslope.yaml"));
  const std::string terrain = "terrain:\n";
  scenario.replace(scenario.find(terrain), terrain.size(),
                   "terrain:\n  replay: " + original + "/run.db\n");
  const std::string path = replayed + "/replay.yaml";
  std::ofstream(path) << scenario;
  const ProcessResult r = run_cosim({"run", path, "--out", replayed, "--mode", "in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_tables_identical(replayed + "/run.db", original + "/run.db", 40, {"vehicle_state"});
}

}  // namespace
}  // namespace cosim::testing
