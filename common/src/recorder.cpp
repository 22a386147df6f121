#include "cosim/recorder.hpp"

#include <sqlite3.h>
#include <sys/stat.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "cosim/version.hpp"

namespace cosim {
namespace {

std::string sqlite_message(sqlite3* db, const std::string& what) {
  return what + ": " + (db != nullptr ? sqlite3_errmsg(db) : "out of memory");
}

std::string create_table_sql(const TopicInfo& t) {
  std::string sql = "CREATE TABLE " + t.topic +
                    " (step INTEGER NOT NULL, sim_time_ns INTEGER NOT NULL, vehicle_id TEXT NOT "
                    "NULL, ";
  for (const std::string& column : t.columns) sql += column + " REAL NOT NULL, ";
  return sql + "PRIMARY KEY (step, vehicle_id)) WITHOUT ROWID";
}

/// A prepared INSERT into one table; binds fields in column order.
class RowInserter final : public RowSink {
 public:
  RowInserter(sqlite3* db, std::string table, const std::vector<std::string>& columns)
      : db_(db), table_(std::move(table)) {
    std::string names, marks;
    for (const auto& c : columns) {
      names += (names.empty() ? "" : ", ") + c;
      marks += marks.empty() ? "?" : ", ?";
    }
    const std::string sql = "INSERT INTO " + table_ + " (" + names + ") VALUES (" + marks + ")";
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK) {
      throw RecorderError(sqlite_message(db_, "prepare insert into " + table_));
    }
  }
  ~RowInserter() override { sqlite3_finalize(statement_); }
  RowInserter(const RowInserter&) = delete;
  RowInserter& operator=(const RowInserter&) = delete;

  void operator()(const char*, std::int64_t value) override {
    sqlite3_bind_int64(statement_, next_index_++, value);
  }
  void operator()(const char*, double value) override {
    sqlite3_bind_double(statement_, next_index_++, value);
  }
  void operator()(const char*, std::string_view value) override {
    sqlite3_bind_text(statement_, next_index_++, value.data(), static_cast<int>(value.size()),
                      SQLITE_TRANSIENT);
  }
  bool insert() override {
    const int rc = sqlite3_step(statement_);
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
    next_index_ = 1;
    if (rc == SQLITE_DONE) return true;
    if (rc == SQLITE_CONSTRAINT) return false;
    throw RecorderError(sqlite_message(db_, "insert into " + table_));
  }

