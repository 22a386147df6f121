// The exported FMUs (services/fmu/export: motor.fmu, vehicle.fmu, terrain.fmu,
// battery.fmu) against the builtin components, bit for bit: each FMU's binary loaded with
// dlopen from its staging tree and driven through FMI 2.0 as the importer drives it (at
// t_n: set the inputs of step n, get the outputs, then fmi2DoStep(t_n, h)). The paper's
// three floors, with the parameters their scenarios give, against the builtin
// participants' own samples; the battery against BatteryModel. Also: the model
// descriptions (well formed, the kinds' ports, units and feedthrough, a stable GUID), the
// archives, the function set, errors and per-instance state.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "battery/battery_model.hpp"
#include "fmu/fmi_api.h"
#include "motor/motor_model.hpp"
#include "motor/motor_ports.hpp"
#include "terrain/terrain_ports.hpp"
#include "test_helpers.hpp"
#include "vehicle/vehicle_ports.hpp"

namespace cosim {
namespace {

using test::CoSimulation;
using test::source_path;

// ---------------------------------------------------------------------------------------
// An FMU: its files, its model description as read here, its binary loaded.

/// Every function of the FMI 2.0 co-simulation interface (X-macro).
#define COSIM_FMI2_FUNCTIONS(X)   \
  X(fmi2GetTypesPlatform)         \
  X(fmi2GetVersion)               \
  X(fmi2SetDebugLogging)          \
  X(fmi2Instantiate)              \
  X(fmi2FreeInstance)             \
  X(fmi2SetupExperiment)          \
  X(fmi2EnterInitializationMode)  \
  X(fmi2ExitInitializationMode)   \
  X(fmi2Terminate)                \
  X(fmi2Reset)                    \
  X(fmi2GetReal)                  \
  X(fmi2GetInteger)               \
  X(fmi2GetBoolean)               \
  X(fmi2GetString)                \
  X(fmi2SetReal)                  \
  X(fmi2SetInteger)               \
  X(fmi2SetBoolean)               \
  X(fmi2SetString)                \
  X(fmi2GetFMUstate)              \
  X(fmi2SetFMUstate)              \
  X(fmi2FreeFMUstate)             \
  X(fmi2SerializedFMUstateSize)   \
  X(fmi2SerializeFMUstate)        \
  X(fmi2DeSerializeFMUstate)      \
  X(fmi2GetDirectionalDerivative) \
  X(fmi2SetRealInputDerivatives)  \
  X(fmi2GetRealOutputDerivatives) \
  X(fmi2DoStep)                   \
  X(fmi2CancelStep)               \
  X(fmi2GetStatus)                \
  X(fmi2GetRealStatus)            \
  X(fmi2GetIntegerStatus)         \
  X(fmi2GetBooleanStatus)         \
  X(fmi2GetStringStatus)

struct Fmi2Api {
#define COSIM_DECLARE(name) name##_t* name = nullptr;
  COSIM_FMI2_FUNCTIONS(COSIM_DECLARE)
#undef COSIM_DECLARE
};

struct XmlVariable {
  std::string name;
  unsigned value_reference = 0;
  std::string causality, variability, initial, type, start, unit, min, max, description;
};

struct Description {
  std::string xml;
  std::string fmi_version, model_identifier, guid;
  std::vector<XmlVariable> variables;  // in ModelVariables order
  /// ModelStructure: (1-based index, dependencies as written) of Outputs, InitialUnknowns.
  std::vector<std::pair<int, std::string>> outputs, initial_unknowns;
  std::vector<std::string> units;  // UnitDefinitions

  const XmlVariable* find(const std::string& name) const {
    for (const XmlVariable& v : variables)
      if (v.name == name) return &v;
    return nullptr;
  }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string attribute(const tinyxml2::XMLElement* e, const char* name) {
  const char* value = e->Attribute(name);
  return value != nullptr ? value : "";
}

/// Parses a model description; `error` says why it could not.
Description parse_description(const std::string& xml, std::string& error) {
  Description d;
  d.xml = xml;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    error = doc.ErrorStr();
    return d;
  }
  const tinyxml2::XMLElement* root = doc.FirstChildElement("fmiModelDescription");
  if (root == nullptr) {
    error = "no fmiModelDescription";
    return d;
  }
  d.fmi_version = attribute(root, "fmiVersion");
  d.guid = attribute(root, "guid");
  if (const auto* cs = root->FirstChildElement("CoSimulation"))
    d.model_identifier = attribute(cs, "modelIdentifier");
  if (const auto* units = root->FirstChildElement("UnitDefinitions"))
    for (const auto* u = units->FirstChildElement("Unit"); u; u = u->NextSiblingElement("Unit"))
      d.units.push_back(attribute(u, "name"));
  if (const auto* vars = root->FirstChildElement("ModelVariables")) {
    for (const auto* e = vars->FirstChildElement("ScalarVariable"); e;
         e = e->NextSiblingElement("ScalarVariable")) {
      XmlVariable v;
      v.name = attribute(e, "name");
      v.value_reference = static_cast<unsigned>(std::stoul(attribute(e, "valueReference")));
      v.causality = attribute(e, "causality");
      v.variability = attribute(e, "variability");
      v.initial = attribute(e, "initial");
      v.description = attribute(e, "description");
      const tinyxml2::XMLElement* typed = e->FirstChildElement();
      if (typed != nullptr) {
        v.type = typed->Name();
        v.start = attribute(typed, "start");
        v.unit = attribute(typed, "unit");
        v.min = attribute(typed, "min");
        v.max = attribute(typed, "max");
      }
      d.variables.push_back(v);
    }
  }
  if (const auto* structure = root->FirstChildElement("ModelStructure")) {
    auto read = [](const tinyxml2::XMLElement* list,
                   std::vector<std::pair<int, std::string>>& out) {
      for (const auto* u = list ? list->FirstChildElement("Unknown") : nullptr; u;
           u = u->NextSiblingElement("Unknown"))
        out.emplace_back(u->IntAttribute("index"), u->Attribute("dependencies") != nullptr
                                                       ? attribute(u, "dependencies")
                                                       : "(absent)");
    };
    read(structure->FirstChildElement("Outputs"), d.outputs);
    read(structure->FirstChildElement("InitialUnknowns"), d.initial_unknowns);
  }
  return d;
}

class Fmu {
 public:
  Fmu(const char* kind_name, const char* binary_path, const char* description_file,
      const char* archive_path)
      : kind(kind_name),
        binary(binary_path),
        description_path(description_file),
        archive(archive_path) {
    description = parse_description(read_text(description_path), description_error);
    handle_ = dlopen(this->binary.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_ == nullptr) {
      load_error = dlerror();
      return;
    }
#define COSIM_LOAD(name)                                         \
  api.name = reinterpret_cast<name##_t*>(dlsym(handle_, #name)); \
  if (api.name == nullptr) load_error += std::string(" missing ") + #name;
    COSIM_FMI2_FUNCTIONS(COSIM_LOAD)
#undef COSIM_LOAD
  }
  ~Fmu() {
    if (handle_ != nullptr) dlclose(handle_);
  }
  Fmu(const Fmu&) = delete;
  Fmu& operator=(const Fmu&) = delete;

