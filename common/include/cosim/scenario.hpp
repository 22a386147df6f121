#pragma once
// The scenario file (YAML) as plain structs, with defaults, and its loader.
// Every key of the file maps to one field here, or to a component kind's configuration
// (its own folder parses its section); docs/scenario.md lists them with units.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cosim/components.hpp"
#include "cosim/logger_config.hpp"
#include "cosim/network.hpp"
#include "cosim/scenario_error.hpp"
#include "cosim/security.hpp"
#include "cosim/sim_time.hpp"
#include "cosim/system.hpp"

namespace cosim {

struct EndCondition {
  SimTimeNs max_time_ns = 60 * kNanosPerSecond;  ///< the run never goes past this
  bool stop_when_at_rest = true;  ///< end once every vehicle is at rest after cut-off
  /// The most base-tick steps max_time_ns may give; more is refused (a unit slip).
  long long max_steps = 1'000'000;
};

/// What a participant does with a sample it rejects (a NaN, a wrong stamp, a step in the
/// past or far in the future, an unknown vehicle) from an admitted writer. Samples from
/// writers that were not admitted are always ignored.
struct FaultPolicy {
  bool abort_on_bad_sample = true;  ///< `faults.bad_sample: abort` (default) or `ignore`
};

/// How the results are summarised (docs: README "Acceleration and cruising").
struct AnalysisConfig {
  /// Cruising starts at the first step whose speed reaches this fraction of the top speed.
  double cruise_speed_fraction = 0.99;
};

/// What one vehicle of a fleet sets for itself (a `vehicles:` entry written as a map);
/// what it leaves unset is the shared value: the vehicle component's (vehicle_config() in
/// vehicle/vehicle_kind.hpp) and `drive:`.
struct VehicleOverride {
  std::optional<double> mass_kg;
  std::optional<double> initial_position_m;
  std::optional<double> initial_velocity_mps;
  std::optional<SimTimeNs> power_on_ns;
  std::optional<SimTimeNs> cutoff_ns;
  std::optional<double> supply_voltage_v;
};

struct Scenario {
  std::string file;  ///< path it was loaded from
  std::string text;  ///< the file's text, recorded in run.db
  std::string name;  ///< `scenario:` key
  std::string description;
  std::vector<std::string> vehicle_ids{"ev1"};
  /// Per vehicle, in vehicle_ids order (empty: every vehicle is the shared one).
  std::vector<VehicleOverride> vehicle_overrides;
  /// The components and their connections (for the role form: vehicle, motor and terrain
  /// wired as the paper's system), checked before anything starts.
  SystemStructure structure;
  /// Every component in the structure's order, each configured by its kind (its typed
  /// configuration through the accessors in the kind's folder, e.g. motors() in
  /// motor/motor_kind.hpp).
  std::vector<ComponentConfig> components;
  LoggerConfig logger;
  DriveSchedule drive;
  EndCondition end;
  AnalysisConfig analysis;
  FaultPolicy faults;
  /// Published values to compare against (`reference:`), by results-table key.
  std::map<std::string, double> reference;
  std::string reference_source;
  SimTimeNs step_timeout_ns = 10 * kNanosPerSecond;  ///< wall time a step may take
  SimTimeNs join_timeout_ns = 10 * kNanosPerSecond;  ///< wall time to admit everyone
  /// `security.dir`: run every participant under DDS-Security (docs/security.md).
  SecurityConfig security;
  NetworkConfig network;                             ///< `network:` transports and discovery
  std::map<std::string, HostConfig> hosts;           ///< `hosts:` by name
  std::string orchestrator_host;                     ///< `orchestrator.host` ("": local)

  /// The component named `name` in the structure, or nullptr.
  const ComponentConfig* component(const std::string& component_name) const {
    for (const ComponentConfig& c : components)
      if (c.component == component_name) return &c;
    return nullptr;
  }
  /// The first component of kind `kind` (the paper's vehicle: "vehicle"), or nullptr.
  const ComponentConfig* first_of_kind(const std::string& kind) const {
    for (const ComponentConfig& c : components)
      if (c.kind == kind) return &c;
    return nullptr;
  }
  /// The period of the component named `name` (0: no such component).
  SimTimeNs period_of(const std::string& component_name) const {
    const ComponentConfig* c = component(component_name);
    return c == nullptr ? 0 : c->period_ns;
  }
  /// Vehicle number `i`'s drive schedule: `drive` with its overrides.
  DriveSchedule drive_of(std::size_t i) const {
    DriveSchedule d = drive;
    if (i >= vehicle_overrides.size()) return d;
    const VehicleOverride& o = vehicle_overrides[i];
    if (o.power_on_ns) d.power_on_ns = *o.power_on_ns;
    if (o.cutoff_ns) d.cutoff_ns = *o.cutoff_ns;
    if (o.supply_voltage_v) d.supply_voltage_v = *o.supply_voltage_v;
    return d;
  }
};

/// Loads and validates a scenario. Throws ScenarioError naming the file and the key.
Scenario load_scenario(const std::string& path);
/// The same from text (`file` is used in messages).
Scenario parse_scenario(const std::string& text, const std::string& file);

}  // namespace cosim
