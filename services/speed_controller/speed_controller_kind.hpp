#pragma once
// The speed_controller component kind (docs/components.md): input measured_speed_mps;
// outputs duty, target_speed_mps, error_mps, integral on `<component>_state`.
#include "cosim/components.hpp"

namespace cosim {

ComponentKind speed_controller_kind();

}  // namespace cosim
