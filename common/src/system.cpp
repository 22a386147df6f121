// The system structure's queries and its one check before a run (cosim/system.hpp).
#include "cosim/system.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <map>
#include <set>

namespace cosim {
namespace {

/// The bound of SignalSample.values (idl/signals.idl).
constexpr std::size_t kMaxTopicValues = 64;

[[noreturn]] void fail_at(const std::string& file, const SourceRef& at,
                          const std::string& problem) {
  fail_scenario(file, at.key.empty() ? "-" : at.key, problem, at.line);
}

template <class Port>
std::vector<std::string> names_of(const std::vector<Port>& ports) {
  std::vector<std::string> names;
  for (const auto& port : ports) names.push_back(port.name);
  return names;
}

std::string unit_text(const std::string& unit) { return unit.empty() ? "1" : unit; }

/// The kind's own declarations: unique port names, topics that name real outputs, and
/// every output in a topic. A failure here is the kind's, reported at the component.
void check_interface(const SystemStructure& system, const ComponentDecl& c,
                     const std::string& file) {
  const auto duplicate = [](const std::vector<std::string>& names) -> std::string {
    std::set<std::string> seen;
    for (const auto& name : names)
      if (!seen.insert(name).second) return name;
    return {};
  };
  const ComponentInterface& i = c.interface;
  if (const std::string d = duplicate(names_of(i.inputs)); !d.empty())
    fail_at(file, c.at, "kind " + ticked(c.kind) + " declares input " + ticked(d) + " twice");
  if (const std::string d = duplicate(names_of(i.outputs)); !d.empty())
    fail_at(file, c.at, "kind " + ticked(c.kind) + " declares output " + ticked(d) + " twice");
  for (const auto& output : i.outputs)
    for (const auto& input : output.depends_on)
      if (i.input(input) == nullptr)
        fail_at(file, c.at,
                "kind " + ticked(c.kind) + ": output " + ticked(output.name) +
                    " depends on an undeclared input " + ticked(input));
  for (const auto& output : i.outputs) {
    const std::string& n = output.name;
    if (!is_column_name(n) || n == "step" || n == "sim_time_ns" || n == "vehicle_id")
      fail_at(file, c.at,
              "kind " + ticked(c.kind) + ": output " + ticked(n) +
                  " cannot be a column name (A-Z a-z 0-9 _, not step, sim_time_ns or "
                  "vehicle_id)");
  }
  std::set<std::string> carried;
  for (const TopicSpec& topic : system.topics_of(c)) {
    if (topic.type_name.empty() && topic.outputs.size() > kMaxTopicValues)
      fail_at(file, c.at,
              "kind " + ticked(c.kind) + ": topic " + ticked(topic.name) + " carries " +
                  std::to_string(topic.outputs.size()) + " outputs, more than a SignalSample's " +
                  std::to_string(kMaxTopicValues));
    for (const auto& output : topic.outputs) {
      if (i.output(output) == nullptr)
        fail_at(file, c.at,
                "kind " + ticked(c.kind) + ": topic " + ticked(topic.name) +
                    " carries an undeclared output " + ticked(output));
      carried.insert(output);
    }
  }
  for (const auto& output : i.outputs)
    if (carried.count(output.name) == 0)
      fail_at(file, c.at,
              "kind " + ticked(c.kind) + ": output " + ticked(output.name) + " is in no topic");
}

const ComponentDecl& component_of(const SystemStructure& system, const PortRef& ref,
                                  const std::string& file) {
  const ComponentDecl* c = system.find(ref.component);
  if (c == nullptr) {
    std::vector<std::string> names;
    for (const auto& component : system.components) names.push_back(component.name);
    fail_at(file, ref.at,
            "unknown component " + ticked(ref.component) + " (components: " + join(names) + ")" +
                did_you_mean(ref.component, names));
  }
  return *c;
}

const OutputSpec& output_of(const ComponentDecl& c, const PortRef& ref, const std::string& file) {
  const OutputSpec* output = c.interface.output(ref.port);
  if (output != nullptr) return *output;
  const std::vector<std::string> names = names_of(c.interface.outputs);
  if (c.interface.input(ref.port) != nullptr)
    fail_at(file, ref.at,
            ticked(ref.text()) + " is an input; a connection goes from an output (outputs of " +
                ticked(c.name) + ": " + join(names) + ")");
  fail_at(file, ref.at,
          ticked(c.name) + " (kind " + ticked(c.kind) + ") has no output " + ticked(ref.port) +
              " (outputs: " + (names.empty() ? "none" : join(names)) + ")" +
              did_you_mean(ref.port, names));
}

const InputSpec& input_of(const ComponentDecl& c, const PortRef& ref, const std::string& file) {
  const InputSpec* input = c.interface.input(ref.port);
  if (input != nullptr) return *input;
  const std::vector<std::string> names = names_of(c.interface.inputs);
  if (c.interface.output(ref.port) != nullptr)
    fail_at(file, ref.at,
            ticked(ref.text()) + " is an output; a connection goes to an input (inputs of " +
                ticked(c.name) + ": " + (names.empty() ? "none" : join(names)) + ")");
  fail_at(file, ref.at,
          ticked(c.name) + " (kind " + ticked(c.kind) + ") has no input " + ticked(ref.port) +
              " (inputs: " + (names.empty() ? "none" : join(names)) + ")" +
              did_you_mean(ref.port, names));
}

void check_connection(const SystemStructure& system, const Connection& k, const std::string& file) {
  const ComponentDecl& writer = component_of(system, k.from, file);
  const OutputSpec& output = output_of(writer, k.from, file);
  const ComponentDecl& reader = component_of(system, k.to, file);
  const InputSpec& input = input_of(reader, k.to, file);
  if (unit_text(output.unit) != unit_text(input.unit))
    fail_at(file, k.to.at,
            "unit mismatch: " + ticked(k.from.text()) + " is in " + unit_text(output.unit) + ", " +
                ticked(k.to.text()) + " in " + unit_text(input.unit));
  if (output.type != input.type)
    fail_at(file, k.to.at,
            "type mismatch: " + ticked(k.from.text()) + " is " + to_string(output.type) + ", " +
                ticked(k.to.text()) + " is " + to_string(input.type));
}

void check_inputs_connected(const SystemStructure& system, const std::string& file) {
  for (const ComponentDecl& c : system.components) {
    for (const InputSpec& input : c.interface.inputs) {
      const std::vector<const Connection*> sources = system.sources_of(c.name, input.name);
      if (sources.size() > 1 && !input.many)
        fail_at(file, sources[1]->to.at,
                ticked(c.name + "." + input.name) + " is already connected from " +
                    ticked(sources[0]->from.text()) + " (" + sources[0]->to.at.key +
                    "); an input takes one connection");
      if (sources.empty() && !input.has_default)
        fail_at(file, c.at,
                "input " + ticked(c.name + "." + input.name) + " (" + unit_text(input.unit) +
                    ") is not connected and has no default; add a connection {from: "
                    "COMPONENT.PORT, to: " +
                    c.name + "." + input.name + "}");
    }
  }
}

/// A topic of one component, as a node of the step's dependency graph.
struct TopicNode {
  std::size_t component;
  std::size_t topic;
  bool operator<(const TopicNode& o) const {
    return component != o.component ? component < o.component : topic < o.topic;
  }
  bool operator==(const TopicNode& o) const { return component == o.component && topic == o.topic; }
};

/// One dependency: the topic needs `input`, fed by `connection` from `source`.
struct Dependency {
  TopicNode source;
  const Connection* connection;
  std::string output;  ///< the output of the dependent topic that needs the input
};

class LoopFinder {
 public:
  LoopFinder(const SystemStructure& system, const std::string& file)
      : system_(system), file_(file) {
    for (std::size_t c = 0; c < system.components.size(); ++c)
      topics_.push_back(system.topics_of(system.components[c]));
  }

