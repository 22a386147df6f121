#pragma once
// run.db: every sample of every step topic, in SQLite. One table per topic, a row per
// sample: step, sim_time_ns, vehicle_id and the IDL fields (TopicTraits), keyed by
// (step, vehicle_id) so that a table's content does not depend on arrival order.
// docs/recording.md describes the schema.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"

namespace cosim {

inline constexpr int kRecordingSchemaVersion = 2;

class RecorderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Turns off SQLite's memory statistics in this process: with them on, every allocation
/// SQLite makes takes a global mutex (a fleet's recording went in 7 % faster without).
/// Call at the start of main, before any thread uses SQLite; a later call changes nothing.
void prepare_sqlite_for_recording();

/// One topic's rows as a storage takes them: the fields of a sample bound in column order
/// (step, sim_time_ns, vehicle_id, then the outputs), then insert().
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void operator()(const char* column, std::int64_t value) = 0;
  virtual void operator()(const char* column, double value) = 0;
  virtual void operator()(const char* column, std::string_view value) = 0;
  /// Stores the bound row. Returns false, storing nothing, if a row for that step and
  /// vehicle exists.
  virtual bool insert() = 0;
};

/// A step topic as the recording holds it: a table of its own.
struct TopicInfo {
  std::string topic;
  std::string type_name;
  std::string writer;  ///< participant name
  SimTimeNs period_ns = 0;
  std::vector<std::string> columns;  ///< after step, sim_time_ns, vehicle_id: the outputs
  std::vector<std::string> units;    ///< one per column
};

/// Where a recording goes: the back end behind the Recorder (as rosbag2's storage plugins
/// are behind its writer). The Recorder decides what is recorded and when it is made
/// durable; the storage how. SqliteStorage writes run.db (docs/recording.md).
class StepStorage {
 public:
  virtual ~StepStorage() = default;
  /// Creates a table per topic, from its columns and their units, and the metadata store.
  virtual void create(const std::vector<TopicInfo>& topics) = 0;
  /// The rows of topic number `table` (in the order given to create()).
  virtual RowSink& rows(std::size_t table) = 0;
  virtual void set_metadata(const std::string& key, const std::string& value) = 0;
  /// Makes everything written so far durable.
  virtual void commit() = 0;
  /// Removes every row stamped after `time_ns` (samples computed past the run's end).
  virtual void drop_after(SimTimeNs time_ns) = 0;
  /// Commits and closes; nothing is written after.
  virtual void close() = 0;
  /// After close(): removes the files the storage worked with beside the recording.
  virtual void tidy() {}
  /// After a failed write: drops what was not committed, so that the storage holds
  /// exactly what commit() made durable, records `outcome` and closes. Returns why the
  /// outcome could not be recorded, or "".
  virtual std::string salvage(const std::string& outcome) = 0;
  /// Why the recording itself is gone (deleted or replaced under the storage), or "": a
  /// write that fails then fails for that reason, and salvage() only clears up after it.
  virtual std::string lost() const { return {}; }
};

/// run.db in SQLite: a table per topic keyed by (step, vehicle_id), a rollback journal.
std::unique_ptr<StepStorage> open_sqlite_storage(const std::string& path);

/// Leaves the recording at `path` one readable file after its writer ended, however it
/// ended: a commit cut short by a killed writer is rolled back from the journal, the
/// journal and the reserve are removed, and an outcome still `running` (a writer that
/// never closed it) becomes `unfinished_outcome`; each participant named in `pids` gets its
/// process id in the `participants` metadata. Returns what could not be done, or "".
std::string settle_recording(const std::string& path, const std::string& unfinished_outcome,
                             const std::map<std::string, long long>& pids = {});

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

class Recorder {
 public:
  /// Creates (replacing) the database at `path` with the scenario's tables and metadata.
  Recorder(const std::string& path, const Scenario& scenario, const std::string& mode);
  /// The same into `storage`.
  Recorder(std::unique_ptr<StepStorage> storage, const Scenario& scenario, const std::string& mode);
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
    if (finished_) throw RecorderError("the recording is closed");
    bool inserted = false;
    try {
      RowSink& rows = storage_->rows(table);
      visit_sample(sample, rows);
      inserted = rows.insert();
    } catch (const RecorderError& e) {
      fail(e.what());
    }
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
  /// Adds `key: value` to the `participants` metadata entry of participant `name` (who
  /// actually played it: its GUID prefix, its process id).
  void note_participant(const std::string& name, const std::string& key, const std::string& value);

  /// Every step topic of the scenario's structure, with its columns and their units.
  static std::vector<TopicInfo> topics_of(const Scenario& scenario);

 private:
  template <class T>
  static constexpr std::size_t index_of();
  void note_pending(SimTimeNs time_ns);
  /// A write failed with `cause`: keeps what was committed, marks the outcome failed
  /// (StepStorage::salvage) and throws RecorderError saying what the recording holds.
  [[noreturn]] void fail(const std::string& cause);

  std::unique_ptr<StepStorage> storage_;
  std::vector<TopicInfo> topics_;
  static constexpr std::size_t kNoTable = static_cast<std::size_t>(-1);
  std::size_t typed_[4] = {};  ///< the tables of the paper's types' own topics, by index_of
  SimTimeNs commit_interval_ns_;
  SimTimeNs pending_since_ns_ = -1;
  SimTimeNs pending_latest_ns_ = -1;
  SimTimeNs committed_time_ns_ = -1;
  std::string participants_;  ///< the `participants` metadata, as JSON text
  bool finished_ = false;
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
