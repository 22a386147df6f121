#include "cosim/recorder.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <spdlog/fmt/fmt.h>

#include "cosim/version.hpp"

namespace cosim {
namespace {

std::string sqlite_message(sqlite3* db, const std::string& what) {
  return what + ": " + (db != nullptr ? sqlite3_errmsg(db) : "out of memory");
}

/// The file a connection writes, to begin its error messages with.
std::string file_of(sqlite3* db) {
  const char* name = db != nullptr ? sqlite3_db_filename(db, "main") : nullptr;
  return name != nullptr ? name : "run.db";
}

/// Removes `file` if it is there: "" when it is gone, else why it is not.
std::string remove_if_present(const std::string& file) {
  if (::unlink(file.c_str()) == 0 || errno == ENOENT) return {};
  return file + ": cannot remove: " + std::strerror(errno);
}

/// Sets `key` to `value` in the entry of participant `name` of the `participants`
/// metadata (a JSON list); false when nothing changed.
bool set_in_participants(nlohmann::json& participants, const std::string& name,
                         const std::string& key, const nlohmann::json& value) {
  bool changed = false;
  for (auto& p : participants)
    if (p.value("name", "") == name && (!p.contains(key) || p[key] != value)) {
      p[key] = value;
      changed = true;
    }
  return changed;
}

std::string create_table_sql(const TopicInfo& t) {
  std::string sql = "CREATE TABLE " + t.topic +
                    " (step INTEGER NOT NULL, sim_time_ns INTEGER NOT NULL, vehicle_id TEXT NOT "
                    "NULL, ";
  for (const std::string& column : t.columns) sql += column + " REAL NOT NULL, ";
  return sql + "PRIMARY KEY (step, vehicle_id)) WITHOUT ROWID";
}

}  // namespace

void prepare_sqlite_for_recording() {
  // SQLITE_MISUSE once SQLite is initialised: the statistics then stay as they are.
  sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0);
}

namespace {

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
      throw RecorderError(file_of(db_) + ": " + sqlite_message(db_, "prepare insert into " + table_));
    }
    columns_ = static_cast<int>(columns.size());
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
    // Every column is bound anew for each row (bindings are not cleared between rows: a
    // row bound short would repeat its predecessor's values, so it is refused).
    if (next_index_ != columns_ + 1) {
      const int bound = next_index_ - 1;
      next_index_ = 1;
      throw RecorderError(file_of(db_) + ": insert into " + table_ + " bound " +
                          std::to_string(bound) + " of its " + std::to_string(columns_) +
                          " columns");
    }
    const int rc = sqlite3_step(statement_);
    sqlite3_reset(statement_);
    next_index_ = 1;
    if (rc == SQLITE_DONE) return true;
    if (rc == SQLITE_CONSTRAINT) return false;
    throw RecorderError(file_of(db_) + ": " + sqlite_message(db_, "insert into " + table_));
  }

 private:
  sqlite3* db_;
  std::string table_;
  sqlite3_stmt* statement_ = nullptr;
  int columns_ = 0;
  int next_index_ = 1;
};

/// Space kept free beside the recording while it is written, given back when a write fails
/// so that the failure itself can still be recorded (the outcome, in a full file system).
constexpr off_t kReserveBytes = 64 * 1024;

