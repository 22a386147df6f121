#include "cosim/component_participant.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cosim {
namespace {

constexpr double kNotYet = std::numeric_limits<double>::quiet_NaN();

/// An upstream of one of the paper's IDL types; fields in TopicTraits order.
template <class T>
class TypedUpstream final : public UpstreamTopic {
 public:
  TypedUpstream(const std::string& topic, SimTimeNs producer_period_ns,
                const std::vector<std::string>& vehicle_ids, SimTimeNs consumer_period_ns)
      : port_(topic, producer_period_ns, vehicle_ids, consumer_period_ns) {}
  const std::string& topic() const override { return port_.topic(); }
  std::string missing_at(SimTimeNs time_ns,
                         const std::vector<std::string>& vehicle_ids) const override {
    return port_.missing_at(time_ns, vehicle_ids);
  }
  double value(std::size_t vehicle, SimTimeNs time_ns, std::size_t field) const override {
    const T& sample = *port_.at(vehicle, time_ns);
    double out = kNotYet;
    std::size_t i = 0;
    TopicTraits<T>::fields(sample, [&](const char*, double v) {
      if (i++ == field) out = v;
    });
    return out;
  }
  void release_before(SimTimeNs time_ns) override { port_.release_before(time_ns); }
  void attach(InputHub& hub) override { hub.add(port_); }

 private:
  InputPort<T> port_;
};

/// An upstream of SignalSample with a fixed number of values.
class SignalUpstream final : public UpstreamTopic {
 public:
  SignalUpstream(const std::string& topic, std::size_t values, SimTimeNs producer_period_ns,
                 const std::vector<std::string>& vehicle_ids, SimTimeNs consumer_period_ns)
      : port_(topic, producer_period_ns, vehicle_ids, consumer_period_ns) {
    port_.check = [values](const SignalSample& s) -> std::string {
      if (s.values().size() == values) return {};
      return "carries " + std::to_string(s.values().size()) + " values, expected " +
             std::to_string(values);
    };
  }
  const std::string& topic() const override { return port_.topic(); }
  std::string missing_at(SimTimeNs time_ns,
                         const std::vector<std::string>& vehicle_ids) const override {
    return port_.missing_at(time_ns, vehicle_ids);
  }
  double value(std::size_t vehicle, SimTimeNs time_ns, std::size_t field) const override {
    return port_.at(vehicle, time_ns)->values()[field];
  }
  void release_before(SimTimeNs time_ns) override { port_.release_before(time_ns); }
  void attach(InputHub& hub) override { hub.add(port_); }

 private:
  InputPort<SignalSample> port_;
};

}  // namespace

std::unique_ptr<UpstreamTopic> make_upstream(const std::string& topic, const std::string& type_name,
                                             std::size_t values, SimTimeNs producer_period_ns,
                                             const std::vector<std::string>& vehicle_ids,
                                             SimTimeNs consumer_period_ns) {
  const auto typed = [&](auto sample) -> std::unique_ptr<UpstreamTopic> {
    using T = decltype(sample);
    return std::make_unique<TypedUpstream<T>>(topic, producer_period_ns, vehicle_ids,
                                              consumer_period_ns);
  };
  if (type_name.empty())
    return std::make_unique<SignalUpstream>(topic, values, producer_period_ns, vehicle_ids,
                                            consumer_period_ns);
  std::unique_ptr<UpstreamTopic> upstream;
  if (with_step_type(type_name, [&](auto sample) { upstream = typed(sample); })) return upstream;
  throw std::logic_error("no upstream for the type " + type_name + " of topic " + topic);
}

SourceTopic source_topic(const SystemStructure& system, const Connection& connection) {
  SourceTopic out;
  out.writer = system.find(connection.from.component);
  const std::string name = system.topic_of(*out.writer, connection.from.port);
  for (const TopicSpec& t : system.topics_of(*out.writer))
    if (t.name == name) out.topic = t;
  out.field = static_cast<std::size_t>(
      std::find(out.topic.outputs.begin(), out.topic.outputs.end(), connection.from.port) -
      out.topic.outputs.begin());
  return out;
}

ConnectedInput connected_input(const Scenario& scenario, const std::string& component,
                               const std::string& input, SimTimeNs consumer_period_ns) {
  ConnectedInput out;
  const std::vector<const Connection*> sources = scenario.structure.sources_of(component, input);
  if (sources.empty()) return out;
  if (sources.size() > 1)
    throw std::logic_error(component + "." + input + ": more than one connection");
  const SourceTopic from = source_topic(scenario.structure, *sources.front());
  out.upstream = make_upstream(from.topic.name, from.topic.type_name, from.topic.outputs.size(),
                               from.writer->period_ns, scenario.vehicle_ids, consumer_period_ns);
  out.field = from.field;
  return out;
}

