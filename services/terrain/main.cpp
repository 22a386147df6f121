// cosim-terrain: the floor profile as a lockstep DDS participant.
#include "cosim/service_main.hpp"
#include "terrain/terrain_kind.hpp"
#include "terrain/terrain_participant.hpp"

int main(int argc, char** argv) {
  using namespace cosim;
  return run_service(
      argc, argv, "terrain",
      [](const Scenario& s, const ServiceArgs&) { return terrain_of(s).name; },
      [](const Scenario& s, const ServiceArgs& args) {
        ParticipantHost host(s, args.host, "terrain", terrain_of(s).name);
        InputPort<VehicleKinematics>* kinematics = nullptr;
        auto terrain = make_terrain_participant(s, host.output<TerrainState>(), kinematics);
        host.input(*kinematics);
        return host.run(*terrain);
      });
}
