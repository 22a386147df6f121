#pragma once
// The terrain in lockstep: vehicle positions from vehicle_kinematics in, the floor under
// each vehicle (terrain_state) out.
#include <memory>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"
#include "terrain/terrain_model.hpp"

namespace cosim {

class TerrainParticipant final : public SteppedParticipant {
 public:
  TerrainParticipant(const Scenario& scenario, Sink<TerrainState>& out);

  const std::string& role() const override { return role_; }
  const std::string& name() const override { return config_.name; }
  SimTimeNs period_ns() const override { return config_.period_ns; }
  std::string missing_inputs(SimTimeNs time_ns) const override;
  StepResult step(Step n, SimTimeNs time_ns) override;

  InputPort<VehicleKinematics> kinematics;

 private:
  const std::string role_ = "terrain";
  TerrainConfig config_;
  FloorProfile floor_;
  std::vector<std::string> vehicle_ids_;
  Sink<TerrainState>& out_;
};

/// The terrain role as the scenario configures it: the built-in model, or a replay of a
/// recording (`terrain.replay`). `kinematics` is set to the input port the host must feed.
std::unique_ptr<SteppedParticipant> make_terrain_participant(
    const Scenario& scenario, Sink<TerrainState>& out, InputPort<VehicleKinematics>*& kinematics);

}  // namespace cosim
