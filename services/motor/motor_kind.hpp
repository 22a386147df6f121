#pragma once
// The motor kind (PMDC motor, paper eq. 4 and its armature circuit): its registration,
// its parameters as the scenario gives them, and its configuration as its participant
// (cosim-motor) and the vehicle read it.
#include <string>
#include <vector>

#include "cosim/components.hpp"
#include "cosim/scenario.hpp"
#include "motor/motor_config.hpp"

namespace cosim {

ComponentKind motor_kind();

/// `drivetrain:` (gear_ratio, efficiency, wheel_radius_m), shared by the motor and the
/// vehicle.
extern const std::vector<std::string> kDrivetrainKeys;
DrivetrainConfig read_drivetrain(const Parameters& section);

/// The motor configuration of a component of kind `motor`.
const MotorConfig& motor_config(const ComponentConfig& component);
/// Every motor of the scenario, in the structure's order (the first is the role form's).
std::vector<const MotorConfig*> motors(const Scenario& scenario);
/// The first motor (the role form's only one).
const MotorConfig& first_motor(const Scenario& scenario);
/// The motor named `component` in the structure, or nullptr.
const MotorConfig* motor_named(const Scenario& scenario, const std::string& component);

}  // namespace cosim
