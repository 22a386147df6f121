#pragma once
// The system structure: components (named instances of a kind, each declaring its ports)
// and connections from output ports to input ports, checked once before anything starts.
//
// A component kind declares, per instance (its ports may depend on its parameters):
//   - inputs: name, unit, type, and a default used when nothing is connected (an input
//     without one must be connected); an input marked `many` takes any number of
//     connections, summed (the vehicle's tractive forces);
//   - outputs: name, unit, type, and the inputs of the same step the output's value
//     depends on (direct feedthrough; none: it depends on the state alone);
//   - topics: the groups of outputs published together, once per step. An output may be
//     carried by several topics; a connection reads it from the first that carries it.
// From the connections follows the order within a step: a topic can be published at
// step n once every input its outputs depend on holds its sample for step n. A cycle of
// such dependencies (an algebraic loop) can never be published and is refused, naming the
// components of the loop.
//
// Plain data and checks: nothing here knows DDS, YAML or a component kind's code.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "cosim/participant_config.hpp"
#include "cosim/scenario_error.hpp"
#include "cosim/sim_time.hpp"

namespace cosim {

enum class SignalType { real, integer, boolean };
const char* to_string(SignalType type);

/// Where something was declared in the scenario file, for one-line errors.
struct SourceRef {
  std::string key;  ///< dotted path, e.g. "connections[2].to"
  int line = 0;     ///< 1-based; 0 when unknown
};

struct InputSpec {
  std::string name;
  std::string unit;  ///< "1" for a dimensionless value
  SignalType type = SignalType::real;
  bool has_default = false;  ///< false: the input must be connected
  double default_value = 0.0;
  std::string default_text;  ///< how the default is documented ("1", "the drive schedule")
  bool many = false;         ///< any number of connections, summed
  std::string description;
};

struct OutputSpec {
  std::string name;
  std::string unit;
  SignalType type = SignalType::real;
  /// Inputs whose value at step n this output's value at step n depends on.
  std::vector<std::string> depends_on;
  std::string description;
};

/// An input without a default (set has_default and default_value for one).
inline InputSpec input_port(std::string name, std::string unit, std::string description) {
  InputSpec in;
  in.name = std::move(name);
  in.unit = std::move(unit);
  in.description = std::move(description);
  return in;
}

/// An input with a default.
inline InputSpec input_port(std::string name, std::string unit, std::string description,
                            double default_value, std::string default_text) {
  InputSpec in = input_port(std::move(name), std::move(unit), std::move(description));
  in.has_default = true;
  in.default_value = default_value;
  in.default_text = std::move(default_text);
  return in;
}

/// Outputs published together, once per step, as one sample.
struct TopicSpec {
  std::string name;
  std::vector<std::string> outputs;
  /// The IDL type it travels as; "" for cosim::SignalSample (the outputs as numbers, in
  /// this order).
  std::string type_name;
};

/// The ports of one component.
struct ComponentInterface {
  std::vector<InputSpec> inputs;
  std::vector<OutputSpec> outputs;
  /// Empty: one topic, `<component>_state`, carrying every output.
  std::vector<TopicSpec> topics;

  const InputSpec* input(const std::string& name) const;
  const OutputSpec* output(const std::string& name) const;
};

/// `COMPONENT.PORT` as written in a connection.
struct PortRef {
  std::string component;
  std::string port;
  SourceRef at;
  std::string text() const { return component + "." + port; }
};

/// Whether `name` can name a recording column or table: A-Z a-z 0-9 _, starting with a
/// letter or _ (component names start their topics' names, outputs name columns).
bool is_column_name(const std::string& name);

/// Parses "COMPONENT.PORT"; "" on success, else what is wrong with the text.
std::string parse_port_ref(const std::string& text, PortRef& out);

struct Connection {
  PortRef from;  ///< an output
  PortRef to;    ///< an input
};

struct ComponentDecl {
  std::string name;
  std::string participant;  ///< the DDS participant that plays it (its name unless renamed)
  std::string kind;
  Implementation implementation = Implementation::builtin;
  SimTimeNs period_ns = 0;  ///< > 0
  std::string host;         ///< "": the launcher's machine
  ComponentInterface interface;
  SourceRef at;         ///< the component's own key
  SourceRef period_at;  ///< its period key (or the component, where the kind's default holds)

  /// The name of the DDS participant that plays it: `participant`, else its own name.
  const std::string& participant_name() const { return participant.empty() ? name : participant; }
};

/// A topic of the system: who writes it, what it carries, who reads it.
struct TopicPlan {
  std::string topic;
  std::string type_name;             ///< as TopicSpec::type_name
  std::string writer;                ///< component name
  std::vector<std::string> outputs;  ///< port names, in the kind's order
  std::vector<std::string> readers;  ///< components with an input connected to it, sorted
};

class SystemStructure {
 public:
  std::vector<ComponentDecl> components;
  std::vector<Connection> connections;

  const ComponentDecl* find(const std::string& name) const;
  /// The topics of `component` (its interface's, or the one default topic).
  std::vector<TopicSpec> topics_of(const ComponentDecl& component) const;
  /// The topic that carries `output` of `component` first ("" if none does).
  std::string topic_of(const ComponentDecl& component, const std::string& output) const;
  /// The connections into `component`.`input`, in file order.
  std::vector<const Connection*> sources_of(const std::string& component,
                                            const std::string& input) const;
  /// Every topic, in component order, then the kind's topic order.
  std::vector<TopicPlan> topics() const;
  /// The smallest period (the base tick).
  SimTimeNs base_tick_ns() const;
};

/// Checks the structure and throws ScenarioError ("FILE: KEY: problem (line N)") on the
/// first problem: a kind's topic naming an unknown output or an output in no topic; a
/// connection naming an unknown component or port, from an input or to an output; a unit
/// or type mismatch; an input connected twice (unless it takes many), or not at all
/// without a default; an algebraic loop (naming its components); a period that is not a
/// multiple of the base tick.
void check_structure(const SystemStructure& system, const std::string& file);

}  // namespace cosim
