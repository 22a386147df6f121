#pragma once
// The vehicle in lockstep. At the start of step k it publishes vehicle_kinematics from its
// state (what the motor and the terrain need for step k); with motor_state and
// terrain_state of step k it publishes vehicle_state k and advances to k+1 (eq. 19-20).
// It ends the run when every vehicle is held at rest after the drive's cut-off.
#include <memory>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"
#include "vehicle/vehicle_model.hpp"

namespace cosim {

class VehicleParticipant final : public SteppedParticipant {
 public:
  VehicleParticipant(const Scenario& scenario, Sink<VehicleKinematics>& kinematics_out,
                     Sink<VehicleState>& state_out);

  const std::string& role() const override { return role_; }
  const std::string& name() const override { return config_.name; }
  SimTimeNs period_ns() const override { return config_.period_ns; }
  void publish_state_outputs(Step n, SimTimeNs time_ns) override;
  std::string missing_inputs(SimTimeNs time_ns) const override;
  StepResult step(Step n, SimTimeNs time_ns) override;

  /// One port per motor (topic `<motor>_state`), the first motor's first; their tractive
  /// forces add up.
  std::vector<std::unique_ptr<InputPort<MotorState>>> motors;
  InputPort<TerrainState> terrain;

 private:
  const std::string role_ = "vehicle";
  VehicleConfig config_;
  DrivetrainConfig drivetrain_;
  SimTimeNs latest_cutoff_ns_ = 0;  ///< the last vehicle's cut-off
  EndCondition end_;
  std::vector<std::string> vehicle_ids_;
  std::vector<VehicleModel> vehicles_;
  Sink<VehicleKinematics>& kinematics_out_;
  Sink<VehicleState>& state_out_;
};

}  // namespace cosim
