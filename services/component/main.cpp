// cosim-component: one component of a registered kind (cosim/components.hpp) as a lockstep
// DDS participant: `--component NAME` names it in the scenario.
#include "cosim/component_participant.hpp"
#include "cosim/service_main.hpp"

namespace cosim {
namespace {

const ComponentConfig& component_of(const Scenario& s, const ServiceArgs& args) {
  // Those played by a model; the paper's kinds have programs of their own.
  for (const ComponentConfig& c : s.components)
    if (c.setup->make_model && c.name == args.component) return c;
  std::string names;
  for (const ComponentConfig& c : s.components)
    if (c.setup->make_model) names += (names.empty() ? "" : ", ") + c.name;
  throw ScenarioError(s.file, "components",
                      "no component `" + args.component + "` of a registered kind (components: " +
                          (names.empty() ? "none" : names) + ")");
}

}  // namespace
}  // namespace cosim

int main(int argc, char** argv) {
  using namespace cosim;
  return run_service(
      argc, argv, "component",
      [](const Scenario& s, const ServiceArgs& args) { return component_of(s, args).name; },
      [](const Scenario& s, const ServiceArgs& args) {
        const ComponentConfig& component = component_of(s, args);
        ParticipantHost host(s, args.host, component.kind, component.name);
        std::vector<Sink<SignalSample>*> sinks;
        for (const TopicSpec& topic : s.structure.topics_of(*s.structure.find(component.name)))
          sinks.push_back(&host.signal_output(topic.name));
        ComponentParticipant participant(s, component, sinks);
        ParticipantHost::Inputs inputs(host);
        participant.attach_inputs(inputs);
        return host.run(participant);
      });
}
