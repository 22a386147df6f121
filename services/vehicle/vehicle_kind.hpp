#pragma once
// The vehicle kind (longitudinal dynamics, paper eq. 7-23): its registration, and its
// configuration as its participant (cosim-vehicle) and the results read it.
#include <cstddef>

#include "cosim/components.hpp"
#include "cosim/scenario.hpp"
#include "vehicle/vehicle_config.hpp"

namespace cosim {

ComponentKind vehicle_kind();

/// The scenario's vehicle (the component `vehicle`), shared by every vehicle of a fleet.
const VehicleConfig& vehicle_of(const Scenario& scenario);
/// Vehicle number `i` of the fleet: the shared one with its `vehicles:` overrides.
VehicleConfig vehicle_config(const Scenario& scenario, std::size_t i);

}  // namespace cosim
