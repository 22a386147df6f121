#include "orchestrator/supervision.hpp"

#include <algorithm>
#include <cstdio>

#include "cosim/recorder.hpp"

namespace cosim {

Roster expected_participants(const Scenario& scenario) {
  Roster roster;
  for (const ComponentDecl& c : scenario.structure.components)
    roster[c.participant_name()] = Expected(c.kind, true, c.host);
  if (scenario.logger.enabled)
    roster[scenario.logger.name] = Expected("logger", false, scenario.logger.host);
  return roster;
}

StatusVerdict apply_status(Roster& roster, const std::string& run_id, const StatusReport& report,
                           SupervisionClock::time_point now) {
  if (report.run_id != run_id) return StatusVerdict::other_run;
  auto it = roster.find(report.name);
  if (it == roster.end() || it->second.role != report.role) return StatusVerdict::stranger;
  Expected& e = it->second;
  // The first participant to claim a name holds it; a second claimant is refused and
  // everything it writes is ignored by everyone (START lists who was admitted).
  // Nothing steps before START, and every participant is seen before START: a first
  // report with steps done comes from an earlier run with this run id.
  if (e.guid_prefix.empty() && report.last_step >= 0) return StatusVerdict::stale;
  if (e.guid_prefix.empty()) e.guid_prefix = report.origin;
  if (e.guid_prefix != report.origin) return StatusVerdict::refused;
  if (!e.seen || report.last_step != e.last_step) e.last_progress = now;
  e.seen = true;
  e.state = report.state;
  e.last_time_ns = report.last_time_ns;
  e.last_step = report.last_step;
  e.waiting = report.waiting;
  if (!report.matched.empty()) e.matched = parse_matched(report.matched);
  e.message = report.message;
  e.last_report = now;
  return StatusVerdict::taken;
}

std::string unmatched_pair(const std::vector<TopicLink>& links, const Roster& roster) {
  for (const TopicLink& link : links) {
    const Expected& writer = roster.at(link.writer);
    for (const std::string& reader_name : link.readers) {
      const Expected& reader = roster.at(reader_name);
      const auto has = [&](const Expected& side, const Expected& peer) {
        if (side.matched.empty()) return true;
        const auto it = side.matched.find(link.topic);
        return it != side.matched.end() && it->second.count(peer.guid_prefix) > 0;
      };
      if (!has(writer, reader))
        return link.writer + "'s " + link.topic + " writer has not matched " + reader_name;
      if (!has(reader, writer))
        return reader_name + "'s " + link.topic + " reader has not matched " + link.writer;
    }
  }
  return {};
}

std::string fixed_seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", s);
  return text;
}

std::string diagnose_hang(const Scenario& scenario, const Roster& roster, double realtime_factor,
                          SupervisionClock::time_point now) {
  // A paced run takes period / factor of wall time per step by design.
  SimTimeNs largest_period_ns = 0;
  for (const ComponentDecl& c : scenario.structure.components)
    largest_period_ns = std::max(largest_period_ns, c.period_ns);
  const double paced_s =
      realtime_factor > 0.0 ? to_seconds(largest_period_ns) / realtime_factor : 0.0;
  const auto timeout =
      std::chrono::nanoseconds(scenario.step_timeout_ns) +
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(paced_s));
  bool anyone_stepping = false;
  for (const auto& [name, e] : roster) {
    if (!e.steps || e.state == ParticipantState::finished) continue;
    anyone_stepping = true;
    if (now - e.last_progress < timeout) return {};
  }
  if (!anyone_stepping) return {};
  std::map<std::string, std::string> producer;  // topic -> participant name
  for (const TopicInfo& t : Recorder::topics_of(scenario)) producer[t.topic] = t.writer;
  std::string blocking, waits;
  std::set<std::string> named;
  auto silent_for = [&](const Expected& e) {
    return std::chrono::duration<double>(now - e.last_report).count();
  };
  for (const auto& [name, e] : roster) {
    // A silent participant's last report of what it waited for is stale: it is itself
    // the suspect, named by those who wait for it.
    if (!e.steps || e.waiting.topic.empty() || silent_for(e) > 1.0) continue;
    waits +=
        "; " + name + " waits for " + e.waiting.topic + " step " + std::to_string(e.waiting.step);
    auto culprit_at = producer.find(e.waiting.topic);
    const std::string batch_suffix = "_batch";  // batch_topic_name()
    if (culprit_at == producer.end() && e.waiting.topic.size() > batch_suffix.size() &&
        e.waiting.topic.compare(e.waiting.topic.size() - batch_suffix.size(), batch_suffix.size(),
                                batch_suffix) == 0)
      culprit_at =
          producer.find(e.waiting.topic.substr(0, e.waiting.topic.size() - batch_suffix.size()));
    if (culprit_at == producer.end() || roster.count(culprit_at->second) == 0) continue;
    const std::string& culprit = culprit_at->second;
    if (!named.insert(culprit).second) continue;
    const Expected& c = roster.at(culprit);
    const double silent_s = silent_for(c);
    blocking += (blocking.empty() ? "" : ", ") + culprit + " (role " + c.role +
                ") has not delivered " + e.waiting.topic + " step " +
                std::to_string(e.waiting.step) + " (last completed step " +
                std::to_string(c.last_step) +
                (silent_s > 1.0 ? ", silent for " + fixed_seconds(silent_s) + ")" : ")");
  }
  return "run stuck for " + fixed_seconds(std::chrono::duration<double>(timeout).count()) + ": " +
         (blocking.empty() ? "no participant reports what it waits for" : blocking) + waits;
}

}  // namespace cosim
