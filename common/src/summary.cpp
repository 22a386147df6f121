#include "cosim/summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/recording.hpp"

namespace cosim {
namespace {

struct Row {
  SimTimeNs time_ns;
  double position_m, velocity_mps, acceleration_mps2;
  double tractive_n, rolling_n, grade_n;
};

/// Column positions of `wanted` in `table`; throws naming the table and a missing column.
std::vector<std::size_t> column_index(const Recording& recording, const std::string& table,
                                      const std::vector<std::string>& wanted) {
  const std::vector<std::string> columns = recording.columns(table);
  std::vector<std::size_t> index;
  for (const std::string& name : wanted) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end())
      throw RecordingError(recording.path() + ": " + table + " has no " + name);
    index.push_back(static_cast<std::size_t>(it - columns.begin()));
  }
  return index;
}

double number(const CellValue& v) {
  return std::holds_alternative<double>(v) ? std::get<double>(v)
                                           : static_cast<double>(std::get<std::int64_t>(v));
}

/// Calls `on_row(vehicle, values)` for every row of `table` whose vehicle is one of the
/// scenario's (its number in `vehicles`), in step order, with the `wanted` columns as
/// numbers. One pass over the table for every vehicle: a query per vehicle would scan the
/// whole table once per vehicle (the key is step first), quadratic in a fleet's size.
template <class OnRow>
void scan_vehicles(const Recording& recording, const std::string& table, VehicleIndex& vehicles,
                   std::vector<std::string> wanted, OnRow on_row) {
  wanted.push_back("vehicle_id");
  std::vector<std::size_t> index = column_index(recording, table, wanted);
  const std::size_t id_column = index.back();
  index.pop_back();
  std::vector<double> row(index.size());
  recording.for_each_row(table, [&](const std::vector<CellValue>& values) {
    const auto* id = std::get_if<std::string>(&values[id_column]);
    if (id == nullptr) return;
    const std::size_t vehicle = vehicles.find(*id);
    if (vehicle == VehicleIndex::npos) return;
    for (std::size_t k = 0; k < index.size(); ++k) row[k] = number(values[index[k]]);
    on_row(vehicle, row);
  });
}

/// Every vehicle's vehicle_state rows, in step order (by number in `vehicles`).
std::vector<std::vector<Row>> vehicle_rows(const Recording& recording, VehicleIndex& vehicles) {
  std::vector<std::vector<Row>> rows(vehicles.size());
  scan_vehicles(
      recording, "vehicle_state", vehicles,
      {"sim_time_ns", "position_m", "velocity_mps", "acceleration_mps2", "tractive_force_n",
       "rolling_resistance_n", "grade_resistance_n"},
      [&](std::size_t vehicle, const std::vector<double>& r) {
        rows[vehicle].push_back({static_cast<SimTimeNs>(r[0]), r[1], r[2], r[3], r[4], r[5], r[6]});
      });
  return rows;
}

/// Each vehicle's (slope_rad, rolling_coefficient) of the terrain sample holding at its own
/// instant `time_ns[vehicle]`: the last one at or before it; (0, 0) if there is none.
std::vector<std::pair<double, double>> floors_at(const Recording& recording, VehicleIndex& vehicles,
                                                 const std::vector<SimTimeNs>& time_ns) {
  std::vector<std::pair<double, double>> floors(vehicles.size(), {0.0, 0.0});
  scan_vehicles(recording, "terrain_state", vehicles,
                {"sim_time_ns", "slope_rad", "rolling_coefficient"},
                [&](std::size_t vehicle, const std::vector<double>& r) {
                  if (static_cast<SimTimeNs>(r[0]) <= time_ns[vehicle])
                    floors[vehicle] = {r[1], r[2]};
                });
  return floors;
}

/// Position at `time_ns` on the Euler path: x_k + v_k (t - t_k) from the last step before.
double position_at(const std::vector<Row>& rows, SimTimeNs time_ns) {
  const Row* last = &rows.front();
  for (const Row& r : rows) {
    if (r.time_ns > time_ns) break;
    last = &r;
  }
  return last->position_m + last->velocity_mps * to_seconds(time_ns - last->time_ns);
}

