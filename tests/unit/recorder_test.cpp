// The recorder behind its storage interface (cosim/recorder.hpp): what it hands the storage
// (tables from the structure's ports, metadata, rows, commits, the cut at the run's end),
// checked against a storage that keeps everything in memory. The SQLite storage itself is
// exercised by every run that writes run.db (integration tests, baseline checksums), and
// here where a file system event must be met at an exact write.
#include "cosim/recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <map>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>

#include "test_helpers.hpp"

namespace cosim {
namespace {

/// Keeps what the recorder stores: rows as text cells, keyed like run.db by (step, vehicle).
class MemoryStorage final : public StepStorage {
 public:
  struct Table {
    std::vector<std::vector<std::string>> rows;
    std::set<std::pair<std::string, std::string>> keys;  ///< (step, vehicle_id)
  };
  class Rows final : public RowSink {
   public:
    explicit Rows(Table& table) : table_(table) {}
    void operator()(const char*, std::int64_t v) override { row_.push_back(std::to_string(v)); }
    void operator()(const char*, double v) override { row_.push_back(std::to_string(v)); }
    void operator()(const char*, std::string_view v) override { row_.emplace_back(v); }
    bool insert() override {
      std::vector<std::string> row;
      row.swap(row_);
      if (!table_.keys.insert({row.at(0), row.at(2)}).second) return false;
      table_.rows.push_back(std::move(row));
      return true;
    }

   private:
    Table& table_;
    std::vector<std::string> row_;
  };

  void create(const std::vector<TopicInfo>& topics) override {
    created = topics;
    tables.resize(topics.size());
    for (Table& t : tables) sinks.push_back(std::make_unique<Rows>(t));
  }
  RowSink& rows(std::size_t table) override { return *sinks.at(table); }
  void set_metadata(const std::string& key, const std::string& value) override {
    metadata[key] = value;
  }
  void commit() override {
    if (commits == fail_at_commit) throw RecorderError("COMMIT: database or disk is full");
    ++commits;
  }
  void drop_after(SimTimeNs time_ns) override {
    for (Table& t : tables)
      t.rows.erase(std::remove_if(t.rows.begin(), t.rows.end(),
                                  [&](const auto& row) { return std::stoll(row.at(1)) > time_ns; }),
                   t.rows.end());
  }
  void close() override { closed = true; }
  std::string salvage(const std::string& outcome) override {
    metadata["outcome"] = outcome;
    closed = true;
    return {};
  }

