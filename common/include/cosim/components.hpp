#pragma once
// Component kinds known by name: each declares its ports for an instance (they may depend
// on its parameters), reads its own `parameters:`, and makes one model per vehicle. A kind
// lives in its own folder (services/<kind>/) and is registered once, in services/kinds.cpp.
//
// Most kinds' samples travel as cosim::SignalSample (values in the order of their topic's
// outputs), played by cosim-component through a ComponentModel. The paper's vehicle,
// motor and terrain are kinds too, registered the same way, but keep their IDL types and
// their own participant programs (ComponentKind::service); their participants read the
// kind's typed configuration (ComponentSetup::config).
#include <any>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cosim/parameters.hpp"
#include "cosim/participant_config.hpp"
#include "cosim/sim_time.hpp"
#include "cosim/system.hpp"

namespace cosim {

/// Where a model is in the run when it is called.
struct StepContext {
  Step step = 0;
  SimTimeNs time_ns = 0;  ///< step x period
  double step_s = 0.0;    ///< the period in seconds, for the model's arithmetic
  std::size_t vehicle = 0;
};

/// One vehicle's instance of a component's model: plain C++, no DDS, no wall clock.
/// Life cycle: made before the run; then, for each step n in order: outputs() once per
/// topic of the component, each as soon as the inputs that topic's outputs depend on are
/// there, then advance() with every input.
class ComponentModel {
 public:
  virtual ~ComponentModel() = default;
  /// The outputs at step n (every output, in the interface's output order) from the state
  /// and `inputs` (the interface's input order; an unconnected input holds its default, an
  /// input taking many connections their sum). Inputs that no output of the topic being
  /// published depends on may still be NaN. Must not advance the state, unless the kind
  /// has one topic whose outputs depend on every input (then it is called once per step,
  /// with every input, right before advance()).
  virtual void outputs(const StepContext& at, const std::vector<double>& inputs,
                       std::vector<double>& outputs) = 0;
  /// Advances the state from step n to n + 1 with every input of step n.
  virtual void advance(const StepContext& at, const std::vector<double>& inputs) = 0;
};

/// A configured component: its ports and how to make its model for vehicle number i.
struct ComponentSetup {
  ComponentInterface interface;
  /// Empty for a kind with a participant program of its own (ComponentKind::service).
  std::function<std::unique_ptr<ComponentModel>(std::size_t vehicle_index)> make_model;
  /// Every parameter as the model uses it, defaults included, as a JSON object: what an
  /// external program playing the component is given (`exec:` placeholder {params_json}).
  std::string parameters_json = "{}";
  /// The kind's own typed configuration, for its participant program (read through the
  /// accessors in the kind's folder, e.g. motor/motor_kind.hpp); empty for the others.
  std::any config;
  /// Facts about the model the recording keeps, as metadata `<component>.<key>` (an FMU's
  /// model name, FMI version, GUID, generating tool).
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// Supply voltage against time: on from power_on to cutoff, off otherwise (`drive:`, and
/// each fleet vehicle's own `drive:`).
struct DriveSchedule {
  SimTimeNs power_on_ns = 0;
  SimTimeNs cutoff_ns = 10 * kNanosPerSecond;
  double supply_voltage_v = 6.0;
  /// Voltage applied at `time_ns`.
  double voltage_at(SimTimeNs time_ns) const {
    return (time_ns >= power_on_ns && time_ns < cutoff_ns) ? supply_voltage_v : 0.0;
  }
};

/// A component of the scenario: who plays it, its period, its ports and its configuration.
struct ComponentConfig : ParticipantConfig {
  ComponentConfig() : ParticipantConfig("") {}
  /// Its name in the structure; `name` is its participant's (the same, unless the role
  /// form's `name:` renames the participant).
  std::string component;
  std::string kind;
  SimTimeNs period_ns = 0;
  std::shared_ptr<const ComponentSetup> setup;
};

/// What a kind's configure() may read beyond its own parameters.
struct KindContext {
  /// The component: its name, who plays it, its period (its `parameters:` not yet read).
  const ComponentConfig& component;
  /// The scenario's shared `drive:` schedule.
  const DriveSchedule& drive;
  /// A top-level section the kind declared in ComponentKind::scenario_sections, as a map
  /// of the given keys (absent: empty).
  std::function<Parameters(const std::string& section, const std::vector<std::string>& keys)>
      scenario_section;
  /// The scenario file.
  std::string file;
  /// The folder the scenario's relative paths are relative to (the file's, unless
  /// `paths_relative_to` says otherwise).
  std::string base_dir;
  /// The component's own map, for the keys the kind declared in ComponentKind::
  /// component_keys (`fmu:`); nullptr in the role form.
  const Parameters* own = nullptr;
};

/// A connection a kind's participant reads from a fixed topic: `from` as COMPONENT.PORT,
/// into its input `to` (a port name).
struct FixedInput {
  std::string from;
  std::string to;
};

struct ComponentKind {
  std::string name;
  std::string description;
  std::vector<std::string> parameter_keys;  ///< what `parameters:` may hold
  /// `parameters:` may hold any key: the kind checks them itself (the fmu kind's are the
  /// FMU's parameters), naming an unknown one and the nearest known names.
  bool open_parameters = false;
  /// Keys of the component's own map beside kind, period, who plays it and parameters
  /// (the fmu kind's `fmu:`), read through KindContext::own.
  std::vector<std::string> component_keys;
  SimTimeNs default_period_ns = 0;          ///< 0: the component must give one
  /// Top-level scenario sections it reads too (the motor's and vehicle's `drivetrain:`).
  std::vector<std::string> scenario_sections;
  /// Reads `parameters:` (a bad value throws ScenarioError naming its key).
  std::function<ComponentSetup(const Parameters&, const KindContext&)> configure;

  // What only kinds with a participant program of their own set.
  /// The program that plays a builtin instance (`cosim-<service>`); "": cosim-component.
  std::string service;
  /// For a kind played through a ComponentModel (no `service`): the program that plays
  /// it, as cosim-component does (`cosim-<program>`); "": cosim-component. The fmu kind
  /// has cosim-fmu, so that a crashing FMU is a process of its own, named as such.
  std::string program;
  bool replayable = false;  ///< may be played from a recording (`replay:`)
  /// One instance at most, named as the kind (its topics carry that name).
  bool singleton = false;
  /// Kinds a run with one of these needs one of each of (the vehicle needs a motor and
  /// the terrain; they need the vehicle).
  std::vector<std::string> needs;
  std::size_t max_instances = 0;  ///< 0: no limit
  /// The inputs its participant reads from fixed topics, given the system's components:
  /// those connections must be given, and no other may reach those inputs. Its inputs
  /// that are not listed take any connection (or their default).
  std::function<std::vector<FixedInput>(const SystemStructure&, const std::string& self)>
      fixed_inputs;
  /// Called once the connections are read: may extend the component's setup (ports read
  /// by a connection that have a topic of their own), or refuse the wiring.
  std::function<void(ComponentSetup&, const SystemStructure&, const ComponentConfig&,
                     const std::string& file)>
      connected;
};

class KindRegistry {
 public:
  /// Adds a kind; a second kind of the same name is a programming error (std::logic_error).
  void add(ComponentKind kind);
  const ComponentKind* find(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::vector<ComponentKind> kinds_;
};

/// Every builtin kind (filled once, on first use, by register_builtin_kinds).
const KindRegistry& kind_registry();

/// Registers the project's builtin kinds; defined by the services (services/kinds.cpp).
void register_builtin_kinds(KindRegistry& registry);

}  // namespace cosim