/// run.db: a table per topic, the `topics` and `columns` tables that describe them, the
/// `metadata` table; one transaction open between commits.
///
/// The journal is a rollback journal kept between commits (PERSIST), not a WAL: a commit
/// writes run.db itself, so whatever fails later (a full disk, a killed process) run.db
/// alone holds every committed step. With a WAL the committed pages stayed in run.db-wal
/// until a checkpoint, which a full disk prevents.
class SqliteStorage final : public StepStorage {
 public:
  explicit SqliteStorage(const std::string& path) : path_(path), reserve_path_(path + "-reserve") {
    std::remove(path.c_str());
    for (const char* suffix : {"-wal", "-shm", "-journal", "-reserve"})
      std::remove((path + suffix).c_str());
    // A recorder is used by one thread at a time (it is not thread-safe itself): SQLite's
    // own lock around every call of the connection is not needed (NOMUTEX).
    if (sqlite3_open_v2(path.c_str(), &db_,
                        SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                        nullptr) != SQLITE_OK) {
      const std::string message = sqlite_message(db_, path);
      sqlite3_close(db_);
      throw RecorderError(message);
    }
    // Someone reading the new file (`cosim info`, a test watching the run) may hold a lock
    // for a moment: wait for it rather than fail.
    sqlite3_busy_timeout(db_, 5000);
    // 16 KiB pages: a fleet's rows go in about a fifth faster than with 4 KiB pages (fewer
    // page splits per row), at the cost of a few pages' slack per table.
    exec("PRAGMA page_size=16384");
    exec("PRAGMA journal_mode=PERSIST");
    exec("PRAGMA synchronous=NORMAL");
    reserve();
    exec("BEGIN");
    in_transaction_ = true;
    // Which file it is, so that a recording deleted or replaced under it is noticed.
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
    std::remove(reserve_path_.c_str());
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
    if (std::string gone = lost(); !gone.empty()) throw RecorderError(gone);
  }
  std::string lost() const override {
    struct stat st {};
    if (::stat(path_.c_str(), &st) == 0 && st.st_dev == device_ && st.st_ino == inode_) return {};
    return path_ + ": the recording was deleted or replaced while the run was writing it; what it "
                   "held is lost";
  }
  void drop_after(SimTimeNs time_ns) override {
    for (const std::string& table : tables_)
      exec("DELETE FROM " + table + " WHERE sim_time_ns > " + std::to_string(time_ns));
  }
  void close() override {
    if (!in_transaction_) return;
    exec("COMMIT");
    in_transaction_ = false;
  }
  void tidy() override {
    // The kept journal is removed, so that a finished recording is one file (a journal
    // left behind holds nothing: PERSIST zeroes it at each commit).
    sqlite3_exec(db_, "PRAGMA journal_mode=DELETE", nullptr, nullptr, nullptr);
    if (const std::string problem = remove_if_present(path_ + "-journal"); !problem.empty())
      throw RecorderError(problem);
    release_reserve();
  }
  std::string salvage(const std::string& outcome) override {
    inserters_.clear();  // no statement may hold the transaction open
    // What the failed transaction wrote is rolled back from the journal: run.db holds
    // what the last commit made durable. The reserve makes room to write the outcome.
    if (in_transaction_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    in_transaction_ = false;
    try {
      release_reserve();
    } catch (const RecorderError&) {
    }
    if (!lost().empty()) {
      // Nowhere to write the outcome. A journal whose recording is gone holds nothing
      // anyone can use: it goes too.
      if (::access(path_.c_str(), F_OK) != 0) std::remove((path_ + "-journal").c_str());
      return {};
    }
    try {
      exec("BEGIN");
      set_metadata("outcome", outcome);
      exec("COMMIT");
    } catch (const RecorderError& e) {
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      return e.what();
    }
    try {
      tidy();
    } catch (const RecorderError&) {
      // what could not be removed holds nothing; the failure already ends the run
    }
    return {};
  }

 private:
  /// Sets kReserveBytes aside in `run.db-reserve` (a file system too full for it fails
  /// the run before it starts, naming the file).
  void reserve() {
    const int fd = ::open(reserve_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int error = fd < 0 ? errno : ::posix_fallocate(fd, 0, kReserveBytes);
    if (fd >= 0) ::close(fd);
    if (error != 0) {
      std::remove(reserve_path_.c_str());
      throw RecorderError(reserve_path_ + ": cannot set aside " +
                          std::to_string(kReserveBytes / 1024) +
                          " KiB beside the recording: " + std::strerror(error));
    }
  }
  void release_reserve() {
    if (const std::string problem = remove_if_present(reserve_path_); !problem.empty())
      throw RecorderError(problem);
  }

  void exec(const std::string& sql) {
    char* error = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string message = path_ + ": " + sql.substr(0, 60) + ": " + (error ? error : "?");
      sqlite3_free(error);
      throw RecorderError(message);
    }
  }

  sqlite3* db_ = nullptr;
  std::vector<std::unique_ptr<RowInserter>> inserters_;  ///< one per topic
  std::vector<std::string> tables_;
  bool in_transaction_ = false;
  std::string path_;
  std::string reserve_path_;
  dev_t device_ = 0;
  ino_t inode_ = 0;
};

}  // namespace

std::unique_ptr<StepStorage> open_sqlite_storage(const std::string& path) {
  return std::make_unique<SqliteStorage>(path);
}

