#pragma once
// The benchmark's federation (README "Performance"): the paper's topology generalised to N
// participants. A hub (like the vehicle) publishes its state in phase A of every step; each
// of N-1 spokes (like the motor and the terrain) computes a reply from the hub's state of
// that step; the hub completes its step once every reply is in, then advances. A step is
// therefore one fan-out and one fan-in through the real lockstep runner, ports and host.
// The hub's state goes out as `vehicle_state` and the replies come back as `motor_state`,
// keyed by spoke name; the models are trivial so that the figures measure the framework.
#include <string>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/topics.hpp"

namespace cosim::bench {

inline constexpr const char* kHubName = "hub";

/// Names of the spokes of a federation of `participants` (hub included).
std::vector<std::string> spoke_names(int participants);

class HubParticipant final : public SteppedParticipant {
 public:
  HubParticipant(SimTimeNs period_ns, const std::vector<std::string>& spokes,
                 Sink<VehicleState>& state_out);

  const std::string& role() const override { return role_; }
  const std::string& name() const override { return name_; }
  SimTimeNs period_ns() const override { return period_ns_; }
  void publish_state_outputs(Step n, SimTimeNs time_ns) override;
  std::string missing_inputs(SimTimeNs time_ns) const override;
  StepResult step(Step n, SimTimeNs time_ns) override;

  InputPort<MotorState> replies;

 private:
  const std::string role_ = "bench-hub";
  const std::string name_ = kHubName;
  SimTimeNs period_ns_;
  std::vector<std::string> spokes_;
  Sink<VehicleState>& state_out_;
  double position_m_ = 0.0;
  double velocity_mps_ = 1.0;
};

class SpokeParticipant final : public SteppedParticipant {
 public:
  SpokeParticipant(std::string name, SimTimeNs period_ns, Sink<MotorState>& reply_out);

  const std::string& role() const override { return role_; }
  const std::string& name() const override { return name_; }
  SimTimeNs period_ns() const override { return period_ns_; }
  std::string missing_inputs(SimTimeNs time_ns) const override;
  StepResult step(Step n, SimTimeNs time_ns) override;

  InputPort<VehicleState> hub_state;

 private:
  const std::string role_ = "bench-spoke";
  std::string name_;
  SimTimeNs period_ns_;
  const std::vector<std::string> hub_{kHubName};
  Sink<MotorState>& reply_out_;
};

}  // namespace cosim::bench
