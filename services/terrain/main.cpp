// cosim-terrain: the floor profile as a lockstep DDS participant.
#include "cosim/service_main.hpp"
#include "terrain/terrain_participant.hpp"

int main(int argc, char** argv) {
  using namespace cosim;
  return run_service(
      argc, argv, "terrain", [](const Scenario& s) { return s.terrain.name; },
      [](const Scenario& s, const ServiceArgs& args) {
        ParticipantHost host(s, args.host, "terrain", s.terrain.name);
        TerrainParticipant terrain(s, host.output<TerrainState>());
        host.input(terrain.kinematics);
        return host.run(terrain);
      });
}
