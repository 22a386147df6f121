#pragma once
// Configuration of the terrain service (scenario key `terrain:`).
#include <string>
#include <vector>

#include "cosim/participant_config.hpp"
#include "cosim/sim_time.hpp"

namespace cosim {

/// One stretch of floor, from start_m (along the travelled distance) to the next segment.
struct FloorSegment {
  double start_m = 0.0;
  double slope_rad = 0.0;  ///< given in the file as slope_deg or slope_rad
  double rolling_coefficient = 0.136;
};

struct TerrainConfig : ParticipantConfig {
  TerrainConfig() : ParticipantConfig("terrain") {}
  SimTimeNs period_ns = 200'000'000;
  std::vector<FloorSegment> segments{FloorSegment{}};  ///< sorted, first starts at 0
};

}  // namespace cosim
