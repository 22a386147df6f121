#include "vehicle/vehicle_participant.hpp"

#include <algorithm>

#include "motor/motor_kind.hpp"
#include "motor/motor_model.hpp"
#include "terrain/terrain_kind.hpp"
#include "vehicle/vehicle_kind.hpp"
#include "vehicle/vehicle_ports.hpp"

namespace cosim {

static_assert(kVehicleMaxMotors == VehicleInputs::kMaxMotorDrives,
              "the loader's motor limit is the model's");

VehicleParticipant::VehicleParticipant(const Scenario& scenario,
                                       Sink<VehicleKinematics>& kinematics_out,
                                       Sink<VehicleState>& state_out)
    : terrain(TopicTraits<TerrainState>::topic, terrain_of(scenario).period_ns,
              scenario.vehicle_ids, vehicle_of(scenario).period_ns),
      config_(vehicle_of(scenario)),
      drivetrain_(vehicle_of(scenario).drivetrain),
      end_(scenario.end),
      vehicle_ids_(scenario.vehicle_ids),
      kinematics_out_(kinematics_out),
      state_out_(state_out) {
  for (const MotorConfig* m : cosim::motors(scenario))
    motors.push_back(std::make_unique<InputPort<MotorState>>(
        m->state_topic(), m->period_ns, scenario.vehicle_ids, vehicle_of(scenario).period_ns));
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    vehicles_.emplace_back(vehicle_config(scenario, i), drivetrain_);
    latest_cutoff_ns_ = std::max(latest_cutoff_ns_, scenario.drive_of(i).cutoff_ns);
  }
}

void VehicleParticipant::publish_state_outputs(Step n, SimTimeNs time_ns) {
  VehicleKinematics sample;
  sample.step(static_cast<std::uint64_t>(n));
  sample.sim_time_ns(time_ns);
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    sample.vehicle_id(vehicle_ids_[i]);
    sample.position_m(vehicles_[i].position_m());
    sample.velocity_mps(vehicles_[i].velocity_mps());
    sample.shaft_speed_radps(shaft_speed_radps(drivetrain_, vehicles_[i].velocity_mps()));
    kinematics_out_.write(sample);
  }
}

std::string VehicleParticipant::missing_inputs(SimTimeNs time_ns) const {
  for (const auto& motor : motors) {
    std::string missing = motor->missing_at(time_ns, vehicle_ids_);
    if (!missing.empty()) return missing;
  }
  return terrain.missing_at(time_ns, vehicle_ids_);
}

StepResult VehicleParticipant::step(Step n, SimTimeNs time_ns) {
  const double step_s = to_seconds(config_.period_ns);
  VehicleState sample;
  sample.step(static_cast<std::uint64_t>(n));
  sample.sim_time_ns(time_ns);
  bool all_held_at_rest = true;
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    const MotorState& m = *motors.front()->at(i, time_ns);
    const TerrainState& t = *terrain.at(i, time_ns);
    VehicleInputs inputs{m.shaft_torque_nm(), m.torque_speed_slope_nm_per_radps(), t.slope_rad(),
                         t.rolling_coefficient()};
    for (std::size_t k = 1; k < motors.size(); ++k) {
      const MotorState& more = *motors[k]->at(i, time_ns);
      inputs.add_drive({more.shaft_torque_nm(), more.torque_speed_slope_nm_per_radps()});
    }
    const VehicleStepOutputs o = vehicles_[i].step(inputs, step_s);
    sample.vehicle_id(vehicle_ids_[i]);
    sample.position_m(o.position_m);
    sample.velocity_mps(o.velocity_mps);
    sample.acceleration_mps2(o.forces.acceleration_mps2);
    sample.tractive_force_n(o.forces.tractive_force_n);
    sample.rolling_resistance_n(o.forces.rolling_resistance_n);
    sample.grade_resistance_n(o.forces.grade_resistance_n);
    sample.aero_drag_n(o.forces.aero_drag_n);
    sample.inertia_force_n(o.forces.inertia_force_n);
    state_out_.write(sample);
    all_held_at_rest =
        all_held_at_rest && o.velocity_mps == 0.0 && o.forces.acceleration_mps2 == 0.0;
  }
  for (auto& motor : motors) motor->release_before(time_ns + config_.period_ns);
  terrain.release_before(time_ns + config_.period_ns);
  const bool after_cutoff = time_ns >= latest_cutoff_ns_;  // every vehicle's
  return end_.stop_when_at_rest && after_cutoff && all_held_at_rest ? StepResult::finished
                                                                    : StepResult::running;
}

}  // namespace cosim