std::string settle_recording(const std::string& path, const std::string& unfinished_outcome,
                             const std::map<std::string, long long>& pids) {
  std::remove((path + "-reserve").c_str());
  if (::access(path.c_str(), F_OK) != 0) return {};
  sqlite3* db = nullptr;
  std::string problem;
  const auto run = [&](const std::string& sql) {
    char* error = nullptr;
    if (problem.empty() && sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK)
      problem = path + ": " + (error != nullptr ? error : "?");
    sqlite3_free(error);
  };
  // `sql` with `text` bound to its one parameter; its first row's first column, if any.
  const auto run_with = [&](const char* sql, const std::string& text) {
    std::string value;
    sqlite3_stmt* statement = nullptr;
    if (problem.empty() && sqlite3_prepare_v2(db, sql, -1, &statement, nullptr) == SQLITE_OK) {
      sqlite3_bind_text(statement, 1, text.c_str(), -1, SQLITE_TRANSIENT);
      const int rc = sqlite3_step(statement);
      if (rc == SQLITE_ROW) value = reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
      else if (rc != SQLITE_DONE) problem = sqlite_message(db, path);
    }
    sqlite3_finalize(statement);
    return value;
  };
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 5000);
    // A kept journal (PERSIST): its commits need no file created or removed, so that a
    // folder made read-only still gets them (removing the journal after is what may fail).
    run("PRAGMA journal_mode=PERSIST");
    // The first read rolls back what a writer killed during a commit left in the journal.
    run("SELECT count(*) FROM sqlite_master");
    // A recording whose writer never closed it says so instead of `running`.
    run_with("UPDATE metadata SET value = ? WHERE key = 'outcome' AND value = 'running'",
             unfinished_outcome);
    // Who played each participant started on this machine: its process id.
    if (!pids.empty()) {
      nlohmann::json participants = nlohmann::json::parse(
          run_with("SELECT value FROM metadata WHERE key = ?", "participants"), nullptr, false);
      bool changed = false;
      if (participants.is_array())
        for (const auto& [name, pid] : pids)
          changed = set_in_participants(participants, name, "pid", pid) || changed;
      if (changed)
        run_with("UPDATE metadata SET value = ? WHERE key = 'participants'", participants.dump());
    }
  } else {
    problem = sqlite_message(db, path);
  }
  sqlite3_close(db);
  // What is left of the journal now holds nothing (a writer's PERSIST journal, zeroed).
  if (problem.empty()) problem = remove_if_present(path + "-journal");
  return problem;
}

std::vector<TopicInfo> Recorder::topics_of(const Scenario& s) {
  std::vector<TopicInfo> out;
  for (const TopicPlan& plan : s.structure.topics()) {
    const ComponentDecl& writer = *s.structure.find(plan.writer);
    TopicInfo t;
    t.topic = plan.topic;
    t.type_name = plan.type_name.empty() ? TopicTraits<SignalSample>::type_name : plan.type_name;
    t.writer = writer.participant_name();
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
  participants_ = participants.dump();
  set_metadata("participants", participants_);
  for (const ComponentConfig& c : scenario.components)
    for (const auto& [key, value] : c.setup->metadata) set_metadata(c.component + "." + key, value);
  set_metadata("outcome", "running");
  storage_->commit();
}

Recorder::~Recorder() = default;

void Recorder::set_metadata(const std::string& key, const std::string& value) {
  if (finished_) return;
  try {
    storage_->set_metadata(key, value);
  } catch (const RecorderError& e) {
    fail(e.what());
  }
}

void Recorder::note_participant(const std::string& name, const std::string& key,
                                const std::string& value) {
  nlohmann::json participants = nlohmann::json::parse(participants_);
  if (!set_in_participants(participants, name, key, value)) return;
  participants_ = participants.dump();
  set_metadata("participants", participants_);
}

void Recorder::note_pending(SimTimeNs time_ns) {
  if (pending_since_ns_ < 0) pending_since_ns_ = time_ns;
  if (time_ns > pending_latest_ns_) pending_latest_ns_ = time_ns;
  if (pending_latest_ns_ - pending_since_ns_ >= commit_interval_ns_) commit();
}

void Recorder::commit() {
  if (finished_) return;
  try {
    storage_->commit();
  } catch (const RecorderError& e) {
    fail(e.what());
  }
  if (pending_latest_ns_ > committed_time_ns_) committed_time_ns_ = pending_latest_ns_;
  pending_since_ns_ = -1;
}

void Recorder::finish(SimTimeNs final_time_ns, const std::string& outcome) {
  if (finished_) return;
  try {
    storage_->drop_after(final_time_ns);
    storage_->set_metadata("final_time_ns", std::to_string(final_time_ns));
    storage_->set_metadata("outcome", outcome);
    storage_->commit();
    storage_->close();
  } catch (const RecorderError& e) {
    fail(e.what());
  }
  finished_ = true;
  try {
    storage_->tidy();
  } catch (const RecorderError& e) {
    throw RecorderError(std::string(e.what()) + "; the recording itself is complete (outcome \"" +
                        outcome + "\")");
  }
}

void Recorder::fail(const std::string& cause) {
  finished_ = true;
  // A write fails once the file is gone (SQLite cannot open the journal of a deleted
  // database: "disk I/O error"); that is the cause worth naming, and nothing is kept.
  const std::string gone = storage_->lost();
  const std::string problem = storage_->salvage("failed: " + (gone.empty() ? cause : gone));
  if (!gone.empty()) throw RecorderError(gone);
  const std::string kept =
      committed_time_ns_ < 0
          ? std::string("no step was committed")
          : fmt::format("what was committed (samples up to t = {} s) is kept",
                        to_seconds(committed_time_ns_));
  throw RecorderError(cause + "; " + kept +
                      (problem.empty() ? ", outcome marked failed"
                                       : "; the outcome could not be marked failed (" + problem +
                                             ")"));
}

}  // namespace cosim