 private:
  sqlite3* db_;
  std::string table_;
  sqlite3_stmt* statement_ = nullptr;
  int next_index_ = 1;
};

/// run.db: a table per topic, the `topics` and `columns` tables that describe them, the
/// `metadata` table; one transaction open between commits (WAL, synchronous NORMAL).
class SqliteStorage final : public StepStorage {
 public:
  explicit SqliteStorage(const std::string& path) {
    std::remove(path.c_str());
    for (const char* suffix : {"-wal", "-shm", "-journal"}) std::remove((path + suffix).c_str());
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) {
      const std::string message = sqlite_message(db_, path);
      sqlite3_close(db_);
      throw RecorderError(message);
    }
    // Someone reading the new file (`cosim info`, a test watching the run) may hold a lock
    // for a moment: wait for it rather than fail.
    sqlite3_busy_timeout(db_, 5000);
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=NORMAL");
    exec("BEGIN");
    in_transaction_ = true;
    // Which file it is, so that a recording deleted or replaced under it is noticed.
    path_ = path;
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
      device_ = st.st_dev;
      inode_ = st.st_ino;
    }
    exec("CREATE TABLE metadata (key TEXT PRIMARY KEY NOT NULL, value TEXT NOT NULL)");
  }
  ~SqliteStorage() override {
    inserters_.clear();
    if (in_transaction_) sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
    sqlite3_close(db_);
  }

  void create(const std::vector<TopicInfo>& topics) override {
    exec(
        "CREATE TABLE topics (topic TEXT PRIMARY KEY NOT NULL, type_name TEXT NOT NULL, "
        "writer TEXT NOT NULL, period_ns INTEGER NOT NULL)");
    exec(
        "CREATE TABLE columns (topic TEXT NOT NULL, name TEXT NOT NULL, unit TEXT NOT NULL, "
        "PRIMARY KEY (topic, name))");
    for (const TopicInfo& t : topics) {
      exec(create_table_sql(t));
      std::vector<std::string> columns{"step", "sim_time_ns", "vehicle_id"};
      columns.insert(columns.end(), t.columns.begin(), t.columns.end());
      inserters_.push_back(std::make_unique<RowInserter>(db_, t.topic, columns));
      tables_.push_back(t.topic);
    }
    RowInserter column_row(db_, "columns", {"topic", "name", "unit"});
    for (const TopicInfo& t : topics) {
      for (std::size_t c = 0; c < t.columns.size(); ++c) {
        column_row("topic", std::string_view(t.topic));
        column_row("name", std::string_view(t.columns[c]));
        column_row("unit", std::string_view(t.units[c]));
        column_row.insert();
      }
    }
    RowInserter topic_row(db_, "topics", {"topic", "type_name", "writer", "period_ns"});
    for (const TopicInfo& t : topics) {
      topic_row("topic", std::string_view(t.topic));
      topic_row("type_name", std::string_view(t.type_name));
      topic_row("writer", std::string_view(t.writer));
      topic_row("period_ns", static_cast<std::int64_t>(t.period_ns));
      topic_row.insert();
    }
  }
  RowSink& rows(std::size_t table) override { return *inserters_[table]; }
  void set_metadata(const std::string& key, const std::string& value) override {
    RowInserter row(db_, "metadata", {"key", "value"});
    row("key", std::string_view(key));
    row("value", std::string_view(value));
    if (!row.insert()) {
      exec("DELETE FROM metadata WHERE key = '" + key + "'");
      row("key", std::string_view(key));
      row("value", std::string_view(value));
      row.insert();
    }
  }
  void commit() override {
    if (!in_transaction_) return;
    exec("COMMIT");
    exec("BEGIN");
    // A recording deleted (or replaced) while it is written would take every step with it
    // when the run ends: fail now, naming it.
    struct stat st {};
    if (::stat(path_.c_str(), &st) != 0 || st.st_dev != device_ || st.st_ino != inode_)
      throw RecorderError(path_ +
                          ": the recording was deleted or replaced while the run was writing it; "
                          "what it held is lost");
  }
  void drop_after(SimTimeNs time_ns) override {
    for (const std::string& table : tables_)
      exec("DELETE FROM " + table + " WHERE sim_time_ns > " + std::to_string(time_ns));
  }
  void close() override {
    if (!in_transaction_) return;
    exec("COMMIT");
    in_transaction_ = false;
    // Back to a rollback journal: the WAL is checkpointed into run.db and removed, so a
    // finished recording is one file, and readers of it make no -wal/-shm beside it.
    exec("PRAGMA journal_mode=DELETE");
  }

 private:
  void exec(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string message = sql.substr(0, 60) + ": " + (error ? error : "?");
      sqlite3_free(error);
      throw RecorderError(message);
    }
  }

  sqlite3* db_ = nullptr;
  std::vector<std::unique_ptr<RowInserter>> inserters_;  ///< one per topic
  std::vector<std::string> tables_;
  bool in_transaction_ = false;
  std::string path_;
  dev_t device_ = 0;
  ino_t inode_ = 0;
};

}  // namespace

std::unique_ptr<StepStorage> open_sqlite_storage(const std::string& path) {
  return std::make_unique<SqliteStorage>(path);
}

std::vector<TopicInfo> Recorder::topics_of(const Scenario& s) {
  std::vector<TopicInfo> out;
  for (const TopicPlan& plan : s.structure.topics()) {
    const ComponentDecl& writer = *s.structure.find(plan.writer);
    TopicInfo t;
    t.topic = plan.topic;
    t.type_name = plan.type_name.empty() ? TopicTraits<SignalSample>::type_name : plan.type_name;
    t.writer = writer.participant.empty() ? writer.name : writer.participant;
    t.period_ns = writer.period_ns;
    t.columns = plan.outputs;
    for (const std::string& column : plan.outputs)
      t.units.push_back(writer.interface.output(column)->unit);
    out.push_back(std::move(t));
  }
  return out;
}

