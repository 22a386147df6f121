#include "terrain/terrain_model.hpp"

#include <algorithm>

namespace cosim {

FloorProfile::FloorProfile(const TerrainConfig& config) : segments_(config.segments) {}

FloorPoint FloorProfile::at(double position_m) const {
  auto after = std::upper_bound(
      segments_.begin(), segments_.end(), position_m,
      [](double position, const FloorSegment& segment) { return position < segment.start_m; });
  const FloorSegment& segment = after == segments_.begin() ? segments_.front() : *(after - 1);
  return FloorPoint{segment.slope_rad, segment.rolling_coefficient};
}

}  // namespace cosim
