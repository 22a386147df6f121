// Components of registered kinds (battery, speed_controller, position_sensor) beside the
// paper's system, each its own process: distributed equals in-process bit for bit, their
// tables hold one column per port with the units in the recording, and what they compute
// follows from what they read.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

constexpr const char* kObserved = "configs/examples/observed_flat.yaml";
const std::vector<std::string> kAddedTables{"camera_state", "cruise_state", "pack_state"};

/// The folder of one in-process run of `scenario` (a path in the source tree), made once
/// per test binary and shared by the tests that read it.
const std::string& in_process_of(const std::string& scenario) {
  static std::map<std::string, std::string> runs;
  auto [it, fresh] = runs.try_emplace(scenario);
  if (fresh) {
    it->second = fresh_dir("in-process-" + fs::path(scenario).stem().string());
    const ProcessResult r =
        run_cosim({"run", source_path(scenario), "--out", it->second, "--mode", "in-process"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return it->second;
}

const std::string& in_process_run() { return in_process_of(kObserved); }

/// configs/examples/observed_flat.yaml's text.
std::string observed_text() { return read_text(source_path(kObserved)); }

/// Every table of `db` (the paper's and the added components') is the in-process run's.
void expect_like_in_process(const std::string& db) {
  const std::string reference = in_process_run() + "/run.db";
  expect_tables_identical(db, reference, 50);
  expect_tables_identical(db, reference, 50, kAddedTables);
}

TEST(Components, ADistributedRunWithAddedComponentsIsBitIdenticalToInProcess) {
  const std::string distributed = fresh_dir("components-distributed");
  const ProcessResult r =
      run_cosim({"run", source_path(kObserved), "--out", distributed, "--domain", "190"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_like_in_process(distributed + "/run.db");
}

TEST(Components, ObserversLeaveThePapersTablesAsTheyAre) {
  const std::string plain = fresh_dir("components-plain");
  ASSERT_EQ(run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out", plain, "--mode",
                       "in-process"})
                .exit_code,
            0);
  expect_tables_identical(in_process_run() + "/run.db", plain + "/run.db", 50);
}

TEST(Components, TheCameraSamplesThePositionEvery50MsWithinItsNoise) {
  const std::string db = in_process_run() + "/run.db";
  // camera step k at t = k x 50 ms reads the vehicle's step floor(k / 4) (200 ms, held).
  const auto rows = query_rows(
      db,
      "SELECT c.step, c.measured_position_m, k.position_m FROM camera_state c JOIN "
      "vehicle_kinematics k ON k.step = c.step / 4 AND k.vehicle_id = c.vehicle_id ORDER BY "
      "c.step");
  ASSERT_GT(rows.size(), 200u);
  double largest_error_m = 0.0;
  for (const auto& row : rows) {
    largest_error_m = std::max(largest_error_m, std::abs(row[1] - row[2]));
    // Quantised to 1 mm.
    EXPECT_NEAR(row[1] * 1000.0, std::round(row[1] * 1000.0), 1e-6) << "step " << row[0];
  }
  EXPECT_LT(largest_error_m, 5 * 0.002 + 0.0005);  // 5 sigma plus half a pixel
  EXPECT_GT(largest_error_m, 0.0);                 // there is noise
}

TEST(Components, ThePacksChargeFallsByTheRecordedCurrentTimesTheStep) {
  const std::string db = in_process_run() + "/run.db";
  const auto rows = query_rows(
      db, "SELECT step, soc, current_a, terminal_voltage_v FROM pack_state ORDER BY step");
  ASSERT_GT(rows.size(), 50u);
  constexpr double kStepS = 0.2;
  constexpr double kCapacityAh = 2.0;
  double expected_soc = 0.9;
  double drawn_as = 0.0;
  for (const auto& row : rows) {
    EXPECT_NEAR(row[1], expected_soc, 1e-9 * expected_soc) << "step " << row[0];
    drawn_as += row[2] * kStepS;
    expected_soc -= row[2] * kStepS / (3600.0 * kCapacityAh);
  }
  EXPECT_GT(drawn_as, 1.0);  // the motor drew current: there was something to integrate
  // The pack's current is the motor's, step for step.
  const auto pairs = query_rows(
      db, "SELECT p.current_a, m.current_a FROM pack_state p JOIN motor_state m USING (step)");
  ASSERT_EQ(pairs.size(), rows.size());
  for (const auto& p : pairs) EXPECT_EQ(p[0], p[1]);
}

TEST(Components, TheRecordingNamesEveryPortAndItsUnit) {
  const std::string db = in_process_run() + "/run.db";
  EXPECT_EQ(query_integer(db, "SELECT COUNT(*) FROM columns WHERE topic = 'pack_state'", -1), 7);
  const auto units = query_rows(
      db,
      "SELECT unit = 'V', unit = 'A' FROM columns WHERE topic = 'pack_state' AND name IN "
      "('terminal_voltage_v') UNION ALL SELECT unit = 'V', unit = 'A' FROM columns WHERE "
      "topic = 'pack_state' AND name = 'current_a'");
  ASSERT_EQ(units.size(), 2u);
  EXPECT_EQ(units[0][0], 1.0);  // terminal_voltage_v in V
  EXPECT_EQ(units[1][1], 1.0);  // current_a in A
  EXPECT_EQ(query_integer(db,
                          "SELECT COUNT(*) FROM topics WHERE topic = 'camera_state' AND "
                          "type_name = 'cosim::SignalSample' AND writer = 'camera' AND "
                          "period_ns = 50000000",
                          -1),
            1);
  // The paper's tables keep their IDL types.
  EXPECT_EQ(query_integer(db,
                          "SELECT COUNT(*) FROM topics WHERE topic = 'motor_state' AND type_name "
                          "= 'cosim::MotorState'",
                          -1),
            1);
}

// ---------------------------------------------------------------------------------------
// configs/examples/camera_cruise.yaml: the added components drive the paper's system. The
// camera feeds the controller, whose duty cycle drives the dynamic motor, which the pack
// supplies.

constexpr const char* kCameraCruise = "configs/examples/camera_cruise.yaml";
const std::vector<std::string> kCruiseTables{"vehicle_kinematics", "vehicle_state", "motor_state",
                                             "motor_supply",       "terrain_state", "pack_state",
                                             "camera_state",       "cruise_state"};

const std::string& camera_cruise_in_process() { return in_process_of(kCameraCruise); }

TEST(CameraCruise, DistributedIsBitIdenticalToInProcess) {
  const std::string distributed = fresh_dir("camera-cruise-distributed");
  const ProcessResult r =
      run_cosim({"run", source_path(kCameraCruise), "--out", distributed, "--domain", "195"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_tables_identical(distributed + "/run.db", camera_cruise_in_process() + "/run.db", 400,
                          kCruiseTables);
}

TEST(CameraCruise, TheControllerHoldsTheTargetSpeedWithinTwoPercentFromFiveSeconds) {
  const auto rows = query_rows(camera_cruise_in_process() + "/run.db",
                               "SELECT sim_time_ns, velocity_mps FROM vehicle_state ORDER BY step");
  std::size_t held = 0;
  for (const auto& row : rows) {
    if (row[0] < 5e9) continue;
    EXPECT_NEAR(row[1], 0.4, 0.02 * 0.4) << "at " << row[0] * 1e-9 << " s";
    ++held;
  }
  EXPECT_EQ(held, 1501u);  // 5 s to 20 s at 10 ms
  // It got there by control: the duty cycle moved, and stayed below full.
  const auto duty = query_rows(camera_cruise_in_process() + "/run.db",
                               "SELECT MIN(duty), MAX(duty) FROM "
                               "cruise_state WHERE sim_time_ns >= 5e9");
  ASSERT_EQ(duty.size(), 1u);
  EXPECT_LT(duty[0][0], duty[0][1]);
  EXPECT_LT(duty[0][1], 1.0);
}

TEST(CameraCruise, TheChargeFallsByTheRecordedCurrentTimesTheStepOverTheCapacity) {
  const auto rows = query_rows(camera_cruise_in_process() + "/run.db",
                               "SELECT step, soc, current_a, empty FROM pack_state ORDER BY step");
  ASSERT_EQ(rows.size(), 20001u);
  constexpr double kStepS = 0.001;
  constexpr double kCapacityAh = 1.0;
  double drawn_as = 0.0;  // sum of I dt over the steps before the last
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) drawn_as += rows[k][2] * kStepS;
  const double expected_drop = drawn_as / (3600.0 * kCapacityAh);
  const double drop = rows.front()[1] - rows.back()[1];
  ASSERT_GT(expected_drop, 1e-3);  // the pack did work
  EXPECT_NEAR(drop, expected_drop, 1e-9 * expected_drop);
  for (const auto& row : rows) ASSERT_EQ(row[3], 0.0) << "empty at step " << row[0];
}

TEST(CameraCruise, ThePacksPowerIsTheMotorsElectricalInputAtEveryStep) {
  // V_terminal x I_pack = (duty x V_terminal) x i_armature, step by step.
  const auto rows = query_rows(
      camera_cruise_in_process() + "/run.db",
      "SELECT p.step, p.terminal_voltage_v * p.current_a, m.voltage_v * m.current_a, "
      "s.supply_current_a, p.current_a FROM pack_state p JOIN motor_state m ON m.step = p.step "
      "AND m.vehicle_id = p.vehicle_id JOIN motor_supply s ON s.step = p.step AND "
      "s.vehicle_id = p.vehicle_id ORDER BY p.step");
  ASSERT_EQ(rows.size(), 20001u);
  std::size_t powered = 0;
  for (const auto& row : rows) {
    EXPECT_EQ(row[3], row[4]) << "step " << row[0];  // the pack draws what the motor reports
    EXPECT_NEAR(row[1], row[2], 1e-9 * std::abs(row[2])) << "step " << row[0];
    if (row[2] > 0.1) ++powered;
  }
  EXPECT_GT(powered, 15000u);
}

// ---------------------------------------------------------------------------------------
// configs/examples/dual_motor.yaml: two motors of half Table 1's force each drive the
// paper's flat-floor vehicle.

constexpr const char* kDualMotor = "configs/examples/dual_motor.yaml";
const std::vector<std::string> kDualTables{"vehicle_kinematics", "vehicle_state",
                                           "motor_left_state", "motor_right_state",
                                           "terrain_state"};

const std::string& dual_motor_in_process() { return in_process_of(kDualMotor); }

TEST(DualMotor, TwoHalfMotorsGiveTheSingleMotorVehicleWithin1e12) {
  const std::string single = fresh_dir("dual-motor-single");
  ASSERT_EQ(run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out", single, "--mode",
                       "in-process"})
                .exit_code,
            0);
  for (const char* table : {"vehicle_kinematics", "vehicle_state", "terrain_state"}) {
    const std::string columns = std::string(table) == "terrain_state"
                                    ? "slope_rad, rolling_coefficient"
                                : std::string(table) == "vehicle_kinematics"
                                    ? "position_m, velocity_mps, shaft_speed_radps"
                                    : "position_m, velocity_mps, acceleration_mps2, "
                                      "tractive_force_n, rolling_resistance_n, "
                                      "grade_resistance_n, aero_drag_n, inertia_force_n";
    const std::string sql = "SELECT step, " + columns + " FROM " + table + " ORDER BY step";
    const auto two = query_rows(dual_motor_in_process() + "/run.db", sql);
    const auto one = query_rows(single + "/run.db", sql);
    ASSERT_GT(one.size(), 40u) << table;
    ASSERT_EQ(two.size(), one.size()) << table;
    for (std::size_t r = 0; r < one.size(); ++r)
      for (std::size_t c = 0; c < one[r].size(); ++c)
        EXPECT_NEAR(two[r][c], one[r][c], 1e-12 * std::max(1.0, std::abs(one[r][c])))
            << table << " row " << r << " column " << c;
  }
  // Each motor gives half the single motor's torque and current.
  const auto whole = query_rows(single + "/run.db",
                                "SELECT step, shaft_torque_nm, current_a FROM motor_state ORDER "
                                "BY step");
  for (const char* motor : {"motor_left_state", "motor_right_state"}) {
    const auto half = query_rows(
        dual_motor_in_process() + "/run.db",
        std::string("SELECT step, shaft_torque_nm, current_a FROM ") + motor + " ORDER BY step");
    ASSERT_EQ(half.size(), whole.size()) << motor;
    for (std::size_t r = 0; r < whole.size(); ++r) {
      EXPECT_NEAR(2 * half[r][1], whole[r][1], 1e-12 * std::abs(whole[r][1])) << motor << r;
      EXPECT_NEAR(2 * half[r][2], whole[r][2], 1e-12 * std::abs(whole[r][2])) << motor << r;
    }
  }
}

/// Each table of the dual-motor run at `db` is the in-process run's, bit for bit.
void expect_dual_like_in_process(const std::string& db) {
  expect_tables_identical(db, dual_motor_in_process() + "/run.db", 40, kDualTables);
}

TEST(DualMotor, EachMotorIsItsOwnProcessAndTheRunIsBitIdenticalToInProcess) {
  const std::string out = fresh_dir("dual-motor-distributed");
  const ProcessResult r =
      run_cosim({"run", source_path(kDualMotor), "--out", out, "--domain", "196"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_dual_like_in_process(out + "/run.db");
}

TEST(DualMotor, BatchedSamplesTravelOnEachMotorsOwnBatchTopic) {
  const std::string dir = fresh_dir("dual-motor-batched");
  const std::string text = read_text(source_path(kDualMotor));
  std::ofstream(dir + "/batched.yaml") << text << "\nnetwork: { samples: batched }\n";
  const ProcessResult r =
      run_cosim({"run", dir + "/batched.yaml", "--out", dir + "/out", "--domain", "197"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_dual_like_in_process(dir + "/out/run.db");
}

TEST(DualMotor, EchoPrintsASecondMotorsTypedTopicByItsName) {
  const std::string dir = fresh_dir("dual-motor-echo");
  const std::string scenario = source_path(kDualMotor);
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", scenario, "--out", dir, "--domain", "131", "--realtime-factor", "2"});
  const ProcessResult echoed =
      run_cosim({"echo", "motor_right_state", "--domain", "131", "--scenario", scenario, "--count",
                 "5", "--seconds", "30"});
  const ProcessResult finished = run.wait();
  ASSERT_EQ(echoed.exit_code, 0) << echoed.err;
  ASSERT_EQ(finished.exit_code, 0) << finished.err;
  const auto recorded = table_bits(dir + "/run.db", "motor_right_state");
  ASSERT_GT(recorded.size(), 40u);
  std::stringstream lines(echoed.out);
  int compared = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::ordered_json::parse(line);
    std::vector<std::string> row;
    for (const auto& [key, value] : j.items()) row.push_back(json_cell_bits(value));
    EXPECT_TRUE(j.contains("shaft_torque_nm")) << line;
    EXPECT_NE(std::find(recorded.begin(), recorded.end(), row), recorded.end()) << line;
    ++compared;
  }
  EXPECT_EQ(compared, 5) << echoed.out;
}

TEST(Components, AnExecProgramThatCannotRunIsNamedBeforeAnythingStarts) {
  // Not found in PATH, and a file that is not executable: one line naming the component's
  // exec key and the program, exit code 2, nothing started, no recording.
  const std::string dir = fresh_dir("components-exec-missing");
  std::ofstream(dir + "/not-a-program") << "plain text\n";
  for (const auto& [command, problem] : std::vector<std::pair<std::string, std::string>>{
           {"no-such-camera-program {params_json}", "`no-such-camera-program`: not found in PATH"},
           {"./not-a-program {domain}", "not-a-program`: not an executable file"}}) {
    std::string text = read_text(source_path("tests/fixtures/camera_flat.yaml"));
    const std::string camera = "  camera:\n    kind: position_sensor\n";
    ASSERT_NE(text.find(camera), std::string::npos);
    text.replace(text.find(camera), camera.size(),
                 camera + "    implementation: exec\n    exec: \"" + command + "\"\n");
    const std::string scenario = dir + "/exec.yaml";
    std::ofstream(scenario) << text;
    const ProcessResult r = run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "132"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(scenario + ": components.camera.exec: cannot run "), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out/run.db"));
  }
}

TEST(Components, AnExecComponentIsGivenItsResolvedParametersAndMatchesTheBuiltinOne) {
  const std::string dir = fresh_dir("components-exec");
  // The program the launcher starts: it keeps its parameters, then becomes cosim-component.
  const std::string wrapper = dir + "/wrap.sh";
  std::ofstream(wrapper) << "#!/bin/sh\nprintf '%s' \"$1\" > \"$(dirname \"$0\")/params.json\"\n"
                            "shift\nexec \"$@\"\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  std::string scenario = observed_text();
  const std::string kind = "    kind: position_sensor\n";
  const auto at = scenario.find(kind);
  ASSERT_NE(at, std::string::npos);
  scenario.insert(at + kind.size(),
                  "    exec: \"./wrap.sh {params_json} {bindir}/cosim-component --scenario "
                  "{scenario} --domain {domain} --run-id {run_id} --component {name}\"\n");
  const std::string path = dir + "/exec.yaml";
  std::ofstream(path) << scenario;

  const ProcessResult r = run_cosim({"run", path, "--out", dir + "/out", "--domain", "191"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string reference = in_process_run() + "/run.db";
  const auto rows = table_bits(dir + "/out/run.db", "camera_state");
  ASSERT_GT(rows.size(), 200u);
  EXPECT_EQ(rows, table_bits(reference, "camera_state"));

  std::ifstream params_file(dir + "/params.json");
  ASSERT_TRUE(params_file.good());
  const nlohmann::json params = nlohmann::json::parse(params_file);
  EXPECT_EQ(params.at("noise_std_m").get<double>(), 0.002);
  EXPECT_EQ(params.at("resolution_m").get<double>(), 0.001);
  EXPECT_EQ(params.at("seed").get<unsigned long long>(), 7u);
  EXPECT_EQ(params.at("initial_speed_mps").get<double>(), 0.0);  // a default, resolved
}

TEST(Components, InABatchedRunTheirSamplesStillTravelPerVehicleAndMatchInProcess) {
  const std::string dir = fresh_dir("components-batched");
  const std::string path = dir + "/batched.yaml";
  std::ofstream(path) << observed_text() << "\nnetwork: { samples: batched }\n";
  const ProcessResult r = run_cosim({"run", path, "--out", dir + "/out", "--domain", "192"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_like_in_process(dir + "/out/run.db");
}

/// v_top = (F_max - mu_r m g) r / K_m: the quasi-static motor's line (eq. 6) against
/// rolling resistance (eq. 7) on a flat floor.
double flat_top_speed_mps(double mass_kg) {
  return (2.8 - 0.136 * mass_kg * 9.81) * 0.024 / 0.0284;
}

TEST(Fleet, VehiclesOfDifferentMassesEachReachTheirClosedFormTopSpeed) {
  const std::string in_process = fresh_dir("fleet-in-process");
  const std::string distributed = fresh_dir("fleet-distributed");
  const std::string scenario = source_path("configs/examples/fleet_masses.yaml");
  ASSERT_EQ(run_cosim({"run", scenario, "--out", in_process, "--mode", "in-process"}).exit_code, 0);
  const ProcessResult r = run_cosim({"run", scenario, "--out", distributed, "--domain", "193"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_tables_identical(distributed + "/run.db", in_process + "/run.db", 100);

  std::ifstream summary_file(distributed + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  const std::vector<std::pair<std::string, double>> masses{
      {"ev1", 1.2}, {"light", 0.8}, {"heavy", 2.0}};
  std::vector<double> top_speeds;
  for (const auto& [id, mass_kg] : masses) {
    const double top = summary.at("vehicles").at(id).at("top_speed_mps").get<double>();
    // Within 1 %: after 8 to 10 s the speed is within e^(-8 / tau) of its limit (tau <= 1.7 s).
    EXPECT_NEAR(top, flat_top_speed_mps(mass_kg), 0.01 * flat_top_speed_mps(mass_kg)) << id;
    top_speeds.push_back(top);
  }
  EXPECT_GT(top_speeds[1], top_speeds[0]);  // lighter is faster
  EXPECT_GT(top_speeds[0], top_speeds[2]);
  // The heavy vehicle's own cut-off (8 s) and initial speed.
  EXPECT_EQ(summary.at("vehicles").at("heavy").at("power_off_time_s").get<double>(), 8.0);
  EXPECT_EQ(
      query_integer(distributed + "/run.db",
                    "SELECT COUNT(*) FROM vehicle_state WHERE vehicle_id = 'heavy' AND step = "
                    "0 AND velocity_mps = 0.05",
                    -1),
      1);
}

TEST(Components, EchoPrintsAComponentsSamplesUnderItsPortNames) {
  const std::string dir = fresh_dir("components-echo");
  const std::string scenario = source_path(kObserved);
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", scenario, "--out", dir, "--domain", "194", "--realtime-factor", "2"});
  const ProcessResult echoed = run_cosim({"echo", "camera_state", "--domain", "194", "--scenario",
                                          scenario, "--count", "5", "--seconds", "30"});
  const ProcessResult finished = run.wait();
  ASSERT_EQ(echoed.exit_code, 0) << echoed.err;
  ASSERT_EQ(finished.exit_code, 0) << finished.err;
  const auto recorded = table_bits(dir + "/run.db", "camera_state");
  ASSERT_GT(recorded.size(), 200u);
  std::stringstream lines(echoed.out);
  int compared = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::ordered_json::parse(line);
    std::vector<std::string> keys, row;
    for (const auto& [key, value] : j.items()) {
      keys.push_back(key);
      row.push_back(json_cell_bits(value));
    }
    EXPECT_EQ(keys, (std::vector<std::string>{"step", "sim_time_ns", "vehicle_id",
                                              "measured_position_m", "estimated_speed_mps"}));
    EXPECT_NE(std::find(recorded.begin(), recorded.end(), row), recorded.end()) << line;
    ++compared;
  }
  EXPECT_EQ(compared, 5) << echoed.out;
}

TEST(Components, AnExternalComponentIsToldItsParametersAndNamedWhenItNeverJoins) {
  const std::string dir = fresh_dir("components-external");
  std::string scenario = observed_text();
  const std::string kind = "    kind: position_sensor\n";
  scenario.insert(scenario.find(kind) + kind.size(), "    implementation: external\n");
  const std::string path = dir + "/external.yaml";
  std::ofstream(path) << scenario << "\ntimeouts: { join_s: 1 }\n";
  const ProcessResult r = run_cosim({"run", path, "--out", dir + "/out", "--domain", "199"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("waiting for external participant camera (role position_sensor): --domain "
                       "199 --run-id "),
            std::string::npos)
      << r.err;
  const auto at = r.err.find("its parameters: {");
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string line = r.err.substr(at, r.err.find('\n', at) - at);
  for (const char* value : {"\"noise_std_m\":0.002", "\"resolution_m\":0.001", "\"seed\":7",
                            "\"initial_speed_mps\":0.0"})  // the last one a default
    EXPECT_NE(line.find(value), std::string::npos) << line;
  EXPECT_NE(r.err.find("participant camera (role position_sensor) never joined within 1 s"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace cosim::testing
