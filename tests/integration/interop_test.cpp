// Another vendor plays a role: the terrain written in C against Cyclone DDS
// (tests/interop/cyclone_terrain) replaces the built-in one, started by `exec:`; and, where
// it is built, the speed_controller component written in C against Cyclone DDS
// (tests/interop/cyclone_speed_controller) plays the `cruise` controller of
// configs/examples/camera_cruise.yaml.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace cosim::testing {
namespace {

struct Floor {
  std::string file;
  double slope_deg;
  int domain;
};

class CycloneTerrain : public ::testing::TestWithParam<Floor> {};

void PrintTo(const Floor& floor, std::ostream* out) { *out << floor.file; }

/// The slope as the scenario loader computes it, in 17 significant digits (exact).
std::string slope_rad_text(double slope_deg) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", slope_deg * 3.14159265358979323846 / 180.0);
  return text;
}

TEST_P(CycloneTerrain, GivesTheSameVehicleStateAsTheBuiltInTerrain) {
  const Floor& floor = GetParam();
  const std::string name = std::to_string(floor.domain);
  const std::string reference = fresh_dir("cyclone-reference-" + name);
  ASSERT_EQ(run_cosim({"run", source_path(floor.file), "--out", reference, "--mode", "in-process"})
                .exit_code,
            0);

  std::string scenario = read_text(source_path(floor.file));
  const std::string section = "terrain:\n";
  scenario.replace(scenario.find(section), section.size(),
                   section +
                       "  exec: \"" COSIM_CYCLONE_TERRAIN
                       " --domain {domain} --run-id {run_id} --name {name}"
                       " --period-ns {period_ns} --vehicle-period-ns {vehicle_period_ns}"
                       " --max-time-ns {max_time_ns} --vehicles {vehicles} --readers 2"
                       " --segment 0:" +
                       slope_rad_text(floor.slope_deg) + ":0.136\"\n");
  const std::string dir = fresh_dir("cyclone-" + name);
  const std::string path = dir + "/cyclone.yaml";
  std::ofstream(path) << scenario;

  const ProcessResult r =
      run_cosim({"run", path, "--out", dir, "--domain", std::to_string(floor.domain)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each table holds the run (more than 40 rows of 200 ms) before it is compared.
  expect_tables_identical(dir + "/run.db", reference + "/run.db", 40,
                          {"vehicle_state", "terrain_state", "motor_state"});
}

INSTANTIATE_TEST_SUITE_P(
    Paper, CycloneTerrain,
    ::testing::Values(Floor{"tests/fixtures/role_form/flat.yaml", 0.0, 131},
                      Floor{"tests/fixtures/role_form/downslope.yaml", -3.0, 132},
                      Floor{"tests/fixtures/role_form/upslope.yaml", 3.0, 133}),
    [](const auto& test) { return std::to_string(test.param.domain); });

#ifdef COSIM_CYCLONE_SPEED_CONTROLLER

constexpr const char* kCameraCruise = "configs/examples/camera_cruise.yaml";

/// The options the controller needs for camera_cruise's `cruise`, but for --params-json:
/// it reads camera_state (the camera's 2 values, the speed estimate at index 1, every
/// 50 ms); cruise_state has 2 readers, the motor (duty) and the logger.
const std::vector<std::string> kCruiseOptions{
    "--domain",       "198",      "--run-id",          "r1",           "--name",        "cruise",
    "--period-ns",    "50000000", "--max-time-ns",     "20000000000",  "--vehicles",    "ev1",
    "--readers",      "2",        "--input-topic",     "camera_state", "--input-field", "1",
    "--input-values", "2",        "--input-period-ns", "50000000"};

TEST(CycloneSpeedController, PlaysTheCruiseControllerBitIdenticalToTheBuiltInOne) {
  const std::string reference = fresh_dir("cyclone-cruise-reference");
  const ProcessResult in_process =
      run_cosim({"run", source_path(kCameraCruise), "--out", reference, "--mode", "in-process"});
  ASSERT_EQ(in_process.exit_code, 0) << in_process.err;

  std::string scenario = read_text(source_path(kCameraCruise));
  const std::string section = "  cruise:\n    kind: speed_controller\n";
  const auto at = scenario.find(section);
  ASSERT_NE(at, std::string::npos) << "no cruise controller in " << kCameraCruise;
  scenario.insert(at + section.size(),
                  "    implementation: exec\n"
                  "    exec: \"" COSIM_CYCLONE_SPEED_CONTROLLER
                  " --domain {domain} --run-id {run_id} --name {name} --period-ns {period_ns}"
                  " --max-time-ns {max_time_ns} --vehicles {vehicles} --readers 2"
                  " --input-topic camera_state --input-field 1 --input-values 2"
                  " --input-period-ns 50000000 --params-json {params_json}\"\n");
  const std::string dir = fresh_dir("cyclone-cruise");
  const std::string path = dir + "/cruise_in_c.yaml";
  std::ofstream(path) << scenario;

  const ProcessResult r = run_cosim({"run", path, "--out", dir, "--domain", "198"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_tables_identical(dir + "/run.db", reference + "/run.db", 0,
                          {"vehicle_kinematics", "vehicle_state", "motor_state", "motor_supply",
                           "terrain_state", "pack_state", "camera_state", "cruise_state"});
}

struct BadCommandLine {
  const char* label;
  std::vector<std::string> options;  ///< after kCruiseOptions
  const char* drop;                  ///< an option of kCruiseOptions left out (with its value)
  const char* problem;               ///< the whole line after "PROGRAM: "
};

class CycloneSpeedControllerCommandLine : public ::testing::TestWithParam<BadCommandLine> {};

void PrintTo(const BadCommandLine& bad, std::ostream* out) { *out << bad.label; }

TEST_P(CycloneSpeedControllerCommandLine, ExitsTwoWithOneLineNamingTheProblem) {
  const BadCommandLine& bad = GetParam();
  std::vector<std::string> words{COSIM_CYCLONE_SPEED_CONTROLLER};
  for (std::size_t i = 0; i < kCruiseOptions.size(); i += 2) {
    if (bad.drop != nullptr && kCruiseOptions[i] == bad.drop) continue;
    words.insert(words.end(), {kCruiseOptions[i], kCruiseOptions[i + 1]});
  }
  words.insert(words.end(), bad.options.begin(), bad.options.end());
  const ProcessResult r = run_program(words);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, std::string("cosim-cyclone-speed-controller: ") + bad.problem + "\n");
}

INSTANTIATE_TEST_SUITE_P(
    Cruise, CycloneSpeedControllerCommandLine,
    ::testing::Values(
        BadCommandLine{"NoParameters", {}, nullptr, "--params-json is required"},
        BadCommandLine{
            "NoInputTopic", {"--params-json", "{}"}, "--input-topic", "--input-topic is required"},
        BadCommandLine{"NoInputPeriod",
                       {"--params-json", "{}"},
                       "--input-period-ns",
                       "--input-period-ns is required"},
        BadCommandLine{"NoName", {"--params-json", "{}"}, "--name", "--name is required"},
        BadCommandLine{"NotJson",
                       {"--params-json", "{\"proportional_gain\":1.0,"},
                       nullptr,
                       "--params-json: not valid JSON (at character 25 of "
                       "'{\"proportional_gain\":1.0,')"},
        BadCommandLine{"NotAnObject",
                       {"--params-json", "[1.0]"},
                       nullptr,
                       "--params-json: must be a JSON object of parameters, got '[1.0]'"},
        BadCommandLine{"LimitsCrossed",
                       {"--params-json", "{\"duty_min\":0.5,\"duty_max\":0.25}"},
                       nullptr,
                       "--params-json: duty_max: must be greater than duty_min (0.5), got 0.25"},
        BadCommandLine{"NegativeGain",
                       {"--params-json", "{\"integral_gain\":-1}"},
                       nullptr,
                       "--params-json: integral_gain: must be a finite number >= 0, got -1"},
        BadCommandLine{"ProfileNotAList",
                       {"--params-json", "{\"profile_time_s\":\"0\"}"},
                       nullptr,
                       "--params-json: profile_time_s: must be a list of numbers"},
        BadCommandLine{"ProfileLengths",
                       {"--params-json", "{\"profile_time_s\":[0,2],\"profile_speed_mps\":[0]}"},
                       nullptr,
                       "--params-json: profile_speed_mps: must have one point per "
                       "profile_time_s point (2), got 1"},
        BadCommandLine{"Interpolation",
                       {"--params-json", "{\"profile_interpolation\":\"cubic\"}"},
                       nullptr,
                       "--params-json: profile_interpolation: must be linear or hold"},
        BadCommandLine{"UnknownKey",
                       {"--params-json", "{\"gain\":1}"},
                       nullptr,
                       "--params-json: unknown parameter 'gain' (a speed_controller takes "
                       "proportional_gain, integral_gain, duty_min, duty_max, "
                       "feedforward_duty, profile_time_s, profile_speed_mps, "
                       "profile_interpolation, initial_integral)"}),
    [](const auto& test) { return std::string(test.param.label); });

#endif  // COSIM_CYCLONE_SPEED_CONTROLLER

}  // namespace
}  // namespace cosim::testing