  void check() {
    for (std::size_t c = 0; c < topics_.size(); ++c)
      for (std::size_t t = 0; t < topics_[c].size(); ++t) visit({c, t});
  }

 private:
  std::vector<Dependency> dependencies(const TopicNode& node) const {
    const ComponentDecl& c = system_.components[node.component];
    std::vector<Dependency> out;
    for (const std::string& name : topics_[node.component][node.topic].outputs) {
      const OutputSpec* output = c.interface.output(name);
      for (const std::string& input : output->depends_on) {
        for (const Connection* k : system_.sources_of(c.name, input)) {
          const std::size_t writer = index_of(k->from.component);
          const std::string topic = system_.topic_of(system_.components[writer], k->from.port);
          std::size_t t = 0;
          while (topics_[writer][t].name != topic) ++t;
          out.push_back({{writer, t}, k, name});
        }
      }
    }
    return out;
  }

  std::size_t index_of(const std::string& name) const {
    std::size_t i = 0;
    while (system_.components[i].name != name) ++i;
    return i;
  }

  void visit(const TopicNode& node) {
    if (done_.count(node)) return;
    path_.push_back(node);
    for (const Dependency& d : dependencies(node)) {
      const auto on_path = std::find(path_.begin(), path_.end(), d.source);
      if (on_path != path_.end()) report(on_path - path_.begin(), d);
      edge_.push_back(d);
      visit(d.source);
      edge_.pop_back();
    }
    path_.pop_back();
    done_.insert(node);
  }

