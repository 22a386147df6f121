#pragma once
// The battery component kind (docs/components.md): input current_a; outputs
// terminal_voltage_v, soc, current_a, open_circuit_voltage_v, rc_voltage_v, empty, full on
// `<component>_state`.
#include "cosim/components.hpp"

namespace cosim {

ComponentKind battery_kind();

}  // namespace cosim