VehicleSummary summarize_vehicle(const std::vector<Row>& rows, const Scenario& scenario,
                                 std::size_t vehicle, std::pair<double, double> floor_at_cutoff) {
  VehicleSummary out;
  const SimTimeNs cutoff = scenario.drive_of(vehicle).cutoff_ns;
  out.power_off_time_s = to_seconds(cutoff);
  const double start_m = rows.front().position_m;
  const Row* last_powered = &rows.front();
  for (const Row& r : rows) {
    if (r.time_ns > cutoff) break;
    out.top_speed_mps = std::max(out.top_speed_mps, r.velocity_mps);
    if (r.time_ns < cutoff) last_powered = &r;
  }
  out.steady_state_forces_n.tractive = last_powered->tractive_n;
  out.steady_state_forces_n.rolling = last_powered->rolling_n;
  out.steady_state_forces_n.grade = last_powered->grade_n;

  // A run that ends before the cut-off was powered to its end: nothing decelerated.
  const double cutoff_position_m = position_at(rows, std::min(cutoff, rows.back().time_ns));
  const double cutoff_speed_mps = [&] {
    const Row* last = &rows.front();
    for (const Row& r : rows) {
      if (r.time_ns > cutoff) break;
      last = &r;
    }
    return last->velocity_mps;
  }();
  out.cruise_start_s = out.power_off_time_s;
  double cruise_start_m = cutoff_position_m;
  for (const Row& r : rows) {
    if (r.time_ns > cutoff) break;
    if (out.top_speed_mps > 0.0 &&
        r.velocity_mps >= scenario.analysis.cruise_speed_fraction * out.top_speed_mps) {
      out.cruise_start_s = to_seconds(r.time_ns);
      cruise_start_m = r.position_m;
      break;
    }
  }
  out.distance_m.acceleration = cruise_start_m - start_m;
  out.distance_m.cruising = cutoff_position_m - cruise_start_m;

  // The stop: the first step after cut-off that ends at rest; it happened v_k / -a_k into it.
  double rest_position_m = rows.back().position_m;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const Row& r = rows[k];
    if (r.time_ns < cutoff || r.velocity_mps <= 0.0 || rows[k + 1].velocity_mps != 0.0) continue;
    const double into_step_s =
        r.acceleration_mps2 < 0.0 ? r.velocity_mps / -r.acceleration_mps2 : 0.0;
    out.deceleration_time_s = to_seconds(r.time_ns - cutoff) + into_step_s;
    rest_position_m = rows[k + 1].position_m;
    break;
  }
  out.distance_m.deceleration = rest_position_m - cutoff_position_m;
  out.distance_m.total = rest_position_m - start_m;
  const auto [slope_rad, rolling_coefficient] = floor_at_cutoff;
  // g as the vehicle component resolved it (its parameters, as an exec: program gets them).
  const ComponentConfig* vehicle_component = scenario.first_of_kind("vehicle");
  const double gravity_mps2 = vehicle_component == nullptr
                                  ? 9.81
                                  : nlohmann::json::parse(vehicle_component->setup->parameters_json)
                                        .value("gravity_mps2", 9.81);
  const double rolling_deceleration = rolling_coefficient * gravity_mps2 * std::cos(slope_rad);
  out.deceleration_time_paper_convention_s =
      rows.back().time_ns < cutoff ? std::numeric_limits<double>::quiet_NaN()
      : rolling_deceleration > 0.0 ? cutoff_speed_mps / rolling_deceleration
                                   : 0.0;
  return out;
}

}  // namespace

RunSummary summarize_recording(const std::string& db_path, const Scenario& scenario) {
  const Recording db(db_path);
  RunSummary summary;
  summary.scenario = scenario.name;
  SimTimeNs final_time_ns = 0;
  long long steps = 0;
  const bool has_vehicle = scenario.first_of_kind("vehicle") != nullptr;
  if (has_vehicle) {
    VehicleIndex vehicles(scenario.vehicle_ids);
    std::vector<SimTimeNs> cutoff_ns;
    for (std::size_t i = 0; i < scenario.vehicle_ids.size(); ++i)
      cutoff_ns.push_back(scenario.drive_of(i).cutoff_ns);
    const std::vector<std::vector<Row>> rows = vehicle_rows(db, vehicles);
    const std::vector<std::pair<double, double>> floors = floors_at(db, vehicles, cutoff_ns);
    for (std::size_t i = 0; i < scenario.vehicle_ids.size(); ++i) {
      const std::string& id = scenario.vehicle_ids[i];
      if (rows[i].empty()) throw std::runtime_error(db_path + ": vehicle_state: no rows for " + id);
      steps = std::max(steps, static_cast<long long>(rows[i].size()));
      final_time_ns = std::max(final_time_ns, rows[i].back().time_ns);
      summary.vehicles[id] = summarize_vehicle(rows[i], scenario, i, floors[i]);
    }
  } else {
    // No vehicle (a generic co-simulation): the run's steps are those of its shortest
    // period, up to where it ended.
    SimTimeNs shortest = 0;
    for (const ComponentConfig& c : scenario.components)
      if (shortest == 0 || c.period_ns < shortest) shortest = c.period_ns;
    final_time_ns = std::stoll(db.metadata("final_time_ns", "0"));
    steps = shortest > 0 ? final_time_ns / shortest + 1 : 0;
  }
  summary.steps = steps;
  summary.sim_time_s = to_seconds(final_time_ns);
  return summary;
}

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json vehicles = nlohmann::json::object();
  for (const auto& [id, v] : s.vehicles) {
    vehicles[id] = {
        {"top_speed_mps", v.top_speed_mps},
        {"cruise_start_s", v.cruise_start_s},
        {"distance_m",
         {{"acceleration", v.distance_m.acceleration},
          {"cruising", v.distance_m.cruising},
          {"deceleration", v.distance_m.deceleration},
          {"total", v.distance_m.total}}},
        {"power_off_time_s", v.power_off_time_s},
        {"deceleration_time_s",
         v.deceleration_time_s ? nlohmann::json(*v.deceleration_time_s) : nlohmann::json()},
        {"deceleration_time_paper_convention_s", v.deceleration_time_paper_convention_s},
        {"steady_state_forces_n",
         {{"tractive", v.steady_state_forces_n.tractive},
          {"rolling", v.steady_state_forces_n.rolling},
          {"grade", v.steady_state_forces_n.grade}}},
    };
  }
  return {{"scenario", s.scenario},
          {"mode", s.mode},
          {"steps", s.steps},
          {"sim_time_s", s.sim_time_s},
          {"wall_time_s", s.wall_time_s},
          {"attempts", s.attempts},
          {"vehicles", vehicles}};
}

}  // namespace cosim