  /// path_[from..] with the closing dependency `closing` is the loop.
  [[noreturn]] void report(std::ptrdiff_t from, const Dependency& closing) const {
    std::vector<std::string> components;
    std::vector<std::string> chain;
    for (auto i = static_cast<std::size_t>(from); i < path_.size(); ++i) {
      const std::string& name = system_.components[path_[i].component].name;
      if (std::find(components.begin(), components.end(), name) == components.end())
        components.push_back(name);
    }
    // Each step of the chain: a connection into an input that an output depends on.
    std::vector<const Dependency*> steps;
    for (auto i = static_cast<std::size_t>(from); i < edge_.size(); ++i) steps.push_back(&edge_[i]);
    steps.push_back(&closing);
    // Blamed: the loop's connection declared last (the one that closed it in the file).
    const Connection* last = closing.connection;
    for (const Dependency* d : steps) {
      chain.push_back(d->connection->from.text() + " -> " + d->connection->to.text());
      if (d->connection > last) last = d->connection;
    }
    fail_at(file_, last->to.at,
            "algebraic loop through " + join(components) + ": " + join(chain, ", ") +
                " (each needs the other within the same step: a topic is published once the "
                "inputs its outputs depend on are there; break the loop with outputs that depend "
                "on state alone, in a topic that waits for no input of the loop)");
  }

