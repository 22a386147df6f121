#include "logger/ledger.hpp"

#include <algorithm>
#include <limits>

namespace cosim {

Completeness::Completeness(SimTimeNs period_ns, const std::vector<std::string>& vehicle_ids)
    : period_ns_(period_ns) {
  for (const auto& id : vehicle_ids) next_[id] = 0;
}

void Completeness::note(const std::string& vehicle_id, Step step) {
  auto it = next_.find(vehicle_id);
  if (it == next_.end()) return;
  auto& extra = ahead_[vehicle_id];
  extra.insert(step);
  while (!extra.empty() && *extra.begin() <= it->second) {
    if (*extra.begin() == it->second) ++it->second;
    extra.erase(extra.begin());
  }
}

SimTimeNs Completeness::complete_through_ns() const {
  Step next = std::numeric_limits<Step>::max();
  for (const auto& entry : next_) next = std::min(next, entry.second);
  return next == 0 ? -1 : (next - 1) * period_ns_;
}

std::string Completeness::missing(const std::string& topic, SimTimeNs final_time_ns) const {
  const Step last = held_step(final_time_ns, period_ns_);
  for (const auto& [id, next] : next_) {
    if (next <= last) return topic + " step " + std::to_string(next) + " for " + id;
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
