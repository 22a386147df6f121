// cosim fit end to end: a trace made from the simulation with known parameters and seeded
// noise, fitted from other start values, must give back those parameters within its 95 %
// intervals. No DDS: every run of a fit is in process.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "cosim/recording.hpp"
#include "cosim/scenario.hpp"
#include "process.hpp"

namespace cosim::testing {
namespace {

/// (time s, value) of `column` of vehicle_state in `db`.
std::vector<std::pair<double, double>> recorded(const std::string& db, const std::string& column) {
  const Recording recording(db);
  const std::vector<std::string> columns = recording.columns("vehicle_state");
  std::size_t time = 0, value = 0;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == "sim_time_ns") time = i;
    if (columns[i] == column) value = i;
  }
  std::vector<std::pair<double, double>> out;
  recording.for_each_row("vehicle_state", [&](const std::vector<CellValue>& row) {
    out.emplace_back(static_cast<double>(std::get<std::int64_t>(row[time])) * 1e-9,
                     std::get<double>(row[value]));
  });
  return out;
}

double at(const std::vector<std::pair<double, double>>& s, double t) {
  if (t >= s.back().first) return s.back().second;
  for (std::size_t i = 0; i + 1 < s.size(); ++i)
    if (t <= s[i + 1].first) {
      const double w = (t - s[i].first) / (s[i + 1].first - s[i].first);
      return s[i].second + w * (s[i + 1].second - s[i].second);
    }
  return s.back().second;
}

