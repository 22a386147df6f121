#pragma once
// Configuration of the vehicle service (scenario key `vehicle:`, or a component of kind `vehicle`).
#include <string>
#include <vector>

#include "cosim/participant_config.hpp"
#include "cosim/sim_time.hpp"
#include "motor/motor_config.hpp"

namespace cosim {

enum class Integrator { euler, rk4 };

/// Longitudinal vehicle dynamics (eq. 7-23).
struct VehicleConfig : ParticipantConfig {
  VehicleConfig() : ParticipantConfig("vehicle") {}
  SimTimeNs period_ns = 200'000'000;
  double mass_kg = 1.2;
  double gravity_mps2 = 9.81;
  double air_density_kgpm3 = 1.2;  ///< rho (eq. 8)
  double frontal_area_m2 = 0.0;    ///< A_f; 0 makes drag vanish as in the paper
  double drag_coefficient = 0.0;   ///< C_d
  Integrator integrator = Integrator::euler;
  double initial_position_m = 0.0;
  double initial_velocity_mps = 0.0;
  DrivetrainConfig drivetrain;  ///< `drivetrain:`, between the motors' shafts and the wheel
};

}  // namespace cosim
