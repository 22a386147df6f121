#pragma once
// The run's topology, from its system structure: who writes and who reads each step topic
// (participant names), and the `matched` text of ParticipantStatus that reports which
// peers each endpoint matched. Plain data: the host waits for these matches before READY,
// the orchestrator checks them before START.
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "cosim/scenario.hpp"

namespace cosim {

/// Who writes and who reads a step topic in the scenario (participant names).
struct TopicLink {
  std::string topic;
  std::string writer;
  std::vector<std::string> readers;
};
std::vector<TopicLink> topology(const Scenario& scenario);

/// Whether the logger takes `plan`'s samples in blocks of many steps from
/// `<topic>_record` (record_topic_name) instead of one delivery per sample: for a topic of
/// the paper's IDL types, sent one sample per vehicle, written by a participant of the
/// project's own (builtin or replay), in a recorded run. The logger is then no reader of
/// `<topic>` itself, so it is on nobody's critical path. Someone else's participant
/// (external, exec) is recorded from `<topic>` as it writes it.
bool recorded_in_blocks(const Scenario& scenario, const TopicPlan& plan);
/// The same by topic name (false for a topic the scenario does not have).
bool recorded_in_blocks(const Scenario& scenario, const std::string& topic);

/// The readers of a step topic in the scenario's topology (participant names; none for a
/// topic it does not have).
std::vector<std::string> topology_readers(const Scenario& scenario, const std::string& topic);

/// Text for ParticipantStatus.matched from each endpoint's matched participants.
std::string matched_text(
    const std::vector<std::pair<std::string, std::map<std::string, int>>>& endpoints);
/// The reverse: topic -> matched participant prefixes.
std::map<std::string, std::set<std::string>> parse_matched(const std::string& text);

}  // namespace cosim