/// Runs `scenario` in process and writes vehicle_state.`column` at t0, t0 + dt, ... to the
/// recording's end, plus Gaussian noise of `sigma` (seeded), as a trace CSV.
std::string make_trace(const std::string& scenario, const std::string& column, double t0, double dt,
                       double sigma, unsigned seed, const std::string& dir) {
  const ProcessResult run =
      run_cosim({"run", source_path(scenario), "--out", dir + "/truth", "--mode", "in-process"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const auto series = recorded(dir + "/truth/run.db", column);
  EXPECT_GT(series.size(), 50u);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  const std::string path = dir + "/trace.csv";
  std::ofstream out(path);
  out.precision(17);
  out << "time_s,vehicle_state." << column << "\n";
  for (int k = 0; t0 + k * dt <= series.back().first + 1e-9; ++k) {
    const double t = t0 + k * dt;
    out << t << "," << at(series, t) + noise(rng) << "\n";
  }
  return path;
}

nlohmann::json fit(const std::vector<std::string>& args, int expected_exit = 0) {
  const ProcessResult r = run_cosim(args);
  if (expected_exit >= 0) {
    EXPECT_EQ(r.exit_code, expected_exit) << r.out << r.err;
  }
  const std::string out_dir = args[args.size() - 1];
  std::ifstream in(out_dir + "/fit.json");
  EXPECT_TRUE(in.good()) << out_dir;
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json::object();
}

/// The parameter `path` of fit.json covers `truth` with its 95 % interval, not wider than
/// `max_relative_width` of the truth.
void expect_recovered(const nlohmann::json& result, const std::string& path, double truth,
                      double max_relative_width) {
  for (const auto& p : result["parameters"]) {
    if (p["path"] != path) continue;
    const double lo = p["ci95_low"], hi = p["ci95_high"];
    EXPECT_LE(lo, truth) << path << " " << p.dump();
    EXPECT_GE(hi, truth) << path << " " << p.dump();
    EXPECT_LT(hi - lo, max_relative_width * truth) << path << " " << p.dump();
    EXPECT_NE(p["start"].get<double>(), truth);
    return;
  }
  ADD_FAILURE() << "no parameter " << path << " in " << result.dump();
}

TEST(Fit, ACoastDownGivesBackTheRollingCoefficientAndTheDragCoefficient) {
  const std::string dir = fresh_dir("fit-coastdown");
  // Speed once a second while coasting (from the cut-off at 60 s), 5 cm/s of noise.
  const std::string trace =
      make_trace("configs/examples/coastdown.yaml", "velocity_mps", 60.0, 1.0, 0.05, 11, dir);
  const nlohmann::json result =
      fit({"fit", source_path("configs/examples/coastdown.yaml"), "--data", trace, "--fit",
           "terrain.segments[0].rolling_coefficient=0.02[0:1]", "--fit",
           "vehicle.drag_coefficient=0.5[0:2]", "--out", dir + "/fit"});
  ASSERT_TRUE(result.value("converged", false)) << result.dump();
  EXPECT_TRUE(result["identifiable"].get<bool>());
  expect_recovered(result, "components.terrain.parameters.segments[0].rolling_coefficient", 0.012,
                   0.05);
  expect_recovered(result, "components.vehicle.parameters.drag_coefficient", 0.3, 0.05);
  // The residuals are the noise: their RMS is close to 5 cm/s.
  EXPECT_NEAR(result["signals"][0]["rms_fitted"].get<double>(), 0.05, 0.015);
  EXPECT_GT(result["signals"][0]["rms_start"].get<double>(), 1.0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/fit/fit.png"));
  // fitted.yaml is the scenario with the estimates, ready to run.
  const Scenario fitted = load_scenario(dir + "/fit/fitted.yaml");
  const std::string terrain = fitted.component("terrain")->setup->parameters_json;
  const double estimate = result["parameters"][0]["estimate"];
  EXPECT_NE(terrain.find(nlohmann::json(estimate).dump()), std::string::npos) << terrain;
  const ProcessResult rerun =
      run_cosim({"run", dir + "/fit/fitted.yaml", "--out", dir + "/rerun", "--mode", "in-process"});
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
}

TEST(Fit, ThePaperFlatFloorsMotorLineComesBackFromA50msCameraTrace) {
  const std::string dir = fresh_dir("fit-flat");
  // Position every 50 ms as the paper's camera would give it, 1 mm of noise.
  const std::string trace =
      make_trace("configs/paper/flat.yaml", "position_m", 0.0, 0.05, 0.001, 5, dir);
  const nlohmann::json result =
      fit({"fit", source_path("configs/paper/flat.yaml"), "--data", trace, "--fit",
           "motor.max_tractive_force_n=2.0,motor.wheel_torque_slope_nm_per_mps=0.02", "--out",
           dir + "/fit"});
  ASSERT_TRUE(result.value("converged", false)) << result.dump();
  expect_recovered(result, "components.motor.parameters.max_tractive_force_n", 2.8, 0.01);
  expect_recovered(result, "components.motor.parameters.wheel_torque_slope_nm_per_mps", 0.0284,
                   0.01);
  EXPECT_LT(result["parameters"][0]["standard_error"].get<double>(), 0.01);
}

TEST(Fit, ParametersTheDataCannotTellApartAreNamedNotGivenNumbers) {
  const std::string dir = fresh_dir("fit-unidentifiable");
  const std::string trace =
      make_trace("configs/paper/flat.yaml", "position_m", 0.0, 0.2, 0.001, 3, dir);
  // a = (F_max - K_m v / r) / m - mu g: scaling m, F_max and K_m together changes nothing.
  const nlohmann::json result =
      fit({"fit", source_path("configs/paper/flat.yaml"), "--data", trace, "--fit",
           "vehicle.mass_kg=1.0,motor.max_tractive_force_n=2.5,motor.wheel_torque_slope_nm_per_mps="
           "0.025",
           "--out", dir + "/fit"},
          -1);
  ASSERT_FALSE(result.empty());
  EXPECT_FALSE(result["identifiable"].get<bool>()) << result.dump();
  EXPECT_EQ(result["unidentifiable"].size(), 3u) << result.dump();
  EXPECT_TRUE(result["parameters"][0]["standard_error"].is_null());
}

struct BadFit {
  const char* name;
  std::string trace;             // the CSV's text
  std::vector<std::string> fit;  // --fit values
  std::string expected;          // in the one line on stderr
};

class FitRefuses : public ::testing::TestWithParam<BadFit> {};

TEST_P(FitRefuses, BadInputWithOneLineAndExitTwo) {
  const BadFit& bad = GetParam();
  const std::string dir = fresh_dir(std::string("fit-bad-") + bad.name);
  const std::string trace = dir + "/trace.csv";
  std::ofstream(trace) << bad.trace;
  std::vector<std::string> args{
      "fit", source_path("configs/paper/flat.yaml"), "--data", trace, "--out", dir + "/fit"};
  for (const std::string& f : bad.fit) args.insert(args.end(), {"--fit", f});
  const ProcessResult r = run_cosim(args);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(bad.expected), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/fit/fit.json"));
}

const std::string kGood = "time_s,vehicle_state.position_m\n0,0\n1,0.3\n2,0.9\n3,1.8\n";

INSTANTIATE_TEST_SUITE_P(
    Inputs, FitRefuses,
    ::testing::Values(
        BadFit{"NoTimeColumn",
               "t,vehicle_state.position_m\n0,0\n1,1\n",
               {"vehicle.mass_kg"},
               "the first column must be `time_s`"},
        BadFit{"ColumnNotRecorded",
               "time_s,vehicle_state.altitude_m\n0,0\n1,1\n2,2\n",
               {"vehicle.mass_kg"},
               "table `vehicle_state` has no column `altitude_m`"},
        BadFit{"TableNotRecorded",
               "time_s,battery_state.soc\n0,1\n1,1\n2,1\n",
               {"vehicle.mass_kg"},
               "records no table `battery_state`"},
        BadFit{"PathNotThere", kGood, {"vehicle.wheelbase_m"}, "no such key in the scenario"},
        BadFit{"PathNotANumber", kGood, {"vehicle.integrator"}, "not a number, got `euler`"},
        BadFit{"FewerPointsThanParameters",
               "time_s,vehicle_state.position_m\n0,0\n1,0.3\n",
               {"vehicle.mass_kg,motor.max_tractive_force_n"},
               "a fit needs more values than parameters"},
        BadFit{"NaNInTheTrace",
               "time_s,vehicle_state.position_m\n0,0\n1,nan\n2,1\n",
               {"vehicle.mass_kg"},
               "must be a finite number, got `nan`"},
        BadFit{"TimesNotSorted",
               "time_s,vehicle_state.position_m\n0,0\n2,1\n1,0.5\n",
               {"vehicle.mass_kg"},
               "times must increase"},
        BadFit{"StartOutsideBounds", kGood, {"vehicle.mass_kg=3[0.5:2]"}, "is outside its bounds"}),
    [](const ::testing::TestParamInfo<BadFit>& param) { return std::string(param.param.name); });

}  // namespace
}  // namespace cosim::testing
