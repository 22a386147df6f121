#pragma once
// `cosim fit`: the scenario parameters that make the co-simulation match a measured trace
// (README "Calibration"). Each evaluation is an in-process run of the scenario with the
// parameters substituted in its text; fit_solver.hpp does the Levenberg–Marquardt.
#include <optional>
#include <string>
#include <vector>

namespace cosim {

struct FitOptions {
  std::string scenario_path;
  std::string data_path;  ///< CSV: time_s and columns named TABLE.COLUMN
  /// PATH[=START][[LO:HI]], each may hold several separated by commas.
  std::vector<std::string> parameters;
  std::string out_dir;
  int jobs = 0;  ///< runs at a time for the Jacobian (0: the number of cores)
  int max_iterations = 100;
  std::string vehicle;  ///< the vehicle the trace measured ("": the first)
};

/// One parameter to fit, as given on the command line.
struct FitSpec {
  std::string path;
  bool has_start = false;
  double start = 0.0;
  double lo = -1e308;
  double hi = 1e308;
};

/// Parses "PATH[=START][[LO:HI]]". Throws std::invalid_argument naming the problem.
FitSpec parse_fit_spec(const std::string& text);

/// A numeric value of a scenario file found by its path: `vehicle.mass_kg`,
/// `terrain.segments[0].rolling_coefficient`, `components.pack.parameters.capacity_ah`;
/// in the components form `NAME.KEY` and `components.NAME.KEY` also read
/// `components.NAME.parameters.KEY`.
struct ScenarioNumber {
  std::string path;      ///< as found (the long form when the short one was given)
  std::size_t pos = 0;   ///< where its text starts in the file
  std::size_t size = 0;  ///< its text's length
  double value = 0.0;
};

/// Finds `path` in the scenario text. Throws ScenarioError (file, path) when it is not
/// there, not a number, or not written as a plain number.
ScenarioNumber find_scenario_number(const std::string& text, const std::string& file,
                                    const std::string& path);

/// The text with each number replaced by the shortest text that reads back as `values[i]`.
std::string substitute_numbers(std::string text, const std::vector<ScenarioNumber>& numbers,
                               const std::vector<double>& values);

/// A number as `cosim fit` reads it from a trace or the command line (no spaces around,
/// nothing after it); nullopt otherwise.
std::optional<double> parse_fit_number(const std::string& text);
/// The shortest text that reads back as `value`.
std::string shortest_number(double value);
std::string trim_fit_text(const std::string& text);
std::vector<std::string> split_fit_text(const std::string& text, char separator);

/// `cosim fit`: 0 when the fit converged, 1 when it stopped otherwise (iteration limit, no
/// step lowers the cost) or the scenario fails to run; 2 for bad input (one line).
/// Writes DIR/fit.json, DIR/fitted.yaml and DIR/fit.png (with fit.dat and fit.gp).
int fit_scenario(const FitOptions& options);

}  // namespace cosim