  /// The model identifier: cosim_<kind>.
  std::string identifier() const { return "cosim_" + kind; }

  std::string kind, binary, description_path, archive;
  Description description;
  std::string description_error, load_error;
  Fmi2Api api;

 private:
  void* handle_ = nullptr;
};

/// The FMU of `kind`, loaded once for the whole test program.
const Fmu& fmu(const std::string& kind) {
  static const std::map<std::string, std::unique_ptr<Fmu>> all = [] {
    std::map<std::string, std::unique_ptr<Fmu>> m;
    m["motor"] = std::make_unique<Fmu>("motor", COSIM_FMU_MOTOR_BINARY, COSIM_FMU_MOTOR_DESCRIPTION,
                                       COSIM_FMU_MOTOR_ARCHIVE);
    m["vehicle"] = std::make_unique<Fmu>("vehicle", COSIM_FMU_VEHICLE_BINARY,
                                         COSIM_FMU_VEHICLE_DESCRIPTION, COSIM_FMU_VEHICLE_ARCHIVE);
    m["terrain"] = std::make_unique<Fmu>("terrain", COSIM_FMU_TERRAIN_BINARY,
                                         COSIM_FMU_TERRAIN_DESCRIPTION, COSIM_FMU_TERRAIN_ARCHIVE);
    m["battery"] = std::make_unique<Fmu>("battery", COSIM_FMU_BATTERY_BINARY,
                                         COSIM_FMU_BATTERY_DESCRIPTION, COSIM_FMU_BATTERY_ARCHIVE);
    return m;
  }();
  return *all.at(kind);
}

const std::vector<std::string> kKinds{"motor", "vehicle", "terrain", "battery"};

// ---------------------------------------------------------------------------------------
// One instance, driven as the importer drives it; its log messages kept.

struct LogMessage {
  fmi2Status status;
  std::string category, text;
};

void keep_message(fmi2ComponentEnvironment environment, fmi2String /*instance*/, fmi2Status status,
                  fmi2String category, fmi2String message, ...) {
  char text[2048];
  va_list args;
  va_start(args, message);
  std::vsnprintf(text, sizeof text, message, args);
  va_end(args);
  static_cast<std::vector<LogMessage>*>(environment)
      ->push_back({status, category != nullptr ? category : "", text});
}

class Slave {
 public:
  /// Instantiates `fmu` for co-simulation with its model description's GUID (or `guid`).
  explicit Slave(const Fmu& fmu, const std::string& name = "instance", const char* guid = nullptr,
                 fmi2Type type = fmi2CoSimulation)
      : fmu_(fmu), api_(fmu.api), callbacks_{keep_message, nullptr, nullptr, nullptr, &messages} {
    component_ = api_.fmi2Instantiate(name.c_str(), type,
                                      guid != nullptr ? guid : fmu.description.guid.c_str(), "",
                                      &callbacks_, fmi2False, fmi2False);
  }
  ~Slave() {
    if (component_ != nullptr) api_.fmi2FreeInstance(component_);
  }
  Slave(const Slave&) = delete;
  Slave& operator=(const Slave&) = delete;

  fmi2Component component() const { return component_; }
  const Fmi2Api& api() const { return api_; }

  const XmlVariable& variable(const std::string& name) const {
    const XmlVariable* v = fmu_.description.find(name);
    if (v == nullptr) throw std::logic_error(fmu_.kind + " has no variable " + name);
    return *v;
  }
  fmi2ValueReference vr(const std::string& name) const { return variable(name).value_reference; }

