#pragma once
// The fmu kind: an FMI 2.0 or 3.x co-simulation FMU as a component (docs/fmi.md).
//
//   components:
//     lag:
//       kind: fmu
//       fmu: models/FirstOrderLag.fmu   # relative to the scenario file
//       period_ms: 10                   # the communication step
//       parameters: { T: 0.5 }          # variables of causality parameter, by name
//
// Its ports are the FMU's inputs and outputs (names with each character outside
// [A-Za-z0-9_] as `_`), with their units and direct feedthrough from the model
// description. Played by cosim-fmu (one process per FMU), or in the launcher's process.
#include "cosim/components.hpp"

namespace cosim {

ComponentKind fmu_kind();

}  // namespace cosim
