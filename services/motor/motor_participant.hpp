#pragma once
// The motor in lockstep: shaft speed from vehicle_kinematics and the drive schedule's
// voltage in, motor_state out, for every vehicle of the scenario.
#include <memory>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"
#include "motor/motor_model.hpp"

namespace cosim {

class MotorParticipant final : public SteppedParticipant {
 public:
  MotorParticipant(const Scenario& scenario, Sink<MotorState>& out);

  const std::string& role() const override { return role_; }
  const std::string& name() const override { return config_.name; }
  SimTimeNs period_ns() const override { return config_.period_ns; }
  std::string missing_inputs(SimTimeNs time_ns) const override;
  StepResult step(Step n, SimTimeNs time_ns) override;

  InputPort<VehicleKinematics> kinematics;

 private:
  const std::string role_ = "motor";
  MotorConfig config_;
  std::vector<DriveSchedule> drives_;  // one per vehicle
  std::vector<std::string> vehicle_ids_;
  std::vector<std::unique_ptr<MotorModel>> motors_;  // one per vehicle
  Sink<MotorState>& out_;
};

/// The motor role as the scenario configures it: the built-in model, or a replay of a
/// recording (`motor.replay`). `kinematics` is set to the input port the host must feed.
std::unique_ptr<SteppedParticipant> make_motor_participant(
    const Scenario& scenario, Sink<MotorState>& out, InputPort<VehicleKinematics>*& kinematics);

}  // namespace cosim
