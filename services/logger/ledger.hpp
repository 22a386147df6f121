#pragma once
// The logger's bookkeeping, apart from its DDS readers: which steps of each topic it holds
// for every vehicle (so that it knows when the recording is complete up to the run's end),
// and how one received sample is checked and recorded. Plain C++ over the recorder;
// services/logger/main.cpp feeds it from the step topics.
#include <deque>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/recorder.hpp"
#include "cosim/topics.hpp"

namespace cosim {

/// Which steps of one topic have been recorded, per vehicle.
class Completeness {
 public:
  Completeness(SimTimeNs period_ns, const std::vector<std::string>& vehicle_ids);
  /// Counts `step` of `vehicle_id` as held (steps may come in any order; unknown vehicles
  /// are ignored).
  void note(std::string_view vehicle_id, Step step);
  /// The latest instant up to which every vehicle's steps are all held (-1: none).
  SimTimeNs complete_through_ns() const;
  /// "" when every step up to final_time_ns is held, else the first gap ("TOPIC step N for
  /// VEHICLE").
  std::string missing(const std::string& topic, SimTimeNs final_time_ns) const;
  SimTimeNs period_ns() const { return period_ns_; }

 private:
  /// One vehicle's steps: all before `next` are held, and those in `ahead` beyond it.
  struct Track {
    Step next = 0;
    std::set<Step> ahead;
  };
  SimTimeNs period_ns_;
  VehicleIndex vehicles_;
  std::vector<std::size_t> by_id_;  ///< vehicles_.by_id(): where missing() looks first
  std::vector<Track> tracks_;       ///< by vehicle number
};

/// One topic the logger records: its table and how complete it is.
struct LedgerEntry {
  std::string topic;
  std::string type_name;   ///< its IDL type (TopicInfo::type_name)
  std::size_t table = 0;   ///< Recorder::table_of(topic)
  std::size_t values = 0;  ///< the outputs a SignalSample of it carries
  Completeness completeness;
};

/// Every step topic of a run, from the recorder's tables.
class Ledger {
 public:
  Ledger(const std::vector<TopicInfo>& topics, const Recorder& recorder,
         const std::vector<std::string>& vehicle_ids);
  /// Entries in the order of `topics`; addresses stay valid.
  std::deque<LedgerEntry>& entries() { return entries_; }
  /// "" when every topic holds every step up to `final_time_ns`, else the first gap.
  std::string missing(SimTimeNs final_time_ns) const;
  /// The instant up to which every topic holds every step: a recording cut there is
  /// complete and has no gaps (-1: none).
  SimTimeNs complete_through_ns() const;

 private:
  std::deque<LedgerEntry> entries_;
};

/// Checks one received sample of `entry`'s topic (its stamp against the producer's
/// period, finite values, for SignalSample the number of values), records it and counts
/// it. "" when recorded, else why it was rejected (one line; "duplicate step" for a step
/// of that vehicle already held).
template <class T>
std::string take_sample(Recorder& recorder, LedgerEntry& entry, const T& sample) {
  std::string problem = validate_step_sample(sample, entry.completeness.period_ns());
  if constexpr (std::is_same_v<T, SignalSample>) {
    if (problem.empty() && sample.values().size() != entry.values)
      problem = "carries " + std::to_string(sample.values().size()) + " values, expected " +
                std::to_string(entry.values);
  }
  if (problem.empty() && !recorder.record(entry.table, sample)) problem = "duplicate step";
  if (problem.empty())
    entry.completeness.note(sample.vehicle_id().c_str(), static_cast<Step>(sample.step()));
  return problem;
}

}  // namespace cosim