  /// Sets a variable of any type from a double (Integer and Boolean exact in it).
  fmi2Status set(const std::string& name, double value) {
    const XmlVariable& v = variable(name);
    const fmi2ValueReference r = v.value_reference;
    if (v.type == "Integer") {
      const fmi2Integer i = static_cast<fmi2Integer>(value);
      return api_.fmi2SetInteger(component_, &r, 1, &i);
    }
    if (v.type == "Boolean") {
      const fmi2Boolean b = value != 0.0 ? fmi2True : fmi2False;
      return api_.fmi2SetBoolean(component_, &r, 1, &b);
    }
    return api_.fmi2SetReal(component_, &r, 1, &value);
  }
  /// Sets Real variables in one call.
  void set_reals(const std::vector<std::string>& names, const std::vector<double>& values) {
    std::vector<fmi2ValueReference> refs;
    for (const std::string& n : names) refs.push_back(vr(n));
    EXPECT_EQ(api_.fmi2SetReal(component_, refs.data(), refs.size(), values.data()), fmi2OK)
        << log();
  }
  double get(const std::string& name) const {
    const XmlVariable& v = variable(name);
    const fmi2ValueReference r = v.value_reference;
    if (v.type == "Integer") {
      fmi2Integer i = 0;
      EXPECT_EQ(api_.fmi2GetInteger(component_, &r, 1, &i), fmi2OK) << log();
      return i;
    }
    if (v.type == "Boolean") {
      fmi2Boolean b = fmi2False;
      EXPECT_EQ(api_.fmi2GetBoolean(component_, &r, 1, &b), fmi2OK) << log();
      return b != fmi2False ? 1.0 : 0.0;
    }
    double x = std::nan("");
    EXPECT_EQ(api_.fmi2GetReal(component_, &r, 1, &x), fmi2OK) << log();
    return x;
  }
  /// Gets Real variables in one call.
  std::vector<double> get_reals(const std::vector<std::string>& names) const {
    std::vector<fmi2ValueReference> refs;
    for (const std::string& n : names) refs.push_back(vr(n));
    std::vector<double> values(names.size(), std::nan(""));
    EXPECT_EQ(api_.fmi2GetReal(component_, refs.data(), refs.size(), values.data()), fmi2OK)
        << log();
    return values;
  }
  /// fmi2SetupExperiment at 0, the parameters, initialization mode in and out.
  fmi2Status initialize(const std::map<std::string, double>& parameters) {
    if (api_.fmi2SetupExperiment(component_, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK)
      return fmi2Error;
    for (const auto& [name, value] : parameters)
      if (set(name, value) != fmi2OK) return fmi2Error;
    if (api_.fmi2EnterInitializationMode(component_) != fmi2OK) return fmi2Error;
    return api_.fmi2ExitInitializationMode(component_);
  }
  fmi2Status step(double t, double h) { return api_.fmi2DoStep(component_, t, h, fmi2True); }

  std::string log() const {
    std::string text;
    for (const LogMessage& m : messages) text += "\n  [" + m.category + "] " + m.text;
    return text;
  }
  bool logged(const std::string& part) const {
    for (const LogMessage& m : messages)
      if (m.text.find(part) != std::string::npos) return true;
    return false;
  }

  std::vector<LogMessage> messages;

 private:
  const Fmu& fmu_;
  const Fmi2Api& api_;
  const fmi2CallbackFunctions callbacks_;
  fmi2Component component_ = nullptr;
};

// ---------------------------------------------------------------------------------------
// Bit for bit.

std::uint64_t bits(double x) {
  std::uint64_t b = 0;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

/// The same double, sign of zero included (EXPECT_EQ on the bits, both values shown).
void expect_same(double builtin, double exported, const std::string& what) {
  EXPECT_EQ(bits(builtin), bits(exported))
      << what << ": builtin " << std::setprecision(17) << builtin << ", FMU " << exported;
}

// ---------------------------------------------------------------------------------------
// The parameters a scenario file gives a component, as the FMU names them: the component's
// numeric `parameters:`, the `drivetrain:` (motor and vehicle) and the `drive:` (motor),
// the terrain's `segments:` one by one.

double scalar(const YAML::Node& node) { return node.as<double>(); }

std::map<std::string, double> parameters_of(const YAML::Node& file, const std::string& component) {
  std::map<std::string, double> out;
  const YAML::Node params = file["components"][component]["parameters"];
  const std::string kind = file["components"][component]["kind"].as<std::string>();
  if (kind == "terrain") {
    const YAML::Node segments = params["segments"];
    out["segment_count"] = static_cast<double>(segments.size());
    for (std::size_t i = 0; i < segments.size(); ++i)
      for (const auto& entry : segments[i])
        out["segment_" + std::to_string(i + 1) + "_" + entry.first.as<std::string>()] =
            scalar(entry.second);
    return out;
  }
  for (const auto& entry : params) {
    const std::string key = entry.first.as<std::string>();
    if (key == "model") {
      EXPECT_EQ(entry.second.as<std::string>(), "quasi_static");  // the exported motor's
    } else if (key == "integrator") {
      out[key] = entry.second.as<std::string>() == "rk4" ? 1.0 : 0.0;
    } else {
      out[key] = scalar(entry.second);
    }
  }
  for (const auto& entry : file["drivetrain"])
    out[entry.first.as<std::string>()] = scalar(entry.second);
  if (kind == "motor")
    for (const auto& entry : file["drive"])
      out["drive_" + entry.first.as<std::string>()] = scalar(entry.second);
  return out;
}

// ---------------------------------------------------------------------------------------
// The paper's floors: motor, vehicle and terrain FMUs against the builtin participants.

class PaperFloor : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperFloor, MotorVehicleAndTerrainFmusGiveTheBuiltinTablesBitForBit) {
  const std::string file = "configs/paper/" + GetParam() + ".yaml";
  const Scenario scenario = load_scenario(source_path(file));
  ASSERT_EQ(scenario.vehicle_ids.size(), 1u);
  const SimTimeNs period = scenario.period_of("vehicle");
  ASSERT_EQ(scenario.period_of("motor"), period);
  ASSERT_EQ(scenario.period_of("terrain"), period);

  // The builtin participants, wired in memory as in a run: their samples are the rows of
  // vehicle_kinematics, vehicle_state, motor_state and terrain_state.
  CoSimulation builtin(scenario);
  builtin.run({CoSimulation::kVehicle, CoSimulation::kMotor, CoSimulation::kTerrain});
  const std::size_t rows = builtin.vehicle_state.written.size();
  ASSERT_GT(rows, 0u);
  // As many as each table of the floor's recording (tests/integration/baseline_test.cpp).
  const std::map<std::string, std::size_t> recorded_rows{
      {"flat", 55}, {"upslope", 53}, {"downslope", 61}};
  EXPECT_EQ(rows, recorded_rows.at(GetParam()));
  ASSERT_EQ(builtin.kinematics.written.size(), rows);
  ASSERT_EQ(builtin.motor_state.written.size(), rows);
  ASSERT_EQ(builtin.terrain_state.written.size(), rows);

  // The FMUs, with the parameters the scenario gives the builtin components.
  const YAML::Node yaml = YAML::LoadFile(source_path(file));
  Slave vehicle(fmu("vehicle"), "vehicle"), motor(fmu("motor"), "motor"),
      terrain(fmu("terrain"), "terrain");
  ASSERT_EQ(vehicle.initialize(parameters_of(yaml, "vehicle")), fmi2OK) << vehicle.log();
  ASSERT_EQ(motor.initialize(parameters_of(yaml, "motor")), fmi2OK) << motor.log();
  ASSERT_EQ(terrain.initialize(parameters_of(yaml, "terrain")), fmi2OK) << terrain.log();

