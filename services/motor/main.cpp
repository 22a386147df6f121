// cosim-motor: the PMDC motor as a lockstep DDS participant.
#include "cosim/service_main.hpp"
#include "motor/motor_participant.hpp"

int main(int argc, char** argv) {
  using namespace cosim;
  return run_service(
      argc, argv, "motor", [](const Scenario& s, const ServiceArgs&) { return s.motor.name; },
      [](const Scenario& s, const ServiceArgs& args) {
        ParticipantHost host(s, args.host, "motor", s.motor.name);
        InputPort<VehicleKinematics>* kinematics = nullptr;
        const std::string supply_topic = motor_supply_topic(s);
        Sink<SignalSample>* supply =
            supply_topic.empty() ? nullptr : &host.signal_output(supply_topic);
        ParticipantHost::Inputs inputs(host);
        auto motor =
            make_motor_participant(s, host.output<MotorState>(), kinematics, supply, &inputs);
        host.input(*kinematics);
        return host.run(*motor);
      });
}
