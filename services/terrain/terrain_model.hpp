#pragma once
// Floor profile along the travelled distance: piecewise-constant slope and rolling
// coefficient. The paper's floors are one segment each.
#include "terrain/terrain_config.hpp"

namespace cosim {

struct FloorPoint {
  double slope_rad = 0.0;
  double rolling_coefficient = 0.0;
};

class FloorProfile {
 public:
  /// `config.segments` must be validated: non-empty, first at 0, strictly increasing.
  explicit FloorProfile(const TerrainConfig& config);
  /// The segment under `position_m`: the last one starting at or before it. Positions
  /// behind the start (a vehicle rolled back) get the first segment.
  FloorPoint at(double position_m) const;

 private:
  std::vector<FloorSegment> segments_;
};

}  // namespace cosim
