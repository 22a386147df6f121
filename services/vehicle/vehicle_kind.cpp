// The vehicle kind: its parameters, its ports, and the paper's wiring its participant
// reads (every motor's state and the terrain's).
#include "vehicle/vehicle_kind.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "motor/motor_kind.hpp"
#include "vehicle/vehicle_ports.hpp"

namespace cosim {
namespace {

ComponentSetup configure_vehicle(const Parameters& p, const KindContext& context) {
  VehicleConfig v;
  static_cast<ParticipantConfig&>(v) = context.component;
  v.period_ns = context.component.period_ns;
  v.drivetrain = read_drivetrain(context.scenario_section("drivetrain", kDrivetrainKeys));
  v.mass_kg = p.number("mass_kg", v.mass_kg, NumberRange::positive());
  v.gravity_mps2 = p.number("gravity_mps2", v.gravity_mps2, NumberRange::positive());
  v.air_density_kgpm3 =
      p.number("air_density_kgpm3", v.air_density_kgpm3, NumberRange::non_negative());
  v.frontal_area_m2 = p.number("frontal_area_m2", v.frontal_area_m2, NumberRange::non_negative());
  v.drag_coefficient =
      p.number("drag_coefficient", v.drag_coefficient, NumberRange::non_negative());
  v.integrator = p.choice("integrator", "euler", {"euler", "rk4"}) == "rk4" ? Integrator::rk4
                                                                            : Integrator::euler;
  v.initial_position_m = p.number("initial_position_m", v.initial_position_m);
  v.initial_velocity_mps =
      p.number("initial_velocity_mps", v.initial_velocity_mps, NumberRange::non_negative());
  ComponentSetup setup;
  setup.interface = vehicle_interface(context.component.component);
  setup.parameters_json =
      nlohmann::json{{"mass_kg", v.mass_kg},
                     {"gravity_mps2", v.gravity_mps2},
                     {"air_density_kgpm3", v.air_density_kgpm3},
                     {"frontal_area_m2", v.frontal_area_m2},
                     {"drag_coefficient", v.drag_coefficient},
                     {"integrator", v.integrator == Integrator::rk4 ? "rk4" : "euler"},
                     {"initial_position_m", v.initial_position_m},
                     {"initial_velocity_mps", v.initial_velocity_mps},
                     {"gear_ratio", v.drivetrain.gear_ratio},
                     {"efficiency", v.drivetrain.efficiency},
                     {"wheel_radius_m", v.drivetrain.wheel_radius_m}}
          .dump();
  setup.config = v;
  return setup;
}

}  // namespace

ComponentKind vehicle_kind() {
  ComponentKind kind;
  kind.name = "vehicle";
  kind.description = "longitudinal vehicle dynamics: tractive force, rolling, grade and drag";
  kind.parameter_keys = {
      "mass_kg",          "gravity_mps2", "air_density_kgpm3",  "frontal_area_m2",
      "drag_coefficient", "integrator",   "initial_position_m", "initial_velocity_mps"};
  kind.default_period_ns = VehicleConfig().period_ns;
  kind.scenario_sections = {"drivetrain"};
  kind.configure = configure_vehicle;
  kind.service = "vehicle";
  kind.singleton = true;
  kind.needs = {"motor", "terrain"};
  // Every motor's torque line (topic <motor>_state), the floor under it (terrain_state).
  kind.fixed_inputs = [](const SystemStructure& system, const std::string&) {
    std::vector<FixedInput> in;
    for (const ComponentDecl& c : system.components) {
      if (c.kind != "motor") continue;
      in.push_back({c.name + ".shaft_torque_nm", "shaft_torque_nm"});
      in.push_back(
          {c.name + ".torque_speed_slope_nm_per_radps", "torque_speed_slope_nm_per_radps"});
    }
    in.push_back({"terrain.slope_rad", "slope_rad"});
    in.push_back({"terrain.rolling_coefficient", "rolling_coefficient"});
    return in;
  };
  return kind;
}

const VehicleConfig& vehicle_of(const Scenario& scenario) {
  for (const ComponentConfig& c : scenario.components)
    if (c.kind == "vehicle") return std::any_cast<const VehicleConfig&>(c.setup->config);
  throw std::logic_error("scenario " + scenario.file + " has no vehicle");
}

VehicleConfig vehicle_config(const Scenario& scenario, std::size_t i) {
  VehicleConfig v = vehicle_of(scenario);
  if (i >= scenario.vehicle_overrides.size()) return v;
  const VehicleOverride& o = scenario.vehicle_overrides[i];
  if (o.mass_kg) v.mass_kg = *o.mass_kg;
  if (o.initial_position_m) v.initial_position_m = *o.initial_position_m;
  if (o.initial_velocity_mps) v.initial_velocity_mps = *o.initial_velocity_mps;
  return v;
}

}  // namespace cosim
