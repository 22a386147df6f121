#pragma once
// The position_sensor component kind (docs/components.md), the paper's camera: input
// position_m; outputs measured_position_m, estimated_speed_mps on `<component>_state`.
#include "cosim/components.hpp"

namespace cosim {

ComponentKind position_sensor_kind();

}  // namespace cosim
