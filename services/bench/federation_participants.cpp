#include "bench/federation_participants.hpp"

namespace cosim::bench {

std::vector<std::string> spoke_names(int participants) {
  std::vector<std::string> names;
  for (int i = 1; i < participants; ++i) names.push_back("spoke" + std::to_string(i));
  return names;
}

HubParticipant::HubParticipant(SimTimeNs period_ns, const std::vector<std::string>& spokes,
                               Sink<VehicleState>& state_out)
    : replies(TopicTraits<MotorState>::topic, period_ns, spokes),
      period_ns_(period_ns),
      spokes_(spokes),
      state_out_(state_out) {}

void HubParticipant::publish_state_outputs(Step n, SimTimeNs time_ns) {
  VehicleState sample;
  sample.vehicle_id(name_);
  sample.step(static_cast<std::uint64_t>(n));
  sample.sim_time_ns(time_ns);
  sample.position_m(position_m_);
  sample.velocity_mps(velocity_mps_);
  state_out_.write(sample);
}

std::string HubParticipant::missing_inputs(SimTimeNs time_ns) const {
  return replies.missing_at(time_ns, spokes_);
}

StepResult HubParticipant::step(Step /*n*/, SimTimeNs time_ns) {
  double force_n = 0.0;
  for (std::size_t i = 0; i < spokes_.size(); ++i)
    force_n += replies.at(i, time_ns)->shaft_torque_nm();
  // A damped point mass: bounded whatever the step count, so every sample stays finite.
  velocity_mps_ += (force_n - velocity_mps_) * to_seconds(period_ns_);
  position_m_ += velocity_mps_ * to_seconds(period_ns_);
  replies.release_before(time_ns + period_ns_);
  return StepResult::running;
}

SpokeParticipant::SpokeParticipant(std::string name, SimTimeNs period_ns,
                                   Sink<MotorState>& reply_out)
    : hub_state(TopicTraits<VehicleState>::topic, period_ns, {kHubName}),
      name_(std::move(name)),
      period_ns_(period_ns),
      reply_out_(reply_out) {}

std::string SpokeParticipant::missing_inputs(SimTimeNs time_ns) const {
  return hub_state.missing_at(time_ns, hub_);
}

StepResult SpokeParticipant::step(Step n, SimTimeNs time_ns) {
  const VehicleState& hub = *hub_state.at(0, time_ns);
  MotorState reply;
  reply.vehicle_id(name_);
  reply.step(static_cast<std::uint64_t>(n));
  reply.sim_time_ns(time_ns);
  reply.shaft_torque_nm(1.0 - 0.5 * hub.velocity_mps());
  reply.shaft_speed_radps(hub.velocity_mps());
  reply_out_.write(reply);
  hub_state.release_before(time_ns + period_ns_);
  return StepResult::running;
}

}  // namespace cosim::bench
