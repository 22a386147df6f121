#pragma once
// The vehicle kind's ports (cosim/system.hpp). Topics `<component>_kinematics` (type
// cosim::VehicleKinematics: the state, published before the step's inputs are needed) and
// `<component>_state` (cosim::VehicleState: forces and acceleration at the step).
#include <cstddef>
#include <string>
#include <vector>

#include "cosim/system.hpp"

namespace cosim {

/// The most motors one vehicle takes (VehicleInputs::kMaxMotorDrives).
constexpr std::size_t kVehicleMaxMotors = 8;

inline ComponentInterface vehicle_interface(const std::string& component) {
  const std::vector<std::string> inputs = {"shaft_torque_nm", "torque_speed_slope_nm_per_radps",
                                           "slope_rad", "rolling_coefficient"};
  auto defaulted = [](const char* name, const char* unit, const char* description) {
    return input_port(name, unit, description, 0.0, "0");
  };
  ComponentInterface i;
  InputSpec torque = defaulted("shaft_torque_nm", "N.m", "motor shaft torque (eq. 3)");
  torque.many = true;
  InputSpec slope = defaulted("torque_speed_slope_nm_per_radps", "N.m.s/rad",
                              "the motor's dT/domega at this step");
  slope.many = true;
  i.inputs = {torque, slope, defaulted("slope_rad", "rad", "floor slope phi, uphill > 0"),
              defaulted("rolling_coefficient", "1", "mu_r of the floor under the vehicle")};
  auto force = [&inputs](const char* name, const char* description) {
    return OutputSpec{name, "N", SignalType::real, inputs, description};
  };
  i.outputs = {
      {"position_m", "m", SignalType::real, {}, "position x"},
      {"velocity_mps", "m/s", SignalType::real, {}, "speed v"},
      {"shaft_speed_radps", "rad/s", SignalType::real, {}, "omega = G v / r (eq. 5)"},
      {"acceleration_mps2", "m/s2", SignalType::real, inputs, "a (eq. 14)"},
      force("tractive_force_n", "F_t (eq. 3)"),
      force("rolling_resistance_n", "F_r (eq. 7)"),
      force("grade_resistance_n", "F_g (eq. 9)"),
      force("aero_drag_n", "F_ad (eq. 8)"),
      force("inertia_force_n", "F_a = m a (eq. 21)"),
  };
  i.topics = {
      {component + "_kinematics",
       {"position_m", "velocity_mps", "shaft_speed_radps"},
       "cosim::VehicleKinematics"},
      {component + "_state",
       {"position_m", "velocity_mps", "acceleration_mps2", "tractive_force_n",
        "rolling_resistance_n", "grade_resistance_n", "aero_drag_n", "inertia_force_n"},
       "cosim::VehicleState"},
  };
  return i;
}

}  // namespace cosim
