#pragma once
// Results of a run, computed from run.db alone (so a distributed and an in-process run are
// summarised by the same code from the same kind of data). Field names are the
// summary.json contract.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cosim/scenario.hpp"

namespace cosim {

struct VehicleSummary {
  double top_speed_mps = 0.0;   ///< highest speed while powered
  double cruise_start_s = 0.0;  ///< first instant at cruise_speed_fraction of the top speed
  struct {
    double acceleration = 0.0;  ///< from the start to cruise_start_s
    double cruising = 0.0;      ///< from cruise_start_s to the cut-off
    double deceleration = 0.0;  ///< from the cut-off to rest
    double total = 0.0;
  } distance_m;
  double power_off_time_s = 0.0;
  std::optional<double> deceleration_time_s;  ///< cut-off to rest, located inside its step
  /// Speed at cut-off over mu_r g cos(phi): stopping by rolling resistance alone, as the
  /// paper's Table 2 figures are computed.
  double deceleration_time_paper_convention_s = 0.0;
  struct {
    double tractive = 0.0;
    double rolling = 0.0;
    double grade = 0.0;
  } steady_state_forces_n;  ///< at the last powered step
};

struct RunSummary {
  std::string scenario;
  std::string mode;
  long long steps = 0;      ///< vehicle steps recorded
  double sim_time_s = 0.0;  ///< the run's final instant
  double wall_time_s = 0.0;
  /// How often the run was started: more than 1 when a secured run's DDS-Security
  /// handshake stalled and the launcher started it again.
  int attempts = 1;
  std::map<std::string, VehicleSummary> vehicles;
};

/// Reads run.db (vehicle_state, terrain_state) and summarises each vehicle.
RunSummary summarize_recording(const std::string& db_path, const Scenario& scenario);
nlohmann::json to_json(const RunSummary& summary);

}  // namespace cosim
