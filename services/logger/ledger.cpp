#include "logger/ledger.hpp"

#include <algorithm>
#include <limits>

namespace cosim {

Completeness::Completeness(SimTimeNs period_ns, const std::vector<std::string>& vehicle_ids)
    : period_ns_(period_ns),
      vehicles_(vehicle_ids),
      by_id_(vehicles_.by_id()),
      tracks_(vehicle_ids.size()) {}

void Completeness::note(std::string_view vehicle_id, Step step) {
  const std::size_t vehicle = vehicles_.find(vehicle_id);
  if (vehicle == VehicleIndex::npos) return;
  Track& track = tracks_[vehicle];
  if (step == track.next && track.ahead.empty()) {  // in order, as nearly always
    ++track.next;
    return;
  }
  track.ahead.insert(step);
  while (!track.ahead.empty() && *track.ahead.begin() <= track.next) {
    if (*track.ahead.begin() == track.next) ++track.next;
    track.ahead.erase(track.ahead.begin());
  }
}

SimTimeNs Completeness::complete_through_ns() const {
  Step next = std::numeric_limits<Step>::max();
  for (const Track& track : tracks_) next = std::min(next, track.next);
  return next == 0 ? -1 : (next - 1) * period_ns_;
}

std::string Completeness::missing(const std::string& topic, SimTimeNs final_time_ns) const {
  const Step last = held_step(final_time_ns, period_ns_);
  for (const std::size_t i : by_id_) {
    if (tracks_[i].next <= last)
      return topic + " step " + std::to_string(tracks_[i].next) + " for " + vehicles_.id(i);
  }
  return {};
}

Ledger::Ledger(const std::vector<TopicInfo>& topics, const Recorder& recorder,
               const std::vector<std::string>& vehicle_ids) {
  for (const TopicInfo& t : topics)
    entries_.push_back({t.topic, t.type_name, recorder.table_of(t.topic), t.columns.size(),
                        Completeness(t.period_ns, vehicle_ids)});
}

std::string Ledger::missing(SimTimeNs final_time_ns) const {
  for (const LedgerEntry& e : entries_) {
    std::string gap = e.completeness.missing(e.topic, final_time_ns);
    if (!gap.empty()) return gap;
  }
  return {};
}

SimTimeNs Ledger::complete_through_ns() const {
  SimTimeNs through = std::numeric_limits<SimTimeNs>::max();
  for (const LedgerEntry& e : entries_)
    through = std::min(through, e.completeness.complete_through_ns());
  return through;
}

}  // namespace cosim
