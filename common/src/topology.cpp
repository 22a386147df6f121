#include "cosim/topology.hpp"

#include <algorithm>

#include "cosim/topics.hpp"

namespace cosim {

std::vector<TopicLink> topology(const Scenario& s) {
  const auto participant = [&s](const std::string& component) {
    const ComponentDecl* c = s.structure.find(component);
    return c->participant_name();
  };
  const bool batched = s.network.batched();
  std::vector<TopicLink> links;
  for (const TopicPlan& plan : s.structure.topics()) {
    // Only the paper's IDL types have batches; SignalSample travels per vehicle.
    const bool in_batches = batched && !plan.type_name.empty();
    TopicLink link{
        in_batches ? batch_topic_name(plan.topic) : plan.topic, participant(plan.writer), {}};
    for (const std::string& reader : plan.readers) link.readers.push_back(participant(reader));
    if (recorded_in_blocks(s, plan)) {
      links.push_back({record_topic_name(plan.topic), link.writer, {s.logger.name}});
    } else if (s.logger.enabled) {
      link.readers.push_back(s.logger.name);
    }
    links.push_back(std::move(link));
  }
  return links;
}

bool recorded_in_blocks(const Scenario& s, const TopicPlan& plan) {
  if (!s.logger.enabled || s.network.batched() || plan.type_name.empty()) return false;
  const ComponentDecl* writer = s.structure.find(plan.writer);
  return writer != nullptr && (writer->implementation == Implementation::builtin ||
                               writer->implementation == Implementation::replay);
}

bool recorded_in_blocks(const Scenario& s, const std::string& topic) {
  for (const TopicPlan& plan : s.structure.topics())
    if (plan.topic == topic) return recorded_in_blocks(s, plan);
  return false;
}

std::vector<std::string> topology_readers(const Scenario& scenario, const std::string& topic) {
  for (const TopicLink& link : topology(scenario)) {
    if (link.topic == topic) return link.readers;
  }
  return {};
}

std::string matched_text(
    const std::vector<std::pair<std::string, std::map<std::string, int>>>& endpoints) {
  std::string text;
  for (const auto& [topic, peers] : endpoints) {
    text += (text.empty() ? "" : ";") + topic + "=";
    bool first = true;
    for (const auto& entry : peers) {
      text += (first ? "" : "|") + entry.first;
      first = false;
    }
  }
  return text;
}

std::map<std::string, std::set<std::string>> parse_matched(const std::string& text) {
  std::map<std::string, std::set<std::string>> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    const std::string item = text.substr(at, end - at);
    const std::size_t equals = item.find('=');
    if (equals != std::string::npos) {
      auto& peers = out[item.substr(0, equals)];
      for (std::size_t p = equals + 1; p < item.size();) {
        const std::size_t bar = std::min(item.find('|', p), item.size());
        peers.insert(item.substr(p, bar - p));
        p = bar + 1;
      }
    }
    at = end + 1;
  }
  return out;
}

}  // namespace cosim