  const SystemStructure& system_;
  const std::string& file_;
  std::vector<std::vector<TopicSpec>> topics_;
  std::vector<TopicNode> path_;
  std::vector<Dependency> edge_;  ///< edge_[i] leads from path_[i] to path_[i + 1]
  std::set<TopicNode> done_;
};

void check_periods(const SystemStructure& system, const std::string& file) {
  const SimTimeNs base = system.base_tick_ns();
  const ComponentDecl* smallest = nullptr;
  for (const ComponentDecl& c : system.components)
    if (c.period_ns == base && smallest == nullptr) smallest = &c;
  for (const ComponentDecl& c : system.components) {
    if (c.period_ns <= 0) fail_at(file, c.period_at, "the period must be > 0");
    if (c.period_ns % base != 0)
      fail_at(file, c.period_at,
              std::to_string(c.period_ns) + " ns must be a multiple of the base tick " +
                  std::to_string(base) + " ns (the smallest period, " +
                  ticked(smallest->period_at.key) + ")");
  }
}

}  // namespace

const char* to_string(SignalType type) {
  switch (type) {
    case SignalType::real:
      return "real";
    case SignalType::integer:
      return "integer";
    case SignalType::boolean:
      return "boolean";
  }
  return "?";
}

const InputSpec* ComponentInterface::input(const std::string& name) const {
  for (const auto& port : inputs)
    if (port.name == name) return &port;
  return nullptr;
}

const OutputSpec* ComponentInterface::output(const std::string& name) const {
  for (const auto& port : outputs)
    if (port.name == name) return &port;
  return nullptr;
}

bool is_column_name(const std::string& name) {
  return !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
         std::all_of(name.begin(), name.end(), [](char ch) {
           return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
         });
}

std::string parse_port_ref(const std::string& text, PortRef& out) {
  const auto dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size() ||
      text.find('.', dot + 1) != std::string::npos)
    return "expected COMPONENT.PORT (one dot), got " + ticked(text);
  out.component = text.substr(0, dot);
  out.port = text.substr(dot + 1);
  return {};
}

const ComponentDecl* SystemStructure::find(const std::string& name) const {
  for (const auto& c : components)
    if (c.name == name) return &c;
  return nullptr;
}

std::vector<TopicSpec> SystemStructure::topics_of(const ComponentDecl& component) const {
  if (!component.interface.topics.empty()) return component.interface.topics;
  if (component.interface.outputs.empty()) return {};
  return {TopicSpec{component.name + "_state", names_of(component.interface.outputs), ""}};
}

std::string SystemStructure::topic_of(const ComponentDecl& component,
                                      const std::string& output) const {
  for (const TopicSpec& topic : topics_of(component))
    if (std::find(topic.outputs.begin(), topic.outputs.end(), output) != topic.outputs.end())
      return topic.name;
  return {};
}

std::vector<const Connection*> SystemStructure::sources_of(const std::string& component,
                                                           const std::string& input) const {
  std::vector<const Connection*> out;
  for (const auto& k : connections)
    if (k.to.component == component && k.to.port == input) out.push_back(&k);
  return out;
}

std::vector<TopicPlan> SystemStructure::topics() const {
  std::vector<TopicPlan> plans;
  for (const ComponentDecl& c : components) {
    for (const TopicSpec& topic : topics_of(c)) {
      TopicPlan plan{topic.name, topic.type_name, c.name, topic.outputs, {}};
      std::set<std::string> readers;
      for (const auto& k : connections)
        if (k.from.component == c.name && topic_of(c, k.from.port) == topic.name)
          readers.insert(k.to.component);
      plan.readers.assign(readers.begin(), readers.end());
      plans.push_back(std::move(plan));
    }
  }
  return plans;
}

SimTimeNs SystemStructure::base_tick_ns() const {
  SimTimeNs base = 0;
  for (const auto& c : components)
    if (c.period_ns > 0 && (base == 0 || c.period_ns < base)) base = c.period_ns;
  return base;
}

void check_structure(const SystemStructure& system, const std::string& file) {
  std::map<std::string, const ComponentDecl*> topic_writers;
  for (const ComponentDecl& c : system.components) {
    check_interface(system, c, file);
    for (const TopicSpec& topic : system.topics_of(c)) {
      const auto [it, fresh] = topic_writers.emplace(topic.name, &c);
      if (!fresh)
        fail_at(file, c.at,
                "topic " + ticked(topic.name) + " of " + ticked(c.name) + " is written by " +
                    ticked(it->second->name) + " too; rename one of the components");
    }
  }
  for (const Connection& k : system.connections) check_connection(system, k, file);
  check_inputs_connected(system, file);
  LoopFinder(system, file).check();
  check_periods(system, file);
}

}  // namespace cosim
