// cosim-vehicle: longitudinal vehicle dynamics as a lockstep DDS participant.
#include "cosim/service_main.hpp"
#include "cosim/step_times.hpp"
#include "vehicle/vehicle_kind.hpp"
#include "vehicle/vehicle_participant.hpp"

int main(int argc, char** argv) {
  using namespace cosim;
  return run_service(
      argc, argv, "vehicle",
      [](const Scenario& s, const ServiceArgs&) { return vehicle_of(s).name; },
      [](const Scenario& s, const ServiceArgs& args) {
        ParticipantHost host(s, args.host, "vehicle", vehicle_of(s).name);
        Sink<VehicleKinematics>& kinematics = host.output<VehicleKinematics>();
        VehicleParticipant vehicle(s, kinematics, host.output<VehicleState>());
        for (auto& motor : vehicle.motors) host.input(*motor);
        host.input(vehicle.terrain);
        // Opt-in per-step wall-clock record for the benchmark (COSIM_STEP_TIMES=FILE).
        StepTimes timed(vehicle, last_step_for(s.end.max_time_ns, vehicle_of(s).period_ns));
        return host.run(timed.participant());
      });
}
