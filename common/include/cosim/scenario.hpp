#pragma once
// The scenario file (YAML) as plain structs, with defaults, and its loader.
// Every key of the file maps to one field here; docs/scenario.md lists them with units.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cosim/scenario_error.hpp"
#include "cosim/security.hpp"
#include "cosim/components.hpp"
#include "cosim/network.hpp"
#include "cosim/sim_time.hpp"
#include "cosim/system.hpp"
#include "logger/logger_config.hpp"
#include "motor/motor_config.hpp"
#include "terrain/terrain_config.hpp"
#include "vehicle/vehicle_config.hpp"

namespace cosim {

/// Supply voltage against time: on from power_on to cutoff, off otherwise.
struct DriveSchedule {
  SimTimeNs power_on_ns = 0;
  SimTimeNs cutoff_ns = 10 * kNanosPerSecond;
  double supply_voltage_v = 6.0;
  /// Voltage applied at `time_ns`.
  double voltage_at(SimTimeNs time_ns) const {
    return (time_ns >= power_on_ns && time_ns < cutoff_ns) ? supply_voltage_v : 0.0;
  }
};

struct EndCondition {
  SimTimeNs max_time_ns = 60 * kNanosPerSecond;  ///< the run never goes past this
  bool stop_when_at_rest = true;  ///< end once every vehicle is at rest after cut-off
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

/// A component of a registered kind (cosim/components.hpp): who plays it, its period, its
/// ports and how to make its models.
struct ComponentConfig : ParticipantConfig {
  ComponentConfig() : ParticipantConfig("") {}
  std::string kind;
  SimTimeNs period_ns = 0;
  std::shared_ptr<const ComponentSetup> setup;
};

/// What one vehicle of a fleet sets for itself (a `vehicles:` entry written as a map);
/// what it leaves unset is the shared `vehicle:` and `drive:` value.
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
  /// The components of registered kinds (`components:`), in file order; the paper's
  /// vehicle, motor and terrain are the fields below.
  std::vector<ComponentConfig> components;
  DrivetrainConfig drivetrain;
  /// The first (or only) motor; `extra_motors` the others of the components form, in file
  /// order (several motors drive one vehicle, their forces summed).
  MotorConfig motor;
  std::vector<MotorConfig> extra_motors;
  VehicleConfig vehicle;
  TerrainConfig terrain;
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

  /// Every motor, the first one first.
  std::vector<const MotorConfig*> motors() const {
    std::vector<const MotorConfig*> all{&motor};
    for (const MotorConfig& m : extra_motors) all.push_back(&m);
    return all;
  }
  /// The motor named `component` in the structure, or nullptr.
  const MotorConfig* motor_named(const std::string& component) const {
    for (const MotorConfig* m : motors())
      if (m->component == component) return m;
    return nullptr;
  }

  /// Vehicle number `i` of the fleet: `vehicle` with its overrides.
  VehicleConfig vehicle_config(std::size_t i) const {
    VehicleConfig v = vehicle;
    if (i >= vehicle_overrides.size()) return v;
    const VehicleOverride& o = vehicle_overrides[i];
    if (o.mass_kg) v.mass_kg = *o.mass_kg;
    if (o.initial_position_m) v.initial_position_m = *o.initial_position_m;
    if (o.initial_velocity_mps) v.initial_velocity_mps = *o.initial_velocity_mps;
    return v;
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
