#include "motor/motor_participant.hpp"

#include "cosim/replay.hpp"

namespace cosim {

MotorParticipant::MotorParticipant(const Scenario& scenario, Sink<MotorState>& out)
    : kinematics(TopicTraits<VehicleKinematics>::topic, scenario.vehicle.period_ns,
                 scenario.vehicle_ids, scenario.motor.period_ns),
      config_(scenario.motor),
      vehicle_ids_(scenario.vehicle_ids),
      out_(out) {
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    motors_.push_back(make_motor(config_));
    drives_.push_back(scenario.drive_of(i));
  }
}

std::string MotorParticipant::missing_inputs(SimTimeNs time_ns) const {
  return kinematics.missing_at(time_ns, vehicle_ids_);
}

StepResult MotorParticipant::step(Step n, SimTimeNs time_ns) {
  const double step_s = to_seconds(config_.period_ns);
  MotorState sample;
  sample.step(static_cast<std::uint64_t>(n));
  sample.sim_time_ns(time_ns);
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    const VehicleKinematics& in = *kinematics.at(i, time_ns);
    const double voltage_v = drives_[i].voltage_at(time_ns);
    const MotorOutputs o = motors_[i]->step({in.shaft_speed_radps(), voltage_v}, step_s);
    sample.vehicle_id(vehicle_ids_[i]);
    sample.shaft_torque_nm(o.shaft_torque_nm);
    sample.shaft_speed_radps(o.shaft_speed_radps);
    sample.current_a(o.current_a);
    sample.voltage_v(o.voltage_v);
    sample.torque_speed_slope_nm_per_radps(o.torque_speed_slope_nm_per_radps);
    out_.write(sample);
  }
  kinematics.release_before(time_ns + config_.period_ns);
  return StepResult::running;
}

std::unique_ptr<SteppedParticipant> make_motor_participant(
    const Scenario& scenario, Sink<MotorState>& out, InputPort<VehicleKinematics>*& kinematics) {
  return make_kinematics_driven<MotorParticipant>(scenario, scenario.motor, "motor",
                                                  scenario.motor.period_ns, out, kinematics);
}

}  // namespace cosim
