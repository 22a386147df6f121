// cosim-motor: the PMDC motor as a lockstep DDS participant.
#include "cosim/service_main.hpp"
#include "motor/motor_kind.hpp"
#include "motor/motor_participant.hpp"

namespace cosim {
namespace {

/// `--component NAME`'s motor, by default the first.
const MotorConfig& motor_of(const Scenario& s, const ServiceArgs& args) {
  const std::vector<const MotorConfig*> all = motors(s);
  if (args.component.empty()) return *all.front();
  if (const MotorConfig* m = motor_named(s, args.component)) return *m;
  std::string names;
  for (const MotorConfig* m : all) names += (names.empty() ? "" : ", ") + m->component;
  throw ScenarioError(s.file, "components",
                      "no motor `" + args.component + "` (motors: " + names + ")");
}

}  // namespace
}  // namespace cosim

int main(int argc, char** argv) {
  using namespace cosim;
  return run_service(
      argc, argv, "motor",
      [](const Scenario& s, const ServiceArgs& args) { return motor_of(s, args).name; },
      [](const Scenario& s, const ServiceArgs& args) {
        const MotorConfig& config = motor_of(s, args);
        // A motor left to another program may give no model: this one cannot play it (it
        // would run with no torque at all).
        if (!config.model_given)
          throw ScenarioError(
              s.file, config.component,
              "cosim-motor cannot play this motor: it is `implementation: " +
                  std::string(config.implementation == Implementation::replay ? "replay" : "external/exec") +
                  "` and the scenario gives no torque-speed line (max_tractive_force_n and "
                  "wheel_torque_slope_nm_per_mps, or stall_torque_nm and "
                  "torque_slope_nm_per_radps) for cosim-motor to play it with");
        ParticipantHost host(s, args.host, "motor", config.name);
        InputPort<VehicleKinematics>* kinematics = nullptr;
        const std::string supply_topic = motor_supply_topic(s, config);
        Sink<SignalSample>* supply =
            supply_topic.empty() ? nullptr : &host.signal_output(supply_topic);
        ParticipantHost::Inputs inputs(host);
        auto motor = make_motor_participant(
            s, config, host.output<MotorState>(config.state_topic()), kinematics, supply, &inputs);
        host.input(*kinematics);
        return host.run(*motor);
      });
}