ComponentParticipant::ComponentParticipant(const Scenario& scenario,
                                           const ComponentConfig& component,
                                           std::vector<Sink<SignalSample>*> outputs)
    : kind_(component.kind),
      name_(component.name),
      period_ns_(component.period_ns),
      vehicle_ids_(scenario.vehicle_ids) {
  const SystemStructure& system = scenario.structure;
  const ComponentDecl& self = *system.find(component.name);
  const ComponentInterface& ports = component.setup->interface;
  // An upstream per topic read; a source per connection into each input.
  std::vector<std::string> upstream_topics;
  for (const InputSpec& spec : ports.inputs) {
    Input input;
    input.default_value = spec.default_value;
    for (const Connection* k : system.sources_of(component.name, spec.name)) {
      const SourceTopic from = source_topic(system, *k);
      auto at = std::find(upstream_topics.begin(), upstream_topics.end(), from.topic.name);
      if (at == upstream_topics.end()) {
        upstreams_.push_back(make_upstream(from.topic.name, from.topic.type_name,
                                           from.topic.outputs.size(), from.writer->period_ns,
                                           vehicle_ids_, period_ns_));
        upstream_topics.push_back(from.topic.name);
        at = upstream_topics.end() - 1;
      }
      input.sources.push_back({static_cast<std::size_t>(at - upstream_topics.begin()), from.field});
    }
    inputs_.push_back(std::move(input));
  }
  // The topics, and the upstreams each must wait for.
  const std::vector<TopicSpec> specs = system.topics_of(self);
  if (specs.size() != outputs.size())
    throw std::logic_error(name_ + ": " + std::to_string(specs.size()) + " topics, " +
                           std::to_string(outputs.size()) + " sinks");
  for (std::size_t t = 0; t < specs.size(); ++t) {
    Topic topic;
    topic.sink = outputs[t];
    for (const std::string& output : specs[t].outputs) {
      std::size_t index = 0;
      while (ports.outputs[index].name != output) ++index;
      topic.outputs.push_back(index);
      for (const std::string& needed : ports.outputs[index].depends_on) {
        std::size_t input = 0;
        while (ports.inputs[input].name != needed) ++input;
        for (const Source& source : inputs_[input].sources)
          if (std::find(topic.needs.begin(), topic.needs.end(), source.upstream) ==
              topic.needs.end())
            topic.needs.push_back(source.upstream);
      }
    }
    topics_.push_back(std::move(topic));
    topic_names_.push_back(specs[t].name);
  }
  for (std::size_t v = 0; v < vehicle_ids_.size(); ++v)
    models_.push_back(component.setup->make_model(v));
  input_values_.assign(inputs_.size(), 0.0);
  output_values_.assign(ports.outputs.size(), 0.0);
}

ComponentParticipant::~ComponentParticipant() = default;

void ComponentParticipant::attach_inputs(InputHub& hub) {
  for (auto& upstream : upstreams_) upstream->attach(hub);
}

std::vector<bool> ComponentParticipant::present_at(SimTimeNs time_ns) const {
  std::vector<bool> present(upstreams_.size());
  for (std::size_t u = 0; u < upstreams_.size(); ++u)
    present[u] = upstreams_[u]->missing_at(time_ns, vehicle_ids_).empty();
  return present;
}

bool ComponentParticipant::ready(const Topic& topic, const std::vector<bool>& present) const {
  for (std::size_t u : topic.needs)
    if (!present[u]) return false;
  return true;
}

void ComponentParticipant::gather(std::size_t vehicle, SimTimeNs time_ns,
                                  const std::vector<bool>& present) {
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const Input& input = inputs_[i];
    if (input.sources.empty()) {
      input_values_[i] = input.default_value;
      continue;
    }
    double sum = 0.0;
    for (std::size_t s = 0; s < input.sources.size(); ++s) {
      const Source& source = input.sources[s];
      const double value = present[source.upstream]
                               ? upstreams_[source.upstream]->value(vehicle, time_ns, source.field)
                               : kNotYet;
      sum = s == 0 ? value : sum + value;  // one source: its value exactly
    }
    input_values_[i] = sum;
  }
}

void ComponentParticipant::publish(Topic& topic, Step n, SimTimeNs time_ns,
                                   const std::vector<bool>& present) {
  SignalSample sample;
  sample.step(static_cast<std::uint64_t>(n));
  sample.sim_time_ns(time_ns);
  const double step_s = to_seconds(period_ns_);
  for (std::size_t v = 0; v < vehicle_ids_.size(); ++v) {
    gather(v, time_ns, present);
    models_[v]->outputs({n, time_ns, step_s, v}, input_values_, output_values_);
    sample.vehicle_id(vehicle_ids_[v]);
    std::vector<double>& values = sample.values();
    values.clear();
    for (std::size_t o : topic.outputs) values.push_back(output_values_[o]);
    topic.sink->write(sample);
  }
  topic.published = true;
}

void ComponentParticipant::publish_state_outputs(Step n, SimTimeNs time_ns) {
  publish_ready_outputs(n, time_ns);
}

bool ComponentParticipant::publish_ready_outputs(Step n, SimTimeNs time_ns) {
  if (std::all_of(topics_.begin(), topics_.end(), [](const Topic& t) { return t.published; }))
    return false;
  return publish_ready(n, time_ns, present_at(time_ns));
}

bool ComponentParticipant::publish_ready(Step n, SimTimeNs time_ns,
                                         const std::vector<bool>& present) {
  bool any = false;
  for (Topic& topic : topics_) {
    if (topic.published || !ready(topic, present)) continue;
    publish(topic, n, time_ns, present);
    any = true;
  }
  return any;
}

std::string ComponentParticipant::missing_inputs(SimTimeNs time_ns) const {
  for (const auto& upstream : upstreams_) {
    std::string missing = upstream->missing_at(time_ns, vehicle_ids_);
    if (!missing.empty()) return missing;
  }
  return {};
}

StepResult ComponentParticipant::step(Step n, SimTimeNs time_ns) {
  const std::vector<bool> present(upstreams_.size(), true);  // phase C: every input is there
  publish_ready(n, time_ns, present);                        // whatever is left
  const double step_s = to_seconds(period_ns_);
  for (std::size_t v = 0; v < vehicle_ids_.size(); ++v) {
    gather(v, time_ns, present);
    models_[v]->advance({n, time_ns, step_s, v}, input_values_);
  }
  for (Topic& topic : topics_) topic.published = false;
  for (auto& upstream : upstreams_) upstream->release_before(time_ns + period_ns_);
  return StepResult::running;
}

}  // namespace cosim