  std::vector<TopicInfo> created;
  std::vector<Table> tables;
  std::vector<std::unique_ptr<Rows>> sinks;
  std::map<std::string, std::string> metadata;
  int commits = 0;
  int fail_at_commit = -1;  ///< the commit (counting from 0) that fails, as a full disk does
  bool closed = false;
};

Scenario camera_cruise() {
  return load_scenario(test::source_path("configs/examples/camera_cruise.yaml"));
}

SignalSample pack_sample(Step n, double soc) {
  SignalSample s;
  s.vehicle_id("ev1");
  s.step(static_cast<std::uint64_t>(n));
  s.sim_time_ns(n * 1'000'000);  // the pack's 1 ms
  s.values({7.9, soc, 0.5, 8.0, 0.0, 0.0, 0.0});
  return s;
}

TEST(RecorderStorage, TablesComeFromTheStructuresPortsWithTheirUnits) {
  auto storage = std::make_unique<MemoryStorage>();
  MemoryStorage& memory = *storage;
  const Recorder recorder(std::move(storage), camera_cruise(), "test");
  std::vector<std::string> topics;
  for (const TopicInfo& t : memory.created) topics.push_back(t.topic);
  EXPECT_EQ(topics, (std::vector<std::string>{"vehicle_kinematics", "vehicle_state", "motor_state",
                                              "motor_supply", "terrain_state", "pack_state",
                                              "camera_state", "cruise_state"}));
  const TopicInfo& pack = memory.created.at(recorder.table_of("pack_state"));
  EXPECT_EQ(pack.type_name, "cosim::SignalSample");
  EXPECT_EQ(pack.writer, "pack");
  EXPECT_EQ(pack.period_ns, 1'000'000);
  ASSERT_EQ(pack.columns.size(), pack.units.size());
  EXPECT_EQ(pack.columns.front(), "terminal_voltage_v");
  EXPECT_EQ(pack.units.front(), "V");
  EXPECT_EQ(memory.metadata.at("schema_version"), std::to_string(kRecordingSchemaVersion));
  EXPECT_EQ(memory.metadata.at("scenario"), "camera-cruise");
  EXPECT_EQ(memory.metadata.at("outcome"), "running");
  const nlohmann::json participants = nlohmann::json::parse(memory.metadata.at("participants"));
  ASSERT_EQ(participants.size(), 7u);
  // Who plays each: here every one is the project's own, on the launcher's machine.
  for (const auto& p : participants) {
    EXPECT_EQ(p["implementation"], "builtin") << p.dump();
    EXPECT_EQ(p["host"], "") << p.dump();
  }
  EXPECT_EQ(participants[0]["component"], "vehicle");
  EXPECT_EQ(participants.back()["role"], "logger");
  EXPECT_EQ(memory.commits, 1);  // the tables and metadata, before any sample
}

TEST(RecorderStorage, RowsGoToTheirTopicsTableAndCommitsFollowTheCommitInterval) {
  Scenario scenario = camera_cruise();
  scenario.logger.commit_interval_ns = 10'000'000;  // 10 ms
  auto storage = std::make_unique<MemoryStorage>();
  MemoryStorage& memory = *storage;
  Recorder recorder(std::move(storage), scenario, "test");
  const std::size_t pack = recorder.table_of("pack_state");
  for (Step n = 0; n < 25; ++n) ASSERT_TRUE(recorder.record(pack, pack_sample(n, 0.85)));
  EXPECT_FALSE(recorder.record(pack, pack_sample(3, 0.5)));  // a step already held
  EXPECT_EQ(memory.tables.at(pack).rows.size(), 25u);
  EXPECT_EQ(memory.tables.at(pack).rows.front().at(2), "ev1");
  // Rows spanning 10 ms were committed at 10 ms and 21 ms (0-10, 11-21).
  EXPECT_EQ(memory.commits, 1 + 2);
  EXPECT_EQ(recorder.committed_time_ns(), 21'000'000);
}

TEST(RecorderStorage, FinishingCutsTheRowsPastTheEndWritesTheOutcomeAndCloses) {
  auto storage = std::make_unique<MemoryStorage>();
  MemoryStorage& memory = *storage;
  Recorder recorder(std::move(storage), camera_cruise(), "test");
  const std::size_t pack = recorder.table_of("pack_state");
  for (Step n = 0; n < 10; ++n) recorder.record(pack, pack_sample(n, 0.85));
  recorder.finish(6'000'000, "completed");
  EXPECT_EQ(memory.tables.at(pack).rows.size(), 7u);  // steps 0..6
  EXPECT_EQ(memory.metadata.at("final_time_ns"), "6000000");
  EXPECT_EQ(memory.metadata.at("outcome"), "completed");
  EXPECT_TRUE(memory.closed);
}

TEST(RecorderStorage, AFailedCommitMarksTheOutcomeFailedAndSaysWhatIsKept) {
  Scenario scenario = camera_cruise();
  scenario.logger.commit_interval_ns = 10'000'000;  // 10 ms
  auto storage = std::make_unique<MemoryStorage>();
  MemoryStorage& memory = *storage;
  memory.fail_at_commit = 2;  // the tables' commit and 0-10 ms succeed, 11-21 ms does not
  Recorder recorder(std::move(storage), scenario, "test");
  const std::size_t pack = recorder.table_of("pack_state");
  std::string message;
  try {
    for (Step n = 0; n < 25; ++n) recorder.record(pack, pack_sample(n, 0.85));
  } catch (const RecorderError& e) {
    message = e.what();
  }
  EXPECT_EQ(message,
            "COMMIT: database or disk is full; what was committed (samples up to t = 0.01 s) is "
            "kept, outcome marked failed");
  EXPECT_EQ(memory.metadata.at("outcome"), "failed: COMMIT: database or disk is full");
  EXPECT_EQ(recorder.committed_time_ns(), 10'000'000);
  EXPECT_TRUE(memory.closed);
  // Nothing more is taken, and finishing later changes nothing.
  EXPECT_THROW(recorder.record(pack, pack_sample(30, 0.85)), RecorderError);
  recorder.finish(30'000'000, "completed");
  EXPECT_EQ(memory.metadata.at("outcome"), "failed: COMMIT: database or disk is full");
}

// A run.db deleted mid-run makes SQLite's next write fail ("disk I/O error": it cannot open
// the journal of a file that is gone), usually before the next commit looks at the file:
// whichever comes first, the error names the deletion, not the write.
TEST(RecorderSqlite, ADeletedRecordingIsNamedAsDeletedWhicheverWriteNoticesIt) {
  char folder[] = "/tmp/cosim-recorder-XXXXXX";
  ASSERT_NE(::mkdtemp(folder), nullptr);
  const std::string path = std::string(folder) + "/run.db";
  Scenario scenario = camera_cruise();
  scenario.logger.commit_interval_ns = 10'000'000;  // 10 ms
  Recorder recorder(path, scenario, "test");
  const std::size_t pack = recorder.table_of("pack_state");
  for (Step n = 0; n < 15; ++n) recorder.record(pack, pack_sample(n, 0.85));  // one commit
  ASSERT_GE(recorder.committed_time_ns(), 0);
  ASSERT_EQ(std::remove(path.c_str()), 0);
  std::string message;
  try {
    for (Step n = 15; n < 40; ++n) recorder.record(pack, pack_sample(n, 0.85));
  } catch (const RecorderError& e) {
    message = e.what();
  }
  EXPECT_EQ(message, path +
                         ": the recording was deleted or replaced while the run was writing it; "
                         "what it held is lost");
  // What was left beside it goes too: the folder is empty again.
  EXPECT_EQ(::rmdir(folder), 0);
}

}  // namespace
}  // namespace cosim
