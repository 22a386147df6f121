// The motor kind: its parameters (the torque-speed line in the wheel or the shaft form, or
// the armature circuit), its ports, and the paper's wiring its participant reads.
#include "motor/motor_kind.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "motor/motor_ports.hpp"
#include "vehicle/vehicle_ports.hpp"

namespace cosim {
namespace {

const std::vector<std::string> kWheelForm{"max_tractive_force_n", "wheel_torque_slope_nm_per_mps"};
const std::vector<std::string> kShaftForm{"stall_torque_nm", "torque_slope_nm_per_radps"};
const std::vector<std::string> kElectricalKeys{
    "armature_resistance_ohm", "torque_constant_nm_per_a", "back_emf_constant_v_per_radps"};
constexpr double kDefaultInductanceH = 0.005;

std::vector<std::string> concat(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> out;
  for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

/// The torque-speed line T = T_stall - K * omega, in the wheel or the shaft form.
/// Returns the key of the slope, for errors about it.
std::string read_line(const Parameters& p, const DrivetrainConfig& d, MotorConfig& m) {
  const std::vector<std::string> given = p.present(concat({kWheelForm, kShaftForm}));
  if (given.empty())
    p.fail("", "missing the torque-speed line: give " + join(kWheelForm) + " (wheel form) or " +
                   join(kShaftForm) + " (shaft form)");
  // The form of the first line key in the file is the one meant; keys of the other are extra.
  const bool is_wheel =
      std::find(kWheelForm.begin(), kWheelForm.end(), given[0]) != kWheelForm.end();
  const std::vector<std::string>& form = is_wheel ? kWheelForm : kShaftForm;
  p.forbid(is_wheel ? kShaftForm : kWheelForm,
           "cannot be mixed with " + ticked(p.path(given[0])) + ": give either the wheel form (" +
               join(kWheelForm) + ") or the shaft form (" + join(kShaftForm) + ")");
  p.require_all(form);
  const double stall = p.required_number(form[0], NumberRange::positive());
  const double slope = p.required_number(form[1], NumberRange::non_negative());
  const double reduction = d.efficiency * d.gear_ratio;  // eta * G
  m.stall_torque_nm = is_wheel ? stall * d.wheel_radius_m / reduction : stall;
  m.torque_slope_nm_per_radps =
      is_wheel ? slope * d.wheel_radius_m / (reduction * d.gear_ratio) : slope;
  return form[1];
}

/// Dynamic model: R, k_t, k_e either given (the line is then derived) or derived from the line.
void read_electrical(const Parameters& p, const DrivetrainConfig& d, MotorConfig& m) {
  const double v = m.rated_voltage_v;
  m.armature_inductance_h =
      p.number("armature_inductance_h", kDefaultInductanceH, NumberRange::positive());
  if (p.present(kElectricalKeys).empty()) {
    const std::string slope_key = read_line(p, d, m);
    if (!(m.torque_slope_nm_per_radps > 0.0))
      p.fail(slope_key,
             "must be > 0 for the dynamic model (k_t = k_e = K*V/T_stall is derived from it)");
    m.torque_constant_nm_per_a = m.torque_slope_nm_per_radps * v / m.stall_torque_nm;
    m.back_emf_constant_v_per_radps = m.torque_constant_nm_per_a;
    m.armature_resistance_ohm = m.torque_constant_nm_per_a * v / m.stall_torque_nm;
    return;
  }
  p.require_all(kElectricalKeys);
  p.forbid(concat({kWheelForm, kShaftForm}),
           "not allowed when " + join(kElectricalKeys) +
               " are given (the torque-speed line is derived from them)");
  m.armature_resistance_ohm = p.required_number("armature_resistance_ohm", NumberRange::positive());
  m.torque_constant_nm_per_a =
      p.required_number("torque_constant_nm_per_a", NumberRange::positive());
  m.back_emf_constant_v_per_radps =
      p.required_number("back_emf_constant_v_per_radps", NumberRange::positive());
  m.stall_torque_nm = m.torque_constant_nm_per_a * v / m.armature_resistance_ohm;
  m.torque_slope_nm_per_radps =
      m.torque_constant_nm_per_a * m.back_emf_constant_v_per_radps / m.armature_resistance_ohm;
}

std::string resolved_json(const MotorConfig& m) {
  nlohmann::json j{{"model", m.model == MotorModelKind::dynamic ? "dynamic" : "quasi_static"},
                   {"rated_voltage_v", m.rated_voltage_v}};
  if (m.model_given) {
    j["stall_torque_nm"] = m.stall_torque_nm;
    j["torque_slope_nm_per_radps"] = m.torque_slope_nm_per_radps;
    if (m.model == MotorModelKind::dynamic) {
      j["armature_resistance_ohm"] = m.armature_resistance_ohm;
      j["armature_inductance_h"] = m.armature_inductance_h;
      j["torque_constant_nm_per_a"] = m.torque_constant_nm_per_a;
      j["back_emf_constant_v_per_radps"] = m.back_emf_constant_v_per_radps;
    }
  }
  return j.dump();
}

ComponentSetup configure_motor(const Parameters& p, const KindContext& context) {
  const DrivetrainConfig d =
      read_drivetrain(context.scenario_section("drivetrain", kDrivetrainKeys));
  MotorConfig m;
  static_cast<ParticipantConfig&>(m) = context.component;
  m.component = context.component.component;
  m.period_ns = context.component.period_ns;
  m.rated_voltage_v = context.drive.supply_voltage_v;
  const std::string model = p.choice("model", "quasi_static", {"quasi_static", "dynamic"});
  m.model = model == "dynamic" ? MotorModelKind::dynamic : MotorModelKind::quasi_static;
  // Someone else's model (or a recording) answers for the torque line; its keys are read
  // when given all the same (cosim-motor may be that other program, started by hand).
  const bool line_given =
      !p.present(concat({kWheelForm, kShaftForm, kElectricalKeys})).empty();
  m.model_given = m.implementation == Implementation::builtin || line_given;
  if (m.model_given) {
    if (m.model == MotorModelKind::dynamic) {
      read_electrical(p, d, m);
    } else {
      p.forbid(concat({{"armature_inductance_h"}, kElectricalKeys}),
               "only used by the dynamic model (`" + p.path("model") + "` is quasi_static)");
      read_line(p, d, m);
    }
  }
  ComponentSetup setup;
  setup.interface = motor_interface(m.component, m);
  setup.parameters_json = resolved_json(m);
  setup.config = m;
  return setup;
}

/// Each motor reads the vehicle's shaft speed (topic vehicle_kinematics).
std::vector<FixedInput> motor_fixed_inputs(const SystemStructure&, const std::string&) {
  return {{"vehicle.shaft_speed_radps", "shaft_speed_radps"}};
}

/// With a connection from `<motor>.supply_current_a` the motor's interface gets that
/// output and its topic `<motor>_supply`. A replayed motor replays `<motor>_state` only.
void connect_motor(ComponentSetup& setup, const SystemStructure& system,
                   const ComponentConfig& component, const std::string& file) {
  const MotorConfig& config = std::any_cast<const MotorConfig&>(setup.config);
  const std::string& name = config.component;
  const std::vector<FixedInput> fixed = motor_fixed_inputs(system, name);
  bool supply_read = false;
  for (const Connection& k : system.connections) {
    const bool reads_supply = k.from.component == name && k.from.port == "supply_current_a";
    const bool feeds = k.to.component == name &&
                       std::none_of(fixed.begin(), fixed.end(),
                                    [&](const FixedInput& f) { return f.to == k.to.port; });
    supply_read = supply_read || reads_supply;
    if (component.implementation == Implementation::replay && (reads_supply || feeds)) {
      const PortRef& at = reads_supply ? k.from : k.to;
      fail_scenario(file, at.at.key,
                    "the motor " + ticked(name) + " replays a recording of " +
                        config.state_topic() + " only: " + ticked(at.text()) +
                        " cannot be connected (play it as builtin, external or exec)",
                    at.at.line);
    }
  }
  if (supply_read) setup.interface = motor_interface(name, config, true);
}

}  // namespace

const std::vector<std::string> kDrivetrainKeys{"gear_ratio", "efficiency", "wheel_radius_m"};

DrivetrainConfig read_drivetrain(const Parameters& s) {
  DrivetrainConfig d;
  d.gear_ratio = s.number("gear_ratio", d.gear_ratio, NumberRange::positive());
  d.efficiency = s.number("efficiency", d.efficiency, NumberRange::left_open(0.0, 1.0));
  d.wheel_radius_m = s.number("wheel_radius_m", d.wheel_radius_m, NumberRange::positive());
  return d;
}

ComponentKind motor_kind() {
  ComponentKind kind;
  kind.name = "motor";
  kind.description = "PMDC motor: quasi-static torque-speed line or dynamic armature circuit";
  kind.parameter_keys =
      concat({{"model", "armature_inductance_h"}, kWheelForm, kShaftForm, kElectricalKeys});
  kind.default_period_ns = MotorConfig().period_ns;
  kind.scenario_sections = {"drivetrain"};
  kind.configure = configure_motor;
  kind.service = "motor";
  kind.replayable = true;
  kind.needs = {"vehicle"};
  kind.max_instances = kVehicleMaxMotors;
  kind.fixed_inputs = motor_fixed_inputs;
  kind.connected = connect_motor;
  return kind;
}

const MotorConfig& motor_config(const ComponentConfig& component) {
  return std::any_cast<const MotorConfig&>(component.setup->config);
}

std::vector<const MotorConfig*> motors(const Scenario& scenario) {
  std::vector<const MotorConfig*> out;
  for (const ComponentConfig& c : scenario.components)
    if (c.kind == "motor") out.push_back(&motor_config(c));
  return out;
}

const MotorConfig& first_motor(const Scenario& scenario) {
  const std::vector<const MotorConfig*> all = motors(scenario);
  if (all.empty()) throw std::logic_error("scenario " + scenario.file + " has no motor");
  return *all.front();
}

const MotorConfig* motor_named(const Scenario& scenario, const std::string& component) {
  for (const MotorConfig* m : motors(scenario))
    if (m->component == component) return m;
  return nullptr;
}

}  // namespace cosim
