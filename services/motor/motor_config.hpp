#pragma once
// Configuration of the motor service (scenario keys `drivetrain:` and `motor:`).
#include <string>
#include <vector>

#include "cosim/participant_config.hpp"
#include "cosim/sim_time.hpp"

namespace cosim {

enum class MotorModelKind { quasi_static, dynamic };

/// Gear train and wheel between motor shaft and vehicle (paper eq. 1-3, 5).
struct DrivetrainConfig {
  double gear_ratio = 9.21;       ///< G: motor revolutions per wheel revolution
  double efficiency = 1.0;        ///< eta: gear transmission efficiency, (0, 1]
  double wheel_radius_m = 0.024;  ///< r
};

/// PMDC motor. The quasi-static model is T = T_stall - K * omega (eq. 4). It may be given
/// either at the shaft (stall_torque_nm, torque_slope_nm_per_radps) or, as in the paper's
/// Table 1, at the wheel (max_tractive_force_n, wheel_torque_slope_nm_per_mps = K_m of
/// eq. 6); the loader converts the latter through the drivetrain:
///   T_stall = F_max * r / (eta * G),   K = K_m * r / (eta * G^2).
/// The dynamic model adds the armature circuit: L di/dt = V - R i - k_e omega, T = k_t i.
/// Its electrical parameters, when not given, are derived from the quasi-static ones and
/// the supply voltage so that both models have the same steady state:
///   k_t = k_e = K * V / T_stall,  R = k_t * V / T_stall.
struct MotorConfig : ParticipantConfig {
  MotorConfig() : ParticipantConfig("motor") {}
  /// Its name in the system structure; its topics are `<component>_state` (MotorState)
  /// and, when read, `<component>_supply`.
  std::string component = "motor";
  std::string state_topic() const { return component + "_state"; }
  MotorModelKind model = MotorModelKind::quasi_static;
  SimTimeNs period_ns = 200'000'000;
  double stall_torque_nm = 0.0;                ///< T_stall at the rated supply voltage
  double torque_slope_nm_per_radps = 0.0;      ///< K
  double armature_resistance_ohm = 0.0;        ///< R (dynamic)
  double armature_inductance_h = 0.0;          ///< L (dynamic)
  double torque_constant_nm_per_a = 0.0;       ///< k_t (dynamic)
  double back_emf_constant_v_per_radps = 0.0;  ///< k_e (dynamic)
  double rated_voltage_v =
      6.0;  ///< supply voltage at which stall_torque_nm holds (= drive.supply_voltage_v)
  /// Whether the scenario gives the model's parameters (always for a builtin motor; for one
  /// played by another program only if its section gives them): cosim-motor refuses to
  /// play a motor without them.
  bool model_given = true;
};

}  // namespace cosim
