#pragma once
// A component of a registered kind (cosim/components.hpp) in lockstep: one model per
// vehicle, its inputs fed by the topics its connections name (an IDL type of the paper's
// components, or cosim::SignalSample), its outputs written as cosim::SignalSample on each
// of its topics.
//
// Within step n a topic is published as soon as every input its outputs depend on holds
// its sample for n (a topic of state outputs at once, in phase A); the models advance to
// n + 1 once every input is there. The same participant runs over DDS and in one process.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"

namespace cosim {

/// Where a transport takes a participant's input ports, one call per port and type.
class InputHub {
 public:
  virtual ~InputHub() = default;
  virtual void add(InputPort<VehicleKinematics>& port) = 0;
  virtual void add(InputPort<VehicleState>& port) = 0;
  virtual void add(InputPort<MotorState>& port) = 0;
  virtual void add(InputPort<TerrainState>& port) = 0;
  virtual void add(InputPort<SignalSample>& port) = 0;
};

/// The samples of one topic that a component reads, and their values by field number (the
/// topic's outputs, in order).
class UpstreamTopic {
 public:
  virtual ~UpstreamTopic() = default;
  virtual const std::string& topic() const = 0;
  /// "" when every vehicle's sample for `time_ns` is there, else the first missing one.
  virtual std::string missing_at(SimTimeNs time_ns,
                                 const std::vector<std::string>& vehicle_ids) const = 0;
  /// Field `field` of vehicle number `vehicle`'s sample for `time_ns` (present).
  virtual double value(std::size_t vehicle, SimTimeNs time_ns, std::size_t field) const = 0;
  virtual void release_before(SimTimeNs time_ns) = 0;
  /// Hands the port to the transport.
  virtual void attach(InputHub& hub) = 0;
};

class ComponentParticipant final : public SteppedParticipant {
 public:
  /// `outputs`: a sink per topic of the component, in the order of
  /// SystemStructure::topics_of.
  ComponentParticipant(const Scenario& scenario, const ComponentConfig& component,
                       std::vector<Sink<SignalSample>*> outputs);
  ~ComponentParticipant() override;

  const std::string& role() const override { return kind_; }
  const std::string& name() const override { return name_; }
  SimTimeNs period_ns() const override { return period_ns_; }
  void publish_state_outputs(Step n, SimTimeNs time_ns) override;
  bool publish_ready_outputs(Step n, SimTimeNs time_ns) override;
  std::string missing_inputs(SimTimeNs time_ns) const override;
  StepResult step(Step n, SimTimeNs time_ns) override;

  /// Hands every input port to the transport.
  void attach_inputs(InputHub& hub);
  /// The topics it writes, in the order of the sinks given to the constructor.
  const std::vector<std::string>& topics() const { return topic_names_; }

 private:
  struct Source {
    std::size_t upstream;
    std::size_t field;
  };
  struct Input {
    std::vector<Source> sources;  ///< none: the default
    double default_value = 0.0;
  };
  struct Topic {
    std::vector<std::size_t> outputs;  ///< indices into the interface's outputs
    std::vector<std::size_t> needs;    ///< upstreams its outputs depend on
    Sink<SignalSample>* sink = nullptr;
    bool published = false;  ///< in the step under way
  };
  bool ready(const Topic& topic, const std::vector<bool>& present) const;
  /// Publishes the topics not yet out whose upstreams are `present`.
  bool publish_ready(Step n, SimTimeNs time_ns, const std::vector<bool>& present);
  /// Which upstreams hold every vehicle's sample for `time_ns`.
  std::vector<bool> present_at(SimTimeNs time_ns) const;
  /// Every input's value for vehicle number `vehicle` at `time_ns` (NaN where its upstream
  /// is not `present` yet).
  void gather(std::size_t vehicle, SimTimeNs time_ns, const std::vector<bool>& present);
  void publish(Topic& topic, Step n, SimTimeNs time_ns, const std::vector<bool>& present);

  std::string kind_;
  std::string name_;
  SimTimeNs period_ns_;
  std::vector<std::string> vehicle_ids_;
  std::vector<std::unique_ptr<UpstreamTopic>> upstreams_;
  std::vector<Input> inputs_;
  std::vector<Topic> topics_;
  std::vector<std::string> topic_names_;
  std::vector<std::unique_ptr<ComponentModel>> models_;  ///< one per vehicle
  std::vector<double> input_values_, output_values_;
};

/// Where a connection's output travels: its writer, topic, and field number in the topic.
struct SourceTopic {
  const ComponentDecl* writer = nullptr;
  TopicSpec topic;        ///< the topic carrying the output
  std::size_t field = 0;  ///< the output's position among topic.outputs
};
SourceTopic source_topic(const SystemStructure& system, const Connection& connection);

/// An input read from one connection: the upstream (nullptr when nothing is connected, so
/// the input keeps its default) and the field of its samples.
struct ConnectedInput {
  std::unique_ptr<UpstreamTopic> upstream;
  std::size_t field = 0;
  explicit operator bool() const { return upstream != nullptr; }
  /// Its value for vehicle number `vehicle` at `time_ns` (present), else `fallback`.
  double value_or(std::size_t vehicle, SimTimeNs time_ns, double fallback) const {
    return upstream ? upstream->value(vehicle, time_ns, field) : fallback;
  }
};
/// `input` of `component` as its connection feeds it (an input that is not `many`).
ConnectedInput connected_input(const Scenario& scenario, const std::string& component,
                               const std::string& input, SimTimeNs consumer_period_ns);

/// The upstream for `topic` of IDL type `type_name` ("" for SignalSample with
/// `values` fields), written with period `producer_period_ns`.
std::unique_ptr<UpstreamTopic> make_upstream(const std::string& topic, const std::string& type_name,
                                             std::size_t values, SimTimeNs producer_period_ns,
                                             const std::vector<std::string>& vehicle_ids,
                                             SimTimeNs consumer_period_ns);

}  // namespace cosim
