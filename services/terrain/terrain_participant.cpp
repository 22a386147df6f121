#include "terrain/terrain_participant.hpp"

#include "cosim/replay.hpp"
#include "terrain/terrain_kind.hpp"

namespace cosim {

TerrainParticipant::TerrainParticipant(const Scenario& scenario, Sink<TerrainState>& out)
    : kinematics(TopicTraits<VehicleKinematics>::topic, scenario.period_of("vehicle"),
                 scenario.vehicle_ids, terrain_of(scenario).period_ns),
      config_(terrain_of(scenario)),
      floor_(terrain_of(scenario)),
      vehicle_ids_(scenario.vehicle_ids),
      out_(out) {}

std::string TerrainParticipant::missing_inputs(SimTimeNs time_ns) const {
  return kinematics.missing_at(time_ns, vehicle_ids_);
}

StepResult TerrainParticipant::step(Step n, SimTimeNs time_ns) {
  TerrainState sample;
  sample.step(static_cast<std::uint64_t>(n));
  sample.sim_time_ns(time_ns);
  for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
    const FloorPoint floor = floor_.at(kinematics.at(i, time_ns)->position_m());
    sample.vehicle_id(vehicle_ids_[i]);
    sample.slope_rad(floor.slope_rad);
    sample.rolling_coefficient(floor.rolling_coefficient);
    out_.write(sample);
  }
  kinematics.release_before(time_ns + config_.period_ns);
  return StepResult::running;
}

std::unique_ptr<SteppedParticipant> make_terrain_participant(
    const Scenario& scenario, Sink<TerrainState>& out, InputPort<VehicleKinematics>*& kinematics) {
  return make_kinematics_driven<TerrainParticipant>(
      scenario, terrain_of(scenario), "terrain", terrain_of(scenario).period_ns, out, kinematics);
}

}  // namespace cosim
