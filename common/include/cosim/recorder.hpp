#pragma once
// run.db: every sample of every step topic, in SQLite. One table per topic, a row per
// sample: step, sim_time_ns, vehicle_id and the IDL fields (TopicTraits), keyed by
// (step, vehicle_id) so that a table's content does not depend on arrival order.
// docs/recording.md describes the schema.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace cosim {

inline constexpr int kRecordingSchemaVersion = 2;

class RecorderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A prepared INSERT into one topic table; binds fields in TopicTraits order.
class RowInserter {
 public:
  RowInserter(sqlite3* db, std::string table, const std::vector<std::string>& columns);
  ~RowInserter();
  RowInserter(const RowInserter&) = delete;
  RowInserter& operator=(const RowInserter&) = delete;

  void operator()(const char* column, std::int64_t value);
  void operator()(const char* column, double value);
  void operator()(const char* column, std::string_view value);
  /// Inserts the bound row. Returns false if a row for that step and vehicle exists.
  bool insert();

 private:
  sqlite3* db_;
  std::string table_;
  sqlite3_stmt* statement_ = nullptr;
  int next_index_ = 1;
};

/// Column names of a topic, in IDL order.
template <class T>
std::vector<std::string> topic_columns() {
  std::vector<std::string> columns;
  struct Collect {
    std::vector<std::string>& out;
    void operator()(const char* c, std::int64_t) { out.emplace_back(c); }
    void operator()(const char* c, double) { out.emplace_back(c); }
    void operator()(const char* c, std::string_view) { out.emplace_back(c); }
  };
  visit_sample(T{}, Collect{columns});
  return columns;
}

/// A step topic as the recording holds it: a table of its own.
struct TopicInfo {
  std::string topic;
  std::string type_name;
  std::string writer;  ///< participant name
  SimTimeNs period_ns = 0;
  std::vector<std::string> columns;  ///< after step, sim_time_ns, vehicle_id: the outputs
  std::vector<std::string> units;    ///< one per column
};

class Recorder {
 public:
  /// Creates (replacing) the database at `path` with the scenario's tables and metadata.
  Recorder(const std::string& path, const Scenario& scenario, const std::string& mode);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Adds one sample to the table of T's own topic (motor_state for MotorState); commits
  /// when the uncommitted rows span the commit interval. Returns false for a duplicate
  /// (step, vehicle) of that topic.
  template <class T>
  bool record(const T& sample) {
    const std::size_t table = typed_[index_of<T>()];
    if (table == kNoTable)
      throw RecorderError(std::string("the recording has no table for topic ") +
                          TopicTraits<T>::topic);
    return record(table, sample);
  }
  /// The same into table number `table` (table_of): a topic the structure names
  /// (SignalSample, a second motor's `<motor>_state`).
  template <class T>
  bool record(std::size_t table, const T& sample) {
    RowInserter& inserter = *inserters_[table];
    visit_sample(sample, inserter);
    const bool inserted = inserter.insert();
    note_pending(static_cast<SimTimeNs>(sample.sim_time_ns()));
    return inserted;
  }
  /// The table of `topic` (throws RecorderError for a topic the run does not have).
  std::size_t table_of(const std::string& topic) const;

  void commit();
  /// Ends the recording at `final_time_ns`: drops samples computed past the end of the
  /// run, writes the closing metadata, commits. Nothing may be recorded after this.
  void finish(SimTimeNs final_time_ns, const std::string& outcome);
  /// Sim time of the latest sample committed so far (-1 before the first commit).
  SimTimeNs committed_time_ns() const { return committed_time_ns_; }
  void set_metadata(const std::string& key, const std::string& value);

  /// Every step topic of the scenario's structure, with its columns and their units.
  static std::vector<TopicInfo> topics_of(const Scenario& scenario);

 private:
  template <class T>
  static constexpr std::size_t index_of();
  void note_pending(SimTimeNs time_ns);
  void exec(const std::string& sql);

  sqlite3* db_ = nullptr;
  std::vector<TopicInfo> topics_;
  std::vector<std::unique_ptr<RowInserter>> inserters_;  ///< one per topic, as topics_
  static constexpr std::size_t kNoTable = static_cast<std::size_t>(-1);
  std::size_t typed_[4] = {};  ///< the tables of the paper's types' own topics, by index_of
  SimTimeNs commit_interval_ns_;
  SimTimeNs pending_since_ns_ = -1;
  SimTimeNs pending_latest_ns_ = -1;
  SimTimeNs committed_time_ns_ = -1;
  bool in_transaction_ = false;
};

template <>
constexpr std::size_t Recorder::index_of<VehicleKinematics>() {
  return 0;
}
template <>
constexpr std::size_t Recorder::index_of<MotorState>() {
  return 1;
}
template <>
constexpr std::size_t Recorder::index_of<TerrainState>() {
  return 2;
}
template <>
constexpr std::size_t Recorder::index_of<VehicleState>() {
  return 3;
}

}  // namespace cosim
