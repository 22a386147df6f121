#pragma once
// The terrain kind's ports (cosim/system.hpp). Topic `<component>_state` (type
// cosim::TerrainState).
#include <string>
#include <vector>

#include "cosim/system.hpp"

namespace cosim {

inline ComponentInterface terrain_interface(const std::string& component) {
  ComponentInterface i;
  i.inputs = {input_port("position_m", "m",
                         "the vehicle's position; segments start at positions along it")};
  i.outputs = {
      {"slope_rad", "rad", SignalType::real, {"position_m"}, "slope phi under the vehicle"},
      {"rolling_coefficient",
       "1",
       SignalType::real,
       {"position_m"},
       "mu_r of the segment under the vehicle"},
  };
  i.topics = {{component + "_state", {"slope_rad", "rolling_coefficient"}, "cosim::TerrainState"}};
  return i;
}

}  // namespace cosim
