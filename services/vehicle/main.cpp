// cosim-vehicle: longitudinal vehicle dynamics as a lockstep DDS participant.
#include "cosim/service_main.hpp"
#include "vehicle/vehicle_participant.hpp"

int main(int argc, char** argv) {
  using namespace cosim;
  return run_service(
      argc, argv, "vehicle", [](const Scenario& s) { return s.vehicle.name; },
      [](const Scenario& s, const ServiceArgs& args) {
        ParticipantHost host(s, args.host, "vehicle", s.vehicle.name);
        Sink<VehicleKinematics>& kinematics = host.output<VehicleKinematics>();
        VehicleParticipant vehicle(s, kinematics, host.output<VehicleState>());
        host.input(vehicle.motor);
        host.input(vehicle.terrain);
        return host.run(vehicle);
      });
}
