#pragma once
// Reading a recording (run.db) back: for `cosim info`, `export`, `plot`, `report`, replay
// and the summary. The writer is recorder.hpp; the schema is docs/recording.md.
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "cosim/recorder.hpp"

struct sqlite3;

namespace cosim {

/// A recording that cannot be read. what() is one line: "FILE: problem".
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using CellValue = std::variant<std::int64_t, double, std::string>;

struct TableStats {
  long long rows = 0;
  long long first_step = -1;
  long long last_step = -1;
  long long first_time_ns = -1;
  long long last_time_ns = -1;
};

/// Which rows for_each_row gives: of one vehicle ("": every vehicle), up to an instant.
struct RowFilter {
  std::string vehicle_id;
  std::optional<std::int64_t> until_time_ns;  ///< sim_time_ns <= this
};

class Recording {
 public:
  /// Opens `path` read-only: a run.db, or a run folder holding one. Throws RecordingError
  /// if it is missing, not SQLite, not a recording, or of a newer schema version than this
  /// build reads.
  explicit Recording(const std::string& path);
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  const std::string& path() const { return path_; }
  /// A metadata value, or `fallback` when the key is absent.
  std::string metadata(const std::string& key, const std::string& fallback = "") const;
  /// The recorded step topics, in the order of the `topics` table; with schema 2 each with
  /// its output columns and their units (from the `columns` table; empty for schema 1).
  std::vector<TopicInfo> topics() const;
  /// Throws RecordingError naming the topic if it is not recorded.
  const TopicInfo& topic(const std::string& name) const;
  std::vector<std::string> columns(const std::string& table) const;
  TableStats stats(const std::string& table) const;
  /// Calls `row` for every row of `table` that `filter` keeps, ordered by (step,
  /// vehicle_id). The filter's values are bound as SQL parameters, never pasted in.
  void for_each_row(const std::string& table,
                    const std::function<void(const std::vector<CellValue>&)>& row,
                    const RowFilter& filter = {}) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<TopicInfo> topics_;
};

}  // namespace cosim