  const double h = to_seconds(period);
  const SimTimeNs cutoff_ns = scenario.drive.cutoff_ns;
  std::size_t first_at_rest = rows;  // the first row at which the builtin vehicle would end
  for (std::size_t n = 0; n < rows; ++n) {
    SCOPED_TRACE(GetParam() + ", step " + std::to_string(n));
    const SimTimeNs time_ns = static_cast<SimTimeNs>(n) * period;
    // The vehicle's state at t_n (no feedthrough: read before its inputs of step n are set),
    // the motor's and the terrain's outputs of step n from it, then the vehicle's forces.
    const std::vector<double> k =
        vehicle.get_reals({"position_m", "velocity_mps", "shaft_speed_radps"});
    motor.set_reals({"shaft_speed_radps_in"}, {k[2]});
    terrain.set_reals({"position_m"}, {k[0]});
    const std::vector<double> m =
        motor.get_reals({"shaft_torque_nm", "shaft_speed_radps", "current_a", "voltage_v",
                         "torque_speed_slope_nm_per_radps"});
    const std::vector<double> f = terrain.get_reals({"slope_rad", "rolling_coefficient"});
    vehicle.set_reals(
        {"shaft_torque_nm", "torque_speed_slope_nm_per_radps", "slope_rad", "rolling_coefficient"},
        {m[0], m[4], f[0], f[1]});
    const std::vector<double> s = vehicle.get_reals(
        {"position_m", "velocity_mps", "acceleration_mps2", "tractive_force_n",
         "rolling_resistance_n", "grade_resistance_n", "aero_drag_n", "inertia_force_n"});

    const VehicleKinematics& bk = builtin.kinematics.written[n];
    ASSERT_EQ(bk.sim_time_ns(), static_cast<std::uint64_t>(time_ns));
    expect_same(bk.position_m(), k[0], "vehicle_kinematics.position_m");
    expect_same(bk.velocity_mps(), k[1], "vehicle_kinematics.velocity_mps");
    expect_same(bk.shaft_speed_radps(), k[2], "vehicle_kinematics.shaft_speed_radps");
    const MotorState& bm = builtin.motor_state.written[n];
    ASSERT_EQ(bm.sim_time_ns(), static_cast<std::uint64_t>(time_ns));
    expect_same(bm.shaft_torque_nm(), m[0], "motor_state.shaft_torque_nm");
    expect_same(bm.shaft_speed_radps(), m[1], "motor_state.shaft_speed_radps");
    expect_same(bm.current_a(), m[2], "motor_state.current_a");
    expect_same(bm.voltage_v(), m[3], "motor_state.voltage_v");
    expect_same(bm.torque_speed_slope_nm_per_radps(), m[4],
                "motor_state.torque_speed_slope_nm_per_radps");
    const TerrainState& bt = builtin.terrain_state.written[n];
    ASSERT_EQ(bt.sim_time_ns(), static_cast<std::uint64_t>(time_ns));
    expect_same(bt.slope_rad(), f[0], "terrain_state.slope_rad");
    expect_same(bt.rolling_coefficient(), f[1], "terrain_state.rolling_coefficient");
    const VehicleState& bs = builtin.vehicle_state.written[n];
    ASSERT_EQ(bs.sim_time_ns(), static_cast<std::uint64_t>(time_ns));
    expect_same(bs.position_m(), s[0], "vehicle_state.position_m");
    expect_same(bs.velocity_mps(), s[1], "vehicle_state.velocity_mps");
    expect_same(bs.acceleration_mps2(), s[2], "vehicle_state.acceleration_mps2");
    expect_same(bs.tractive_force_n(), s[3], "vehicle_state.tractive_force_n");
    expect_same(bs.rolling_resistance_n(), s[4], "vehicle_state.rolling_resistance_n");
    expect_same(bs.grade_resistance_n(), s[5], "vehicle_state.grade_resistance_n");
    expect_same(bs.aero_drag_n(), s[6], "vehicle_state.aero_drag_n");
    expect_same(bs.inertia_force_n(), s[7], "vehicle_state.inertia_force_n");
    // vehicle_state holds the state at t_n too (before the step): the same as kinematics.
    expect_same(k[0], s[0], "position_m of the two vehicle rows");
    if (HasFailure()) break;  // one step's differences say enough

    if (first_at_rest == rows && time_ns >= cutoff_ns && s[1] == 0.0 && s[2] == 0.0)
      first_at_rest = n;
    // Every input as set for step n, then the step to t_n + h.
    const double t = to_seconds(time_ns);
    ASSERT_EQ(vehicle.step(t, h), fmi2OK) << vehicle.log();
    ASSERT_EQ(motor.step(t, h), fmi2OK) << motor.log();
    ASSERT_EQ(terrain.step(t, h), fmi2OK) << terrain.log();
  }
  // A run of the FMUs ends where the builtin one does: its last row is the first at rest
  // after the cut-off (stop_when_at_rest).
  if (!HasFailure()) {
    EXPECT_EQ(first_at_rest, rows - 1);
  }
}

std::string floor_name(const ::testing::TestParamInfo<std::string>& floor) { return floor.param; }

INSTANTIATE_TEST_SUITE_P(Floors, PaperFloor, ::testing::Values("flat", "upslope", "downslope"),
                         floor_name);

// ---------------------------------------------------------------------------------------
// The motor's other forms against QuasiStaticMotor.

TEST(MotorFmu, ShaftFormAndConnectedSupplyAreTheBuiltinMotorsBitForBit) {
  const Scenario scenario = test::paper_scenario("flat");
  const MotorConfig& config = first_motor(scenario);  // the shaft line the kind derived
  const QuasiStaticMotor builtin(config);
  Slave motor(fmu("motor"));
  ASSERT_EQ(motor.initialize({{"stall_torque_nm", config.stall_torque_nm},
                              {"torque_slope_nm_per_radps", config.torque_slope_nm_per_radps},
                              {"supply_voltage_connected", 1.0}}),
            fmi2OK)
      << motor.log();
  int compared = 0;
  for (double speed : {0.0, 17.5, 383.75, 700.0})
    for (double voltage : {6.0, 4.5, 0.0})
      for (double duty : {1.0, 0.35, 0.0}) {
        motor.set_reals({"shaft_speed_radps_in", "supply_voltage_v", "duty"},
                        {speed, voltage, duty});
        const MotorOutputs o = builtin.evaluate({speed, voltage, duty, false});
        const std::string at = "omega " + std::to_string(speed) + ", V " + std::to_string(voltage) +
                               ", d " + std::to_string(duty);
        expect_same(o.shaft_torque_nm, motor.get("shaft_torque_nm"), at + ": torque");
        expect_same(o.current_a, motor.get("current_a"), at + ": current");
        expect_same(o.voltage_v, motor.get("voltage_v"), at + ": voltage");
        expect_same(o.torque_speed_slope_nm_per_radps, motor.get("torque_speed_slope_nm_per_radps"),
                    at + ": slope");
        expect_same(o.supply_current_a, motor.get("supply_current_a"), at + ": supply current");
        ++compared;
      }
  EXPECT_EQ(compared, 36);
}

TEST(MotorFmu, TheDriveScheduleSwitchesTheSupplyAtItsInstants) {
  Slave motor(fmu("motor"));
  ASSERT_EQ(motor.initialize({{"drive_power_on_s", 0.4}, {"drive_cutoff_s", 1.0}}), fmi2OK)
      << motor.log();
  const double h = 0.2;
  std::vector<double> voltages;
  for (int n = 0; n < 7; ++n) {
    motor.set_reals({"supply_voltage_v"}, {99.0});  // ignored: the schedule gives the voltage
    voltages.push_back(motor.get("voltage_v"));
    ASSERT_EQ(motor.step(to_seconds(n * 200'000'000LL), h), fmi2OK);
  }
  EXPECT_EQ(voltages, (std::vector<double>{0.0, 0.0, 6.0, 6.0, 6.0, 0.0, 0.0}));
}

// ---------------------------------------------------------------------------------------
// The battery against BatteryModel.

TEST(BatteryFmu, GivesBatteryModelsOutputsBitForBitThroughEmptyAndFull) {
  // The 2 Ah pack of configs/examples/observed_flat.yaml, made small enough to run empty
  // and then full within the run.
  BatteryConfig config;
  config.ocv_soc = {0.0, 0.2, 0.8, 1.0};
  config.ocv_voltage_v = {5.4, 5.9, 6.2, 6.5};
  config.capacity_ah = 0.01;
  config.series_resistance_ohm = 0.05;
  config.rc_resistance_ohm = 0.02;
  config.rc_capacitance_f = 500.0;
  config.initial_soc = 0.9;
  std::map<std::string, double> parameters{{"ocv_point_count", 4.0},
                                           {"capacity_ah", config.capacity_ah},
                                           {"series_resistance_ohm", config.series_resistance_ohm},
                                           {"rc_resistance_ohm", config.rc_resistance_ohm},
                                           {"rc_capacitance_f", config.rc_capacitance_f},
                                           {"initial_soc", config.initial_soc}};
  for (std::size_t i = 0; i < config.ocv_soc.size(); ++i) {
    parameters["ocv_" + std::to_string(i + 1) + "_soc"] = config.ocv_soc[i];
    parameters["ocv_" + std::to_string(i + 1) + "_voltage_v"] = config.ocv_voltage_v[i];
  }
  BatteryModel builtin(config);
  Slave pack(fmu("battery"));
  ASSERT_EQ(pack.initialize(parameters), fmi2OK) << pack.log();
  const double h = 0.2;
  const std::size_t steps = 260;
  bool was_empty = false, was_full = false;
  for (std::size_t n = 0; n < steps; ++n) {
    SCOPED_TRACE("step " + std::to_string(n));
    // Discharge with a ripple until empty, then charge until full.
    const double current = n < 110 ? 2.0 + 0.5 * std::sin(0.3 * static_cast<double>(n)) : -3.0;
    pack.set_reals({"current_a_in"}, {current});
    const std::vector<double> fmu_out =
        pack.get_reals({"terminal_voltage_v", "soc", "current_a", "open_circuit_voltage_v",
                        "rc_voltage_v", "empty", "full"});
    const BatteryOutputs o = builtin.step({current}, h);
    expect_same(o.terminal_voltage_v, fmu_out[0], "terminal_voltage_v");
    expect_same(o.soc, fmu_out[1], "soc");
    expect_same(o.current_a, fmu_out[2], "current_a");
    expect_same(o.open_circuit_voltage_v, fmu_out[3], "open_circuit_voltage_v");
    expect_same(o.rc_voltage_v, fmu_out[4], "rc_voltage_v");
    expect_same(o.empty ? 1.0 : 0.0, fmu_out[5], "empty");
    expect_same(o.full ? 1.0 : 0.0, fmu_out[6], "full");
    if (HasFailure()) break;
    was_empty = was_empty || o.empty;
    was_full = was_full || o.full;
    ASSERT_EQ(pack.step(static_cast<double>(n) * h, h), fmi2OK) << pack.log();
  }
  EXPECT_TRUE(was_empty);
  EXPECT_TRUE(was_full);
}

// ---------------------------------------------------------------------------------------
// The model descriptions and the archives.

/// The ports of each kind as the kind declares them (the battery's through its
/// registration, in a scenario that has one).
ComponentInterface kind_ports(const std::string& kind) {
  const Scenario flat = test::paper_scenario("flat");
  if (kind == "motor") return motor_interface("motor", first_motor(flat), true);
  if (kind == "vehicle") return vehicle_interface("vehicle");
  if (kind == "terrain") return terrain_interface("terrain");
  const Scenario observed = load_scenario(source_path("configs/examples/observed_flat.yaml"));
  return observed.structure.find("pack")->interface;
}

/// The kind's input an FMU input stands for: itself, or <port> for <port>_in where the
/// kind has an output named <port> too.
std::string input_port_of(const std::string& name, const ComponentInterface& ports) {
  const std::size_t n = name.size();
  if (n > 3 && name.compare(n - 3, 3, "_in") == 0) {
    const std::string port = name.substr(0, n - 3);
    if (ports.input(port) != nullptr && ports.output(port) != nullptr) return port;
  }
  return name;
}

TEST(FmuModelDescription, IsWellFormedFmi2CoSimulationWithTheKindsPortsUnitsAndFeedthrough) {
  for (const std::string& kind : kKinds) {
    SCOPED_TRACE(kind);
    const Fmu& f = fmu(kind);
    ASSERT_EQ(f.description_error, "") << f.description_path;
    const Description& d = f.description;
    EXPECT_EQ(d.fmi_version, "2.0");
    EXPECT_EQ(d.model_identifier, f.identifier());
    EXPECT_EQ(d.guid.size(), 38u) << d.guid;
    ASSERT_FALSE(d.variables.empty());
    const ComponentInterface ports = kind_ports(kind);
    std::map<std::string, int> index_of_input;  // by port name
    std::vector<int> parameter_indices;
    std::size_t inputs = 0, outputs = 0;
    for (std::size_t i = 0; i < d.variables.size(); ++i) {
      const XmlVariable& v = d.variables[i];
      EXPECT_EQ(v.value_reference, i) << v.name;
      if (!v.unit.empty()) {
        EXPECT_NE(std::find(d.units.begin(), d.units.end(), v.unit), d.units.end())
            << v.name << "'s unit " << v.unit << " is not in UnitDefinitions";
      }
      if (v.causality == "parameter") {
        EXPECT_EQ(v.variability, "fixed") << v.name;
        EXPECT_EQ(v.initial, "exact") << v.name;
        ASSERT_FALSE(v.start.empty()) << v.name;
        if (!v.min.empty()) {
          EXPECT_LE(std::stod(v.min), std::stod(v.start)) << v.name;
        }
        if (!v.max.empty()) {
          EXPECT_GE(std::stod(v.max), std::stod(v.start)) << v.name;
        }
        parameter_indices.push_back(static_cast<int>(i + 1));
      } else if (v.causality == "input") {
        // An input shares its name with none of the outputs: the kind's port is <port>_in.
        EXPECT_EQ(ports.output(v.name), nullptr) << v.name;
        const std::string name = input_port_of(v.name, ports);
        const InputSpec* in = ports.input(name);
        ASSERT_NE(in, nullptr) << v.name << " is not an input of the kind";
        EXPECT_EQ(v.unit, in->unit) << v.name << ": the kind's unit";
        EXPECT_EQ(std::stod(v.start), in->has_default ? in->default_value : 0.0) << v.name;
        index_of_input[name] = static_cast<int>(i + 1);
        ++inputs;
      } else {
        ASSERT_EQ(v.causality, "output") << v.name;
        EXPECT_EQ(v.initial, "calculated") << v.name;
        EXPECT_EQ(v.start, "") << v.name;
        const OutputSpec* out = ports.output(v.name);
        ASSERT_NE(out, nullptr) << v.name << " is not an output of the kind";
        EXPECT_EQ(v.unit, out->unit) << v.name << ": the kind's unit";
        ++outputs;
      }
    }
    EXPECT_EQ(inputs, ports.inputs.size());
    EXPECT_EQ(outputs, ports.outputs.size());
    // ModelStructure/Outputs: every output, in order, depending on the kind's depends_on.
    ASSERT_EQ(d.outputs.size(), ports.outputs.size());
    ASSERT_EQ(d.initial_unknowns.size(), ports.outputs.size());
    for (std::size_t k = 0; k < d.outputs.size(); ++k) {
      const XmlVariable& v = d.variables.at(static_cast<std::size_t>(d.outputs[k].first - 1));
      const OutputSpec* out = ports.output(v.name);
      ASSERT_NE(out, nullptr) << d.outputs[k].first;
      EXPECT_EQ(out->name, ports.outputs[k].name);
      std::vector<int> expected;
      for (const std::string& input : out->depends_on) expected.push_back(index_of_input.at(input));
      const auto listed = [](std::vector<int> indices) {
        std::sort(indices.begin(), indices.end());
        std::string text;
        for (int i : indices) text += (text.empty() ? "" : " ") + std::to_string(i);
        return text;
      };
      EXPECT_EQ(d.outputs[k].second, listed(expected)) << v.name;  // "": the state alone
      // In initialization: those inputs and every parameter.
      EXPECT_EQ(d.initial_unknowns[k].first, d.outputs[k].first);
      expected.insert(expected.end(), parameter_indices.begin(), parameter_indices.end());
      EXPECT_EQ(d.initial_unknowns[k].second, listed(expected)) << v.name;
    }
  }
}

TEST(FmuModelDescription, StartValuesAreTheBinarysAndTheBuiltinDefaults) {
  for (const std::string& kind : kKinds) {
    SCOPED_TRACE(kind);
    Slave slave(fmu(kind));
    ASSERT_NE(slave.component(), nullptr) << slave.log();
    ASSERT_EQ(slave.api().fmi2EnterInitializationMode(slave.component()), fmi2OK) << slave.log();
    for (const XmlVariable& v : fmu(kind).description.variables) {
      if (v.causality == "output") continue;
      const double start =
          v.type == "Boolean" ? (v.start == "true" ? 1.0 : 0.0) : std::stod(v.start);
      expect_same(start, slave.get(v.name), v.name + "'s start value");
    }
  }
  // The kinds' defaults (Table 1), and the paper's motor line.
  const VehicleConfig vehicle;
  const DrivetrainConfig drivetrain;
  const DriveSchedule drive;
  const auto start = [](const std::string& kind, const std::string& name) {
    return std::stod(fmu(kind).description.find(name)->start);
  };
  EXPECT_EQ(start("vehicle", "mass_kg"), vehicle.mass_kg);
  EXPECT_EQ(start("vehicle", "gravity_mps2"), vehicle.gravity_mps2);
  EXPECT_EQ(start("vehicle", "gear_ratio"), drivetrain.gear_ratio);
  EXPECT_EQ(start("motor", "wheel_radius_m"), drivetrain.wheel_radius_m);
  EXPECT_EQ(start("motor", "max_tractive_force_n"), test::kMaxTractiveForceN);
  EXPECT_EQ(start("motor", "wheel_torque_slope_nm_per_mps"), test::kWheelSlope);
  EXPECT_EQ(start("motor", "drive_cutoff_s"), to_seconds(drive.cutoff_ns));
  EXPECT_EQ(start("motor", "drive_supply_voltage_v"), drive.supply_voltage_v);
  EXPECT_EQ(start("terrain", "segment_1_rolling_coefficient"), test::kRolling);
}

TEST(FmuModelDescription, GeneratingItAgainGivesTheSameTextAndGuid) {
  test::TempDir dir;
  for (const std::string& kind : kKinds) {
    SCOPED_TRACE(kind);
    const std::string xml = dir.file(kind + ".xml"), header = dir.file(kind + ".h");
    const std::string command = std::string(COSIM_FMU_DESCRIPTION_TOOL) + " " +
                                fmu(kind).identifier() + " " + xml + " " + header;
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    EXPECT_EQ(read_text(xml), fmu(kind).description.xml);
    EXPECT_NE(read_text(header).find("\"" + fmu(kind).description.guid + "\""), std::string::npos);
  }
  // Four models, four GUIDs.
  std::set<std::string> guids;
  for (const std::string& kind : kKinds) guids.insert(fmu(kind).description.guid);
  EXPECT_EQ(guids.size(), kKinds.size());
}

std::string command_output(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  pclose(pipe);
  return out;
}

TEST(FmuArchive, HoldsTheModelDescriptionAndTheLinux64Binary) {
  for (const std::string& kind : kKinds) {
    SCOPED_TRACE(kind);
    const std::string listing = command_output("unzip -l " + fmu(kind).archive);
    EXPECT_NE(listing.find(" modelDescription.xml\n"), std::string::npos) << listing;
    EXPECT_NE(listing.find(" binaries/linux64/" + fmu(kind).identifier() + ".so\n"),
              std::string::npos)
        << listing;
    // The archive's description is the generated one.
    EXPECT_EQ(command_output("unzip -p " + fmu(kind).archive + " modelDescription.xml"),
              fmu(kind).description.xml);
  }
}

// ---------------------------------------------------------------------------------------
// The binary: its functions, its errors, its instances.

TEST(FmuBinary, ExportsEveryFmi2CoSimulationFunctionAndNothingOfTheProject) {
  for (const std::string& kind : kKinds) {
    SCOPED_TRACE(kind);
    const Fmu& f = fmu(kind);
    ASSERT_EQ(f.load_error, "") << f.binary;
    EXPECT_STREQ(f.api.fmi2GetTypesPlatform(), "default");
    EXPECT_STREQ(f.api.fmi2GetVersion(), "2.0");
    // The models are the importer's too: none of their symbols may be visible.
    const std::string symbols = command_output("nm -D -C --defined-only " + f.binary);
    ASSERT_NE(symbols.find("fmi2DoStep"), std::string::npos) << symbols;
    EXPECT_EQ(symbols.find("cosim::"), std::string::npos) << symbols;
  }
}

TEST(FmuBinary, RefusesAWrongGuidOrModelExchangeThroughTheLogger) {
  Slave wrong_guid(fmu("vehicle"), "v", "{00000000-0000-0000-0000-000000000000}");
  EXPECT_EQ(wrong_guid.component(), nullptr);
  EXPECT_TRUE(wrong_guid.logged("GUID")) << wrong_guid.log();
  ASSERT_FALSE(wrong_guid.messages.empty());
  EXPECT_EQ(wrong_guid.messages[0].status, fmi2Error);
  Slave other_guid(fmu("vehicle"), "v", fmu("motor").description.guid.c_str());
  EXPECT_EQ(other_guid.component(), nullptr);
  Slave model_exchange(fmu("vehicle"), "v", nullptr, fmi2ModelExchange);
  EXPECT_EQ(model_exchange.component(), nullptr);
  EXPECT_TRUE(model_exchange.logged("co-simulation")) << model_exchange.log();
}

TEST(FmuBinary, RefusesUnusableParametersAtTheEndOfInitialization) {
  {
    Slave vehicle(fmu("vehicle"));
    EXPECT_EQ(vehicle.initialize({{"mass_kg", 0.0}}), fmi2Error);
    EXPECT_TRUE(vehicle.logged("mass_kg: must be > 0, got 0")) << vehicle.log();
    EXPECT_EQ(vehicle.step(0.0, 0.2), fmi2Error);  // the error phase: no step
    // fmi2Reset goes back to the start values, which are usable.
    ASSERT_EQ(vehicle.api().fmi2Reset(vehicle.component()), fmi2OK);
    EXPECT_EQ(vehicle.initialize({}), fmi2OK) << vehicle.log();
  }
  {
    Slave terrain(fmu("terrain"));
    EXPECT_EQ(terrain.initialize({{"segment_1_slope_deg", 3.0}, {"segment_1_slope_rad", 0.05}}),
              fmi2Error);
    EXPECT_TRUE(terrain.logged("give only one of")) << terrain.log();
  }
  {
    Slave terrain(fmu("terrain"));
    EXPECT_EQ(terrain.initialize({{"segment_count", 2.0}}), fmi2Error);  // both start at 0
    EXPECT_TRUE(terrain.logged("segment_2_start_m")) << terrain.log();
  }
  {
    Slave pack(fmu("battery"));
    EXPECT_EQ(pack.initialize({{"ocv_2_soc", 0.9}}), fmi2Error);  // 0.9 then 0.8
    EXPECT_TRUE(pack.logged("ocv_soc: must be strictly increasing")) << pack.log();
  }
  {
    Slave motor(fmu("motor"));
    EXPECT_EQ(motor.initialize({{"efficiency", 1.5}}), fmi2Error);
    EXPECT_TRUE(motor.logged("efficiency: must be in (0, 1], got 1.5")) << motor.log();
  }
}

TEST(FmuBinary, RefusesCallsOutOfPhaseWrongReferencesAndWhatItDoesNotSupport) {
  Slave vehicle(fmu("vehicle"));
  ASSERT_NE(vehicle.component(), nullptr);
  fmi2Component c = vehicle.component();
  const Fmi2Api& api = vehicle.api();
  double x = 0.0;
  const fmi2ValueReference position = vehicle.vr("position_m");
  EXPECT_EQ(api.fmi2GetReal(c, &position, 1, &x), fmi2Error);  // not before initialization
  EXPECT_EQ(vehicle.step(0.0, 0.2), fmi2Error);
  ASSERT_EQ(vehicle.initialize({}), fmi2OK) << vehicle.log();
  EXPECT_EQ(vehicle.set("mass_kg", 2.0), fmi2Error);  // fixed, after initialization
  EXPECT_TRUE(vehicle.logged("mass_kg is a fixed parameter")) << vehicle.log();
  EXPECT_EQ(vehicle.set("position_m", 1.0), fmi2Error);  // an output
  const fmi2ValueReference nowhere = 999;
  EXPECT_EQ(api.fmi2SetReal(c, &nowhere, 1, &x), fmi2Error);
  EXPECT_TRUE(vehicle.logged("no variable has value reference 999")) << vehicle.log();
  fmi2Integer i = 0;
  EXPECT_EQ(api.fmi2GetInteger(c, &position, 1, &i), fmi2Error);  // a Real
  EXPECT_TRUE(vehicle.logged("position_m is Real, not Integer")) << vehicle.log();
  EXPECT_EQ(vehicle.step(0.0, 0.0), fmi2Error);  // no step of length 0
  // Not supported, each said so.
  fmi2FMUstate state = nullptr;
  EXPECT_EQ(api.fmi2GetFMUstate(c, &state), fmi2Error);
  EXPECT_EQ(api.fmi2SetFMUstate(c, state), fmi2Error);
  EXPECT_EQ(api.fmi2FreeFMUstate(c, &state), fmi2OK);  // freeing no state: nothing to do
  std::size_t size = 0;
  EXPECT_EQ(api.fmi2SerializedFMUstateSize(c, state, &size), fmi2Error);
  EXPECT_EQ(api.fmi2GetDirectionalDerivative(c, &position, 1, &position, 1, &x, &x), fmi2Error);
  EXPECT_EQ(api.fmi2SetRealInputDerivatives(c, &position, 1, &i, &x), fmi2Error);
  EXPECT_EQ(api.fmi2CancelStep(c), fmi2Error);
  EXPECT_TRUE(vehicle.logged("fmi2GetFMUstate: not supported")) << vehicle.log();
  EXPECT_TRUE(vehicle.logged("fmi2GetDirectionalDerivative: not supported")) << vehicle.log();
  fmi2Status status = fmi2OK;
  EXPECT_EQ(api.fmi2GetStatus(c, fmi2DoStepStatus, &status), fmi2Discard);
  fmi2Boolean terminated = fmi2True;
  EXPECT_EQ(api.fmi2GetBooleanStatus(c, fmi2Terminated, &terminated), fmi2OK);
  EXPECT_EQ(terminated, fmi2False);
  // It still steps, and says where it is.
  ASSERT_EQ(vehicle.step(0.0, 0.2), fmi2OK) << vehicle.log();
  double last = 0.0;
  EXPECT_EQ(api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &last), fmi2OK);
  EXPECT_EQ(last, 0.2);
  EXPECT_EQ(api.fmi2Terminate(c), fmi2OK);
  EXPECT_EQ(vehicle.step(0.2, 0.2), fmi2Error);
}

TEST(FmuBinary, LogsEachCallWithDebugLoggingOnAndRefusesAnUnknownCategory) {
  Slave motor(fmu("motor"));
  ASSERT_EQ(motor.api().fmi2SetDebugLogging(motor.component(), fmi2True, 0, nullptr), fmi2OK);
  ASSERT_EQ(motor.initialize({}), fmi2OK);
  bool traced = false;
  for (const LogMessage& m : motor.messages)
    traced = traced || (m.category == "logCalls" && m.text == "fmi2ExitInitializationMode");
  EXPECT_TRUE(traced) << motor.log();
  const fmi2String unknown[] = {"logNothing"};
  EXPECT_EQ(motor.api().fmi2SetDebugLogging(motor.component(), fmi2True, 1, unknown), fmi2Error);
}

/// Steps `first` to `first + steps` of a vehicle instance pushed by a constant torque on
/// the flat floor: its velocity at each.
std::vector<double> pushed(Slave& vehicle, std::size_t steps, std::size_t first = 0) {
  std::vector<double> velocities;
  for (std::size_t n = first; n < first + steps; ++n) {
    vehicle.set_reals({"shaft_torque_nm", "rolling_coefficient"}, {0.01, 0.136});
    velocities.push_back(vehicle.get("velocity_mps"));
    EXPECT_EQ(vehicle.step(0.2 * static_cast<double>(n), 0.2), fmi2OK);
  }
  return velocities;
}

TEST(FmuBinary, EachInstanceHasItsOwnStateAndResetStartsItAgain) {
  Slave light_alone(fmu("vehicle"), "light"), heavy_alone(fmu("vehicle"), "heavy");
  ASSERT_EQ(light_alone.initialize({}), fmi2OK);
  ASSERT_EQ(heavy_alone.initialize({{"mass_kg", 2.4}}), fmi2OK);
  const std::vector<double> light = pushed(light_alone, 20), heavy = pushed(heavy_alone, 20);
  ASSERT_NE(light, heavy);
  // Two instances at once, stepped in turn: each as it was alone.
  Slave a(fmu("vehicle"), "a"), b(fmu("vehicle"), "b");
  ASSERT_EQ(a.initialize({}), fmi2OK);
  ASSERT_EQ(b.initialize({{"mass_kg", 2.4}}), fmi2OK);
  std::vector<double> va, vb;
  for (std::size_t n = 0; n < 20; ++n) {
    va.push_back(pushed(a, 1, n).front());
    vb.push_back(pushed(b, 1, n).front());
  }
  for (std::size_t n = 0; n < 20; ++n) {
    expect_same(light[n], va[n], "light, step " + std::to_string(n));
    expect_same(heavy[n], vb[n], "heavy, step " + std::to_string(n));
  }
  // Reset: the start values and state again, then the same run.
  ASSERT_EQ(a.api().fmi2Reset(a.component()), fmi2OK);
  ASSERT_EQ(a.initialize({}), fmi2OK);
  EXPECT_EQ(pushed(a, 20), light);
}

}  // namespace
}  // namespace cosim