std::size_t Recorder::table_of(const std::string& topic) const {
  for (std::size_t i = 0; i < topics_.size(); ++i)
    if (topics_[i].topic == topic) return i;
  throw RecorderError("the recording has no table for topic " + topic);
}

Recorder::Recorder(const std::string& path, const Scenario& scenario, const std::string& mode)
    : Recorder(open_sqlite_storage(path), scenario, mode) {}

Recorder::Recorder(std::unique_ptr<StepStorage> storage, const Scenario& scenario,
                   const std::string& mode)
    : storage_(std::move(storage)), commit_interval_ns_(scenario.logger.commit_interval_ns) {
  topics_ = topics_of(scenario);
  storage_->create(topics_);
  const char* const typed[] = {TopicTraits<VehicleKinematics>::topic,
                               TopicTraits<MotorState>::topic, TopicTraits<TerrainState>::topic,
                               TopicTraits<VehicleState>::topic};
  for (std::size_t i = 0; i < 4; ++i) {
    typed_[i] = kNoTable;  // no motor named `motor`: each motor's table by table_of
    for (std::size_t t = 0; t < topics_.size(); ++t)
      if (topics_[t].topic == typed[i]) typed_[i] = t;
  }
  // Who plays each component: its kind, participant name, component, how it is played
  // (builtin, external, exec with its command line, replay with its recording) and where.
  static const char* const kImplementations[] = {"builtin", "replay", "external", "exec"};
  nlohmann::json participants = nlohmann::json::array();
  for (const ComponentConfig& c : scenario.components) {
    nlohmann::json p{{"role", c.kind},
                     {"name", c.name},
                     {"component", c.component},
                     {"implementation", kImplementations[static_cast<int>(c.implementation)]},
                     {"host", c.host}};
    if (c.implementation == Implementation::exec) p["exec"] = c.exec_command;
    if (c.implementation == Implementation::replay) p["replay"] = c.replay_path;
    participants.push_back(p);
  }
  participants.push_back({{"role", "logger"},
                          {"name", scenario.logger.name},
                          {"implementation", "builtin"},
                          {"host", scenario.logger.host}});
  set_metadata("schema_version", std::to_string(kRecordingSchemaVersion));
  set_metadata("tool_version", kVersion);
  set_metadata("scenario", scenario.name);
  set_metadata("scenario_file", scenario.file);
  set_metadata("scenario_text", scenario.text);
  set_metadata("mode", mode);
  set_metadata("participants", participants.dump());
  for (const ComponentConfig& c : scenario.components)
    for (const auto& [key, value] : c.setup->metadata) set_metadata(c.component + "." + key, value);
  set_metadata("outcome", "running");
  storage_->commit();
}

Recorder::~Recorder() = default;

void Recorder::set_metadata(const std::string& key, const std::string& value) {
  storage_->set_metadata(key, value);
}

void Recorder::note_pending(SimTimeNs time_ns) {
  if (pending_since_ns_ < 0) pending_since_ns_ = time_ns;
  if (time_ns > pending_latest_ns_) pending_latest_ns_ = time_ns;
  if (pending_latest_ns_ - pending_since_ns_ >= commit_interval_ns_) commit();
}

void Recorder::commit() {
  if (finished_) return;
  storage_->commit();
  if (pending_latest_ns_ > committed_time_ns_) committed_time_ns_ = pending_latest_ns_;
  pending_since_ns_ = -1;
}

void Recorder::finish(SimTimeNs final_time_ns, const std::string& outcome) {
  storage_->drop_after(final_time_ns);
  set_metadata("final_time_ns", std::to_string(final_time_ns));
  set_metadata("outcome", outcome);
  commit();
  storage_->close();
  finished_ = true;
}

}  // namespace cosim
