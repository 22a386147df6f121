#include "cosim/recording.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <memory>

namespace cosim {
namespace {

using Statement = std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)>;

Statement prepare(sqlite3* db, const std::string& path, const std::string& sql) {
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
    throw RecordingError(path + ": " + sqlite3_errmsg(db));
  }
  return Statement(statement, sqlite3_finalize);
}

CellValue cell(sqlite3_stmt* s, int column) {
  switch (sqlite3_column_type(s, column)) {
    case SQLITE_INTEGER:
      return static_cast<std::int64_t>(sqlite3_column_int64(s, column));
    case SQLITE_FLOAT:
      return sqlite3_column_double(s, column);
    default: {
      const unsigned char* text = sqlite3_column_text(s, column);
      return std::string(text != nullptr ? reinterpret_cast<const char*>(text) : "");
    }
  }
}

}  // namespace

namespace {

/// `path` itself, or the run.db of the run folder `path` (what `cosim run --out` made).
std::string recording_file(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_directory(path, error)) return path;
  const std::string inside = (std::filesystem::path(path) / "run.db").string();
  if (!std::filesystem::is_regular_file(inside, error))
    throw RecordingError(path + ": a folder without run.db (give a recording or a run folder)");
  return inside;
}

}  // namespace

Recording::Recording(const std::string& given) : path_(recording_file(given)) {
  const std::string& path = path_;
  if (!std::filesystem::is_regular_file(path)) throw RecordingError(path + ": no such file");
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string message = path + ": cannot open: " + sqlite3_errmsg(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(message);
  }
  try {
    // A file that is not SQLite fails here, at the first read.
    sqlite3_stmt* probe = nullptr;
    if (sqlite3_prepare_v2(db_, "SELECT value FROM metadata WHERE key = 'schema_version'", -1,
                           &probe, nullptr) != SQLITE_OK) {
      const std::string why = sqlite3_errmsg(db_);
      throw RecordingError(path + ": not a cosim recording (" + why + ")");
    }
    Statement version(probe, sqlite3_finalize);
    if (sqlite3_step(version.get()) != SQLITE_ROW) {
      throw RecordingError(path + ": not a cosim recording (no schema_version)");
    }
    const int schema = sqlite3_column_int(version.get(), 0);
    if (schema > kRecordingSchemaVersion) {
      throw RecordingError(path + ": recording schema version " + std::to_string(schema) +
                           " is newer than this cosim reads (" +
                           std::to_string(kRecordingSchemaVersion) + "); use a newer cosim");
    }
    Statement t = prepare(db_, path, "SELECT topic, type_name, writer, period_ns FROM topics");
    while (sqlite3_step(t.get()) == SQLITE_ROW) {
      topics_.push_back({std::get<std::string>(cell(t.get(), 0)),
                         std::get<std::string>(cell(t.get(), 1)),
                         std::get<std::string>(cell(t.get(), 2)),
                         sqlite3_column_int64(t.get(), 3),
                         {},
                         {}});
    }
    // Schema 2 names each topic's columns and their units (docs/recording.md).
    if (schema >= 2) {
      Statement c = prepare(db_, path, "SELECT topic, name, unit FROM columns ORDER BY rowid");
      while (sqlite3_step(c.get()) == SQLITE_ROW) {
        const std::string topic = std::get<std::string>(cell(c.get(), 0));
        for (TopicInfo& info : topics_) {
          if (info.topic != topic) continue;
          info.columns.push_back(std::get<std::string>(cell(c.get(), 1)));
          info.units.push_back(std::get<std::string>(cell(c.get(), 2)));
        }
      }
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Recording::~Recording() { sqlite3_close(db_); }

std::string Recording::metadata(const std::string& key, const std::string& fallback) const {
  Statement s = prepare(db_, path_, "SELECT value FROM metadata WHERE key = ?");
  sqlite3_bind_text(s.get(), 1, key.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(s.get()) != SQLITE_ROW) return fallback;
  return std::get<std::string>(cell(s.get(), 0));
}

std::vector<TopicInfo> Recording::topics() const { return topics_; }

const TopicInfo& Recording::topic(const std::string& name) const {
  for (const TopicInfo& t : topics_) {
    if (t.topic == name) return t;
  }
  std::string known;
  for (const TopicInfo& t : topics_) known += (known.empty() ? "" : ", ") + t.topic;
  throw RecordingError(path_ + ": no topic '" + name + "' (recorded: " + known + ")");
}

std::vector<std::string> Recording::columns(const std::string& table) const {
  topic(table);  // only recorded topics may be named, so `table` is safe in SQL
  Statement s = prepare(db_, path_, "SELECT * FROM " + table + " LIMIT 0");
  std::vector<std::string> out;
  for (int c = 0; c < sqlite3_column_count(s.get()); ++c)
    out.emplace_back(sqlite3_column_name(s.get(), c));
  return out;
}

TableStats Recording::stats(const std::string& table) const {
  topic(table);
  Statement s = prepare(db_, path_,
                        "SELECT COUNT(*), MIN(step), MAX(step), MIN(sim_time_ns), "
                        "MAX(sim_time_ns) FROM " +
                            table);
  TableStats out;
  if (sqlite3_step(s.get()) == SQLITE_ROW && sqlite3_column_int64(s.get(), 0) > 0) {
    out.rows = sqlite3_column_int64(s.get(), 0);
    out.first_step = sqlite3_column_int64(s.get(), 1);
    out.last_step = sqlite3_column_int64(s.get(), 2);
    out.first_time_ns = sqlite3_column_int64(s.get(), 3);
    out.last_time_ns = sqlite3_column_int64(s.get(), 4);
  }
  return out;
}

void Recording::for_each_row(const std::string& table,
                             const std::function<void(const std::vector<CellValue>&)>& row,
                             const RowFilter& filter) const {
  topic(table);  // a recorded table: its name is one of the recording's own
  std::string where;
  if (!filter.vehicle_id.empty()) where = "vehicle_id = ?1";
  if (filter.until_time_ns)
    where += std::string(where.empty() ? "" : " AND ") + "sim_time_ns <= ?2";
  Statement s = prepare(db_, path_,
                        "SELECT * FROM " + table + (where.empty() ? "" : " WHERE " + where) +
                            " ORDER BY step, vehicle_id");
  if (!filter.vehicle_id.empty())
    sqlite3_bind_text(s.get(), 1, filter.vehicle_id.c_str(), -1, SQLITE_TRANSIENT);
  if (filter.until_time_ns) sqlite3_bind_int64(s.get(), 2, *filter.until_time_ns);
  const int n = sqlite3_column_count(s.get());
  std::vector<CellValue> values(static_cast<std::size_t>(n));
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    for (int c = 0; c < n; ++c) values[static_cast<std::size_t>(c)] = cell(s.get(), c);
    row(values);
  }
  if (rc != SQLITE_DONE) throw RecordingError(path_ + ": " + table + ": " + sqlite3_errmsg(db_));
}

}  // namespace cosim
