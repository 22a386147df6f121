// The one registration of the project's builtin component kinds. A new kind lives in its
// own folder (services/<kind>/: model, ports, parameters) and adds one line here.
#include "battery/battery_kind.hpp"
#include "cosim/components.hpp"
#include "fmu/fmu_kind.hpp"
#include "motor/motor_kind.hpp"
#include "position_sensor/position_sensor_kind.hpp"
#include "speed_controller/speed_controller_kind.hpp"
#include "terrain/terrain_kind.hpp"
#include "vehicle/vehicle_kind.hpp"

namespace cosim {

void register_builtin_kinds(KindRegistry& registry) {
  // The paper's system, with participant programs of their own.
  registry.add(vehicle_kind());
  registry.add(motor_kind());
  registry.add(terrain_kind());
  registry.add(battery_kind());
  registry.add(position_sensor_kind());
  registry.add(speed_controller_kind());
  registry.add(fmu_kind());
}

}  // namespace cosim
