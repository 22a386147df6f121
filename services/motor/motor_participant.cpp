#include "motor/motor_participant.hpp"

#include <limits>

#include "cosim/replay.hpp"

namespace cosim {

MotorParticipant::MotorParticipant(const Scenario& scenario, const MotorConfig& config,
                                   Sink<MotorState>& out, Sink<SignalSample>* supply)
    : kinematics(TopicTraits<VehicleKinematics>::topic, scenario.period_of("vehicle"),
                 scenario.vehicle_ids, config.period_ns),
      config_(config),
      vehicle_ids_(scenario.vehicle_ids),
      out_(out),
      supply_voltage_(
          connected_input(scenario, config.component, "supply_voltage_v", config.period_ns)),
      duty_(connected_input(scenario, config.component, "duty", config.period_ns)),
      supply_(supply) {
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    motors_.push_back(make_motor(config_));
    drives_.push_back(scenario.drive_of(i));
  }
}

void MotorParticipant::attach_inputs(InputHub& hub) {
  if (supply_voltage_) supply_voltage_.upstream->attach(hub);
  if (duty_) duty_.upstream->attach(hub);
}

bool MotorParticipant::present(const ConnectedInput& input, SimTimeNs time_ns) const {
  return !input || input.upstream->missing_at(time_ns, vehicle_ids_).empty();
}

std::string MotorParticipant::missing_inputs(SimTimeNs time_ns) const {
  std::string missing = kinematics.missing_at(time_ns, vehicle_ids_);
  if (missing.empty() && supply_voltage_)
    missing = supply_voltage_.upstream->missing_at(time_ns, vehicle_ids_);
  if (missing.empty() && duty_) missing = duty_.upstream->missing_at(time_ns, vehicle_ids_);
  return missing;
}

MotorParticipant::Present MotorParticipant::present_at(SimTimeNs time_ns) const {
  return {kinematics.missing_at(time_ns, vehicle_ids_).empty(), present(supply_voltage_, time_ns),
          present(duty_, time_ns)};
}

MotorInputs MotorParticipant::inputs_of(std::size_t i, SimTimeNs time_ns,
                                        const Present& there) const {
  constexpr double kNotYet = std::numeric_limits<double>::quiet_NaN();
  MotorInputs in;
  in.shaft_speed_radps =
      there.kinematics ? kinematics.at(i, time_ns)->shaft_speed_radps() : kNotYet;
  in.voltage_v = !supply_voltage_     ? drives_[i].voltage_at(time_ns)
                 : there.supply_voltage ? supply_voltage_.value_or(i, time_ns, 0.0)
                                        : kNotYet;
  in.duty = there.duty ? duty_.value_or(i, time_ns, 1.0) : kNotYet;
  in.supply_known_ahead = !supply_voltage_;
  return in;
}

void MotorParticipant::publish_supply(Step n, SimTimeNs time_ns, const Present& there) {
  SignalSample sample;
  sample.step(static_cast<std::uint64_t>(n));
  sample.sim_time_ns(time_ns);
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    sample.vehicle_id(vehicle_ids_[i]);
    sample.values() = {motors_[i]->supply_current_a(inputs_of(i, time_ns, there))};
    supply_->write(sample);
  }
  supply_published_ = true;
}

bool MotorParticipant::publish_ready_outputs(Step n, SimTimeNs time_ns) {
  if (supply_ == nullptr || supply_published_) return false;
  const Present there = present_at(time_ns);
  // The dynamic motor's supply current needs the duty of the step; the quasi-static
  // motor's follows every input of the step (eq. 4).
  const bool ready = motors_.front()->direct_feedthrough()
                         ? there.kinematics && there.supply_voltage && there.duty
                         : there.duty;
  if (!ready) return false;
  publish_supply(n, time_ns, there);
  return true;
}

StepResult MotorParticipant::step(Step n, SimTimeNs time_ns) {
  const Present there{true, true, true};  // phase C: every input is there
  if (supply_ != nullptr && !supply_published_) publish_supply(n, time_ns, there);
  supply_published_ = false;
  const double step_s = to_seconds(config_.period_ns);
  MotorState sample;
  sample.step(static_cast<std::uint64_t>(n));
  sample.sim_time_ns(time_ns);
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    const MotorOutputs o = motors_[i]->step(inputs_of(i, time_ns, there), step_s);
    sample.vehicle_id(vehicle_ids_[i]);
    sample.shaft_torque_nm(o.shaft_torque_nm);
    sample.shaft_speed_radps(o.shaft_speed_radps);
    sample.current_a(o.current_a);
    sample.voltage_v(o.voltage_v);
    sample.torque_speed_slope_nm_per_radps(o.torque_speed_slope_nm_per_radps);
    out_.write(sample);
  }
  const SimTimeNs next_ns = time_ns + config_.period_ns;
  kinematics.release_before(next_ns);
  if (supply_voltage_) supply_voltage_.upstream->release_before(next_ns);
  if (duty_) duty_.upstream->release_before(next_ns);
  return StepResult::running;
}

std::string motor_supply_topic(const Scenario& scenario, const MotorConfig& config) {
  const ComponentDecl* motor = scenario.structure.find(config.component);
  if (motor == nullptr) return {};
  for (const TopicSpec& topic : scenario.structure.topics_of(*motor))
    if (topic.type_name.empty()) return topic.name;
  return {};
}

std::unique_ptr<SteppedParticipant> make_motor_participant(
    const Scenario& scenario, const MotorConfig& config, Sink<MotorState>& out,
    InputPort<VehicleKinematics>*& kinematics, Sink<SignalSample>* supply, InputHub* hub) {
  if (config.implementation == Implementation::replay) {
    auto replay = std::make_unique<ReplayParticipant<MotorState, VehicleKinematics>>(
        "motor", config.name, config.replay_path, config.period_ns, scenario.period_of("vehicle"),
        scenario.vehicle_ids, out, config.state_topic());
    kinematics = &replay->gate;
    return replay;
  }
  auto live = std::make_unique<MotorParticipant>(scenario, config, out, supply);
  kinematics = &live->kinematics;
  if (hub != nullptr) live->attach_inputs(*hub);
  return live;
}

}  // namespace cosim
