#pragma once
// The terrain kind (the floor: slope and rolling coefficient by position): its
// registration, and its configuration as its participant (cosim-terrain) reads it.
#include "cosim/components.hpp"
#include "cosim/scenario.hpp"
#include "terrain/terrain_config.hpp"

namespace cosim {

ComponentKind terrain_kind();

/// The scenario's floor (the component `terrain`).
const TerrainConfig& terrain_of(const Scenario& scenario);

}  // namespace cosim
