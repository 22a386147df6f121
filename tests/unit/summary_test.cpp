// run.db and its summary: the Recorder's keys and end, and summarize_recording over runs
// of the real participants on the paper's three floors (Table 2, sections 5.1-5.3).
#include "cosim/summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sqlite3.h>

#include <set>
#include <string>

#include "cosim/recorder.hpp"
#include "test_helpers.hpp"

namespace cosim {
namespace {

using namespace cosim::test;

/// Runs a paper floor with the real participants, records it to `db_path` and summarises it.
VehicleSummary run_and_summarize(const std::string& floor, const std::string& db_path,
                                 RunSummary* whole = nullptr) {
  const Scenario scenario = paper_scenario(floor);
  {
    Recorder recorder(db_path, scenario, "in-process");
    CoSimulation sim(scenario, &recorder);
    const SimTimeNs end =
        sim.run({CoSimulation::kVehicle, CoSimulation::kMotor, CoSimulation::kTerrain});
    EXPECT_TRUE(sim.runners[CoSimulation::kVehicle].finished_early()) << floor;
    recorder.finish(end, "completed");
  }
  RunSummary summary = summarize_recording(db_path, scenario);
  if (whole != nullptr) *whole = summary;
  return summary.vehicles.at("ev1");
}

/// The number of rows of `table` (0 when the query fails).
long long row_count(const std::string& db_path, const std::string& table,
                    const std::string& where = "") {
  sqlite3* db = nullptr;
  long long count = 0;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    const std::string sql =
        "SELECT COUNT(*) FROM " + table + (where.empty() ? "" : " WHERE " + where);
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW) {
      count = sqlite3_column_int64(s, 0);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return count;
}

VehicleState vehicle_sample(Step step, double position_m) {
  VehicleState s;
  s.step(static_cast<std::uint64_t>(step));
  s.sim_time_ns(step * 200'000'000);
  s.vehicle_id("ev1");
  s.position_m(position_m);
  return s;
}

/// Distance of eq. 20 while eq. 19 decelerates from `v` at mu g in steps of `h`, the last
/// step cut where the speed reaches 0.
double euler_coasting_distance(double v, double h) {
  const double deceleration = kRolling * kGravity;
  double distance = 0.0;
  for (; v - deceleration * h > 0.0; v -= deceleration * h) distance += v * h;
  return distance + v * (v / deceleration);
}

std::set<std::string> keys_of(const nlohmann::json& object) {
  std::set<std::string> keys;
  for (const auto& item : object.items()) keys.insert(item.key());
  return keys;
}

// ---------------------------------------------------------------------------------------
// Recorder.

TEST(Recorder, RefusesASecondSampleForTheSameStepAndVehicle) {
  TempDir dir;
  const std::string db = dir.file("run.db");
  const Scenario scenario = paper_scenario("flat");
  {
    Recorder recorder(db, scenario, "in-process");
    EXPECT_TRUE(recorder.record(vehicle_sample(0, 0.0)));
    EXPECT_TRUE(recorder.record(vehicle_sample(1, 0.1)));
    EXPECT_FALSE(recorder.record(vehicle_sample(1, 0.2)));
    VehicleState other = vehicle_sample(1, 0.3);
    other.vehicle_id("ev2");
    EXPECT_TRUE(recorder.record(other));  // another vehicle at the same step is fine
    recorder.finish(200'000'000, "completed");
  }
  EXPECT_EQ(row_count(db, "vehicle_state"), 3);
  EXPECT_EQ(row_count(db, "vehicle_state", "step = 1 AND vehicle_id = 'ev1' AND position_m = 0.1"),
            1);
}

TEST(Recorder, FinishRemovesRowsPastTheFinalTime) {
  TempDir dir;
  const std::string db = dir.file("run.db");
  const Scenario scenario = paper_scenario("flat");
  {
    Recorder recorder(db, scenario, "in-process");
    for (Step n = 0; n < 6; ++n) recorder.record(vehicle_sample(n, 0.1 * static_cast<double>(n)));
    recorder.finish(3 * 200'000'000, "completed");
  }
  EXPECT_EQ(row_count(db, "vehicle_state"), 4);
  EXPECT_EQ(row_count(db, "vehicle_state", "sim_time_ns > 600000000"), 0);
  EXPECT_EQ(row_count(db, "metadata", "key = 'outcome' AND value = 'completed'"), 1);
  EXPECT_EQ(row_count(db, "metadata", "key = 'final_time_ns' AND value = '600000000'"), 1);
}

// ---------------------------------------------------------------------------------------
// summarize_recording on the paper's floors.

TEST(RunSummary, FlatFloorMatchesSection51AndTable2) {
  TempDir dir;
  const VehicleSummary s = run_and_summarize("flat", dir.file("run.db"));
  EXPECT_NEAR(s.top_speed_mps, 1.0132, 1e-3);  // eq. 22 at a = 0
  const double powered_m = s.distance_m.acceleration + s.distance_m.cruising;
  EXPECT_NEAR(powered_m, 9.12, 0.01 * 9.12);  // Table 2: 4.25 + 4.87 m
  EXPECT_GT(s.distance_m.acceleration, 0.0);
  EXPECT_GT(s.distance_m.cruising, 0.0);
  EXPECT_DOUBLE_EQ(s.power_off_time_s, 10.0);
  // Section 5.1: 0.76 s to stop, located inside the step (v / (mu g)).
  ASSERT_TRUE(s.deceleration_time_s.has_value());
  EXPECT_NEAR(*s.deceleration_time_s, 0.76, 0.01 * 0.76);
  EXPECT_NEAR(*s.deceleration_time_s, s.top_speed_mps / (kRolling * kGravity), 1e-3);
  // Coasting at mu g from the cut-off speed along eq. 19-20 (Euler's path, which lies a
  // little beyond the exact v^2 / (2 mu g)).
  EXPECT_NEAR(s.distance_m.deceleration, euler_coasting_distance(s.top_speed_mps, 0.2), 1e-9);
  EXPECT_NEAR(s.distance_m.total, powered_m + s.distance_m.deceleration, 1e-12);
  // At top speed the tractive force equals the rolling resistance, 1.6 N (Figure 3).
  EXPECT_NEAR(s.steady_state_forces_n.tractive, 1.6, 0.05);
  EXPECT_NEAR(s.steady_state_forces_n.rolling, 1.6, 0.05);
  EXPECT_EQ(s.steady_state_forces_n.grade, 0.0);
}

TEST(RunSummary, ARunThatEndsBeforeTheCutOffWasPoweredToItsEnd) {
  TempDir dir;
  const std::string db = dir.file("run.db");
  Scenario scenario = paper_scenario("flat");
  scenario.end.max_time_ns = 4 * kNanosPerSecond;  // the cut-off is at 10 s
  scenario.end.stop_when_at_rest = false;
  {
    Recorder recorder(db, scenario, "in-process");
    CoSimulation sim(scenario, &recorder);
    const SimTimeNs end =
        sim.run({CoSimulation::kVehicle, CoSimulation::kMotor, CoSimulation::kTerrain});
    recorder.finish(end, "completed");
  }
  const VehicleSummary s = summarize_recording(db, scenario).vehicles.at("ev1");
  EXPECT_EQ(s.distance_m.deceleration, 0.0);
  EXPECT_FALSE(s.deceleration_time_s.has_value());
  EXPECT_TRUE(std::isnan(s.deceleration_time_paper_convention_s));
  EXPECT_DOUBLE_EQ(s.distance_m.acceleration + s.distance_m.cruising, s.distance_m.total);
}

TEST(RunSummary, UpslopeSteadyStateForcesMatchSection52) {
  // Tractive 2.2 N balanced by rolling resistance 1.6 N and grade resistance 0.6 N.
  TempDir dir;
  const VehicleSummary s = run_and_summarize("upslope", dir.file("run.db"));
  EXPECT_NEAR(s.top_speed_mps, top_speed(kSlopeRad), 1e-3);
  EXPECT_NEAR(s.steady_state_forces_n.tractive, 2.2, 0.05);
  EXPECT_NEAR(s.steady_state_forces_n.rolling, 1.6, 0.05);
  EXPECT_NEAR(s.steady_state_forces_n.grade, 0.6, 0.05);
  ASSERT_TRUE(s.deceleration_time_s.has_value());
  EXPECT_NEAR(*s.deceleration_time_s,
              s.top_speed_mps /
                  (kRolling * kGravity * std::cos(kSlopeRad) + kGravity * std::sin(kSlopeRad)),
              1e-3);
}

TEST(RunSummary, DownslopeMatchesSection53) {
  // Tractive 1.0 N; grade 0.6 N in favour; the paper's 1.1524 s is v / (mu g cos phi).
  TempDir dir;
  const VehicleSummary s = run_and_summarize("downslope", dir.file("run.db"));
  EXPECT_NEAR(s.top_speed_mps, top_speed(-kSlopeRad), 1e-3);
  EXPECT_NEAR(s.steady_state_forces_n.tractive, 1.0, 0.05);
  EXPECT_NEAR(s.steady_state_forces_n.rolling, 1.6, 0.05);
  EXPECT_NEAR(s.steady_state_forces_n.grade, -0.6, 0.05);
  EXPECT_NEAR(s.deceleration_time_paper_convention_s, 1.1524, 0.01 * 1.1524);
  ASSERT_TRUE(s.deceleration_time_s.has_value());
  EXPECT_NEAR(*s.deceleration_time_s,
              s.top_speed_mps /
                  (kRolling * kGravity * std::cos(kSlopeRad) - kGravity * std::sin(kSlopeRad)),
              1e-3);
}

TEST(RunSummary, JsonHasTheContractKeys) {
  TempDir dir;
  RunSummary summary;
  run_and_summarize("flat", dir.file("run.db"), &summary);
  const nlohmann::json j = to_json(summary);
  EXPECT_EQ(keys_of(j), (std::set<std::string>{"scenario", "mode", "steps", "sim_time_s",
                                               "wall_time_s", "attempts", "vehicles"}));
  EXPECT_EQ(j["attempts"], 1);
  EXPECT_EQ(j["scenario"], "paper-flat");
  EXPECT_EQ(j["steps"], summary.steps);
  EXPECT_GT(summary.steps, 50);
  EXPECT_EQ(keys_of(j["vehicles"]), std::set<std::string>{"ev1"});
  const nlohmann::json& v = j["vehicles"]["ev1"];
  for (const char* key : {"top_speed_mps", "power_off_time_s", "deceleration_time_s",
                          "deceleration_time_paper_convention_s"}) {
    ASSERT_TRUE(v.contains(key)) << key;
    EXPECT_TRUE(v[key].is_number()) << key;
  }
  EXPECT_EQ(keys_of(v["distance_m"]),
            (std::set<std::string>{"acceleration", "cruising", "deceleration", "total"}));
  EXPECT_EQ(keys_of(v["steady_state_forces_n"]),
            (std::set<std::string>{"tractive", "rolling", "grade"}));
  for (const auto& item : v["distance_m"].items()) EXPECT_TRUE(item.value().is_number());
  for (const auto& item : v["steady_state_forces_n"].items()) EXPECT_TRUE(item.value().is_number());
}

}  // namespace
}  // namespace cosim
