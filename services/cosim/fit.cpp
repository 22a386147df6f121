#include "cosim/fit.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "cosim/fit_solver.hpp"
#include "cosim/host.hpp"
#include "cosim/in_process.hpp"
#include "cosim/plot.hpp"
#include "cosim/recording.hpp"
#include "cosim/report.hpp"
#include "cosim/scenario.hpp"

namespace cosim {
namespace {

namespace fs = std::filesystem;

std::string trim(const std::string& s) { return trim_fit_text(s); }
std::string shortest(double value) { return shortest_number(value); }
std::optional<double> parse_number(const std::string& text) { return parse_fit_number(text); }
std::vector<std::string> split(const std::string& text, char separator) {
  return split_fit_text(text, separator);
}

// ---------------------------------------------------------------------------------------
// The measured trace.

struct Signal {
  std::string name;  ///< TABLE.COLUMN
  std::string table;
  std::string column;
  std::vector<double> values;
  double scale = 1.0;  ///< residuals are divided by this: the measurement's range
};

struct Trace {
  std::vector<double> times_s;
  std::vector<Signal> signals;
  std::size_t points() const { return times_s.size() * signals.size(); }
};

Trace read_trace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path, "-", "cannot open the trace");
  Trace trace;
  std::string line;
  int number = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++number;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> cells = split(line, ',');
    const std::string where = "line " + std::to_string(number);
    if (header.empty()) {
      for (const std::string& cell : cells) header.push_back(trim(cell));
      if (header.empty() || header[0] != "time_s")
        throw ScenarioError(
            path, where,
            "the first column must be `time_s`, got `" + (header.empty() ? "" : header[0]) + "`");
      for (std::size_t i = 1; i < header.size(); ++i) {
        const auto dot = header[i].find('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == header[i].size())
          throw ScenarioError(path, where,
                              "column `" + header[i] +
                                  "`: name a recorded signal as TABLE.COLUMN, e.g. "
                                  "vehicle_state.velocity_mps");
        for (const Signal& s : trace.signals)
          if (s.name == header[i])
            throw ScenarioError(path, where, "column `" + header[i] + "` given twice");
        trace.signals.push_back(
            {header[i], header[i].substr(0, dot), header[i].substr(dot + 1), {}, 1.0});
      }
      if (trace.signals.empty())
        throw ScenarioError(path, where, "no measured column beside time_s (TABLE.COLUMN)");
      continue;
    }
    if (cells.size() != header.size())
      throw ScenarioError(path, where,
                          std::to_string(cells.size()) + " values, the header has " +
                              std::to_string(header.size()));
    std::vector<double> row;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::optional<double> v = parse_number(cells[i]);
      if (!v || !std::isfinite(*v))
        throw ScenarioError(
            path, where,
            "`" + header[i] + "` must be a finite number, got `" + trim(cells[i]) + "`");
      row.push_back(*v);
    }
    if (!trace.times_s.empty() && !(row[0] > trace.times_s.back()))
      throw ScenarioError(path, where,
                          "times must increase: " + shortest(row[0]) + " s after " +
                              shortest(trace.times_s.back()) + " s");
    if (row[0] < 0.0) throw ScenarioError(path, where, "time_s must not be negative");
    trace.times_s.push_back(row[0]);
    for (std::size_t i = 1; i < row.size(); ++i) trace.signals[i - 1].values.push_back(row[i]);
  }
  if (header.empty()) throw ScenarioError(path, "-", "empty trace (expected a header time_s,...)");
  if (trace.times_s.empty()) throw ScenarioError(path, "-", "no data rows after the header");
  for (Signal& s : trace.signals) {
    const auto [lo, hi] = std::minmax_element(s.values.begin(), s.values.end());
    s.scale = *hi - *lo;
    if (!(s.scale > 0.0)) s.scale = std::max(std::abs(*lo), 1.0);
  }
  return trace;
}

// ---------------------------------------------------------------------------------------
// One evaluation: the scenario with the parameters substituted, run in process.

/// Linear interpolation of (t, v) at `t`, holding the ends.
double interpolate(const std::vector<std::pair<double, double>>& series, double t) {
  if (t <= series.front().first) return series.front().second;
  if (t >= series.back().first) return series.back().second;
  const auto after = std::lower_bound(series.begin(), series.end(), std::make_pair(t, -1e308));
  const auto before = after - 1;
  const double w = (t - before->first) / (after->first - before->first);
  return before->second + w * (after->second - before->second);
}

class Evaluator {
 public:
  Evaluator(const FitOptions& options, std::string text, std::vector<ScenarioNumber> numbers,
            const Trace& trace, std::string vehicle)
      : options_(options),
        text_(std::move(text)),
        numbers_(std::move(numbers)),
        trace_(trace),
        vehicle_(std::move(vehicle)),
        work_(fs::temp_directory_path() / ("cosim-fit-" + std::to_string(getpid()))) {
    fs::create_directories(work_);
  }
  ~Evaluator() {
    std::error_code ignored;
    fs::remove_all(work_, ignored);
  }

  std::string scenario_text(const Eigen::VectorXd& x) const {
    return substitute_numbers(text_, numbers_, std::vector<double>(x.data(), x.data() + x.size()));
  }

  /// The simulated signals at the trace's times; throws what the run throws.
  std::vector<std::vector<double>> simulate(const Eigen::VectorXd& x) {
    Scenario scenario = parse_scenario(scenario_text(x), options_.scenario_path);
    scenario.logger.enabled = true;
    const fs::path db = work_ / ("run-" + std::to_string(counter_++) + ".db");
    run_in_process(scenario, db.string(), 0.0);
    std::vector<std::vector<double>> out;
    {
      const Recording recording(db.string());
      for (const Signal& s : trace_.signals) out.push_back(read_signal(recording, s));
    }
    std::error_code ignored;
    fs::remove(db, ignored);
    return out;
  }

  /// The scaled residuals (simulated − measured) / scale, signal after signal.
  std::optional<Eigen::VectorXd> residuals(const Eigen::VectorXd& x) {
    try {
      return residuals_of(simulate(x));
    } catch (const std::exception& e) {
      spdlog::debug("fit: no run at this point: {}", e.what());
      return std::nullopt;
    }
  }

  Eigen::VectorXd residuals_of(const std::vector<std::vector<double>>& simulated) const {
    Eigen::VectorXd r(static_cast<Eigen::Index>(trace_.points()));
    Eigen::Index k = 0;
    for (std::size_t s = 0; s < trace_.signals.size(); ++s)
      for (std::size_t i = 0; i < trace_.times_s.size(); ++i)
        r[k++] = (simulated[s][i] - trace_.signals[s].values[i]) / trace_.signals[s].scale;
    return r;
  }

  /// Every point of the batch, `jobs` at a time.
  std::vector<std::optional<Eigen::VectorXd>> batch(const std::vector<Eigen::VectorXd>& points) {
    std::vector<std::optional<Eigen::VectorXd>> out(points.size());
    const std::size_t jobs = static_cast<std::size_t>(std::max(1, options_.jobs));
    for (std::size_t first = 0; first < points.size(); first += jobs) {
      std::vector<std::future<std::optional<Eigen::VectorXd>>> running;
      for (std::size_t i = first; i < std::min(points.size(), first + jobs); ++i)
        running.push_back(
            std::async(std::launch::async, [this, &points, i] { return residuals(points[i]); }));
      for (std::size_t i = 0; i < running.size(); ++i) out[first + i] = running[i].get();
    }
    return out;
  }

 private:
  std::vector<double> read_signal(const Recording& recording, const Signal& s) const {
    bool recorded = false;
    for (const TopicInfo& t : recording.topics()) recorded = recorded || t.topic == s.table;
    if (!recorded) {
      std::string tables;
      for (const TopicInfo& t : recording.topics())
        tables += (tables.empty() ? "" : ", ") + t.topic;
      throw ScenarioError(
          options_.data_path, s.name,
          "the scenario records no table `" + s.table + "` (tables: " + tables + ")");
    }
    const std::vector<std::string> columns = recording.columns(s.table);
    auto index = [&](const std::string& name) {
      const auto it = std::find(columns.begin(), columns.end(), name);
      return it == columns.end() ? columns.size() : static_cast<std::size_t>(it - columns.begin());
    };
    const std::size_t value = index(s.column), time = index("sim_time_ns"),
                      id = index("vehicle_id");
    if (value == columns.size() || value == time || value == id) {
      std::string names;
      for (const std::string& c : columns)
        if (c != "step" && c != "sim_time_ns" && c != "vehicle_id")
          names += (names.empty() ? "" : ", ") + c;
      throw ScenarioError(
          options_.data_path, s.name,
          "table `" + s.table + "` has no column `" + s.column + "` (columns: " + names + ")");
    }
    std::vector<std::pair<double, double>> series;
    recording.for_each_row(s.table, [&](const std::vector<CellValue>& row) {
      if (id < row.size() && std::get_if<std::string>(&row[id]) != nullptr &&
          std::get<std::string>(row[id]) != vehicle_)
        return;
      const auto* t = std::get_if<std::int64_t>(&row[time]);
      const double v = std::holds_alternative<double>(row[value])
                           ? std::get<double>(row[value])
                           : static_cast<double>(std::get<std::int64_t>(row[value]));
      if (t != nullptr) series.emplace_back(static_cast<double>(*t) * 1e-9, v);
    });
    if (series.empty())
      throw ScenarioError(options_.data_path, s.name,
                          "table `" + s.table + "` holds no row of vehicle `" + vehicle_ + "`");
    std::vector<double> out;
    for (double t : trace_.times_s) out.push_back(interpolate(series, t));
    return out;
  }

  const FitOptions& options_;
  std::string text_;
  std::vector<ScenarioNumber> numbers_;
  const Trace& trace_;
  std::string vehicle_;
  fs::path work_;
  std::atomic<long> counter_{0};
};

// ---------------------------------------------------------------------------------------
// The outputs.

void write_plot(const fs::path& dir, const Trace& trace,
                const std::vector<std::vector<double>>& start,
                const std::vector<std::vector<double>>& fitted) {
  {
    std::ostringstream dat;
    dat << "# time_s measured start fitted residual(measured-fitted); one block per signal\n";
    for (std::size_t s = 0; s < trace.signals.size(); ++s) {
      dat << "# " << trace.signals[s].name << "\n";
      for (std::size_t i = 0; i < trace.times_s.size(); ++i)
        dat << gnuplot_number(trace.times_s[i]) << ' ' << gnuplot_number(trace.signals[s].values[i])
            << ' ' << gnuplot_number(start[s][i]) << ' ' << gnuplot_number(fitted[s][i]) << ' '
            << gnuplot_number(trace.signals[s].values[i] - fitted[s][i]) << "\n";
      dat << "\n\n";
    }
    write_text(dir / "fit.dat", dat.str());
  }
  std::ostringstream gp;
  const std::size_t panels = 2 * trace.signals.size();
  gp << "# Written by cosim fit. Redraw with: cd <this folder> && gnuplot fit.gp\n"
     << "set terminal pngcairo noenhanced size 1000," << 300 * panels << " font ',10'\n"
     << "set output 'fit.png'\n"
     << "set multiplot layout " << panels << ",1\n"
     << "set grid\nset key outside right top\nset xlabel 'time [s]'\n";
  for (std::size_t s = 0; s < trace.signals.size(); ++s) {
    const std::string& name = trace.signals[s].name;
    gp << "set title '" << name << ": measured, start and fitted simulation'\n"
       << "set ylabel '" << name << "'\n"
       << "plot 'fit.dat' index " << s
       << " using 1:2 with points pt 7 ps 0.5 lc rgb '#555555' title 'measured', \\\n"
       << "     '' index " << s
       << " using 1:3 with lines dt 2 lw 2 lc rgb '#d95f02' title 'start', \\\n"
       << "     '' index " << s << " using 1:4 with lines lw 2 lc rgb '#1b9e77' title 'fitted'\n"
       << "set title '" << name << ": residual (measured - fitted)'\n"
       << "set ylabel 'residual'\n"
       << "plot 'fit.dat' index " << s
       << " using 1:5 with impulses lc rgb '#7570b3' title 'residual'\n";
  }
  gp << "unset multiplot\n";
  write_text(dir / "fit.gp", gp.str());
}

std::string describe(double value) {
  std::ostringstream out;
  out << std::setprecision(6) << value;
  return out.str();
}

}  // namespace

int fit_scenario(const FitOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  std::ifstream in(options.scenario_path, std::ios::binary);
  if (!in) throw ScenarioError(options.scenario_path, "-", "cannot open the scenario");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const Scenario base = parse_scenario(text, options.scenario_path);
  const std::string vehicle = options.vehicle.empty() ? base.vehicle_ids.front() : options.vehicle;
  if (std::find(base.vehicle_ids.begin(), base.vehicle_ids.end(), vehicle) ==
      base.vehicle_ids.end())
    throw ScenarioError(options.scenario_path, "vehicles", "no vehicle `" + vehicle + "`");
  const Trace trace = read_trace(options.data_path);

  std::vector<FitSpec> specs;
  for (const std::string& group : options.parameters)
    for (const std::string& item : split(group, ','))
      if (!trim(item).empty()) specs.push_back(parse_fit_spec(item));
  if (specs.empty()) throw std::invalid_argument("--fit: no parameter to fit");
  std::vector<ScenarioNumber> numbers;
  std::vector<FitBounds> bounds;
  Eigen::VectorXd start(static_cast<Eigen::Index>(specs.size()));
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ScenarioNumber number = find_scenario_number(text, options.scenario_path, specs[i].path);
    for (const ScenarioNumber& other : numbers)
      if (other.pos == number.pos)
        throw std::invalid_argument("--fit: " + specs[i].path + " given twice");
    numbers.push_back(number);
    const double x0 = specs[i].has_start ? specs[i].start : number.value;
    if (x0 < specs[i].lo || x0 > specs[i].hi)
      throw std::invalid_argument("--fit " + specs[i].path + ": start " + shortest(x0) +
                                  " is outside its bounds");
    start[static_cast<Eigen::Index>(i)] = x0;
    bounds.push_back({specs[i].lo, specs[i].hi});
  }
  if (trace.points() <= specs.size())
    throw ScenarioError(options.data_path, "-",
                        std::to_string(trace.points()) + " measured values for " +
                            std::to_string(specs.size()) +
                            " parameters: a fit needs more values than parameters");

  FitOptions run_options = options;
  if (run_options.jobs <= 0)
    run_options.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Evaluator evaluator(run_options, text, numbers, trace, vehicle);
  // The start runs first: a scenario that does not record the trace's signals is bad input.
  const std::vector<std::vector<double>> at_start = evaluator.simulate(start);
  LmOptions lm;
  lm.max_iterations = options.max_iterations;
  const ResidualBatch batch = [&evaluator](const std::vector<Eigen::VectorXd>& points) {
    return evaluator.batch(points);
  };
  const LmResult result = levenberg_marquardt(batch, start, bounds, lm);
  const std::vector<std::vector<double>> at_fit = evaluator.simulate(result.x);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const fs::path dir(options.out_dir);
  fs::create_directories(dir);
  nlohmann::json parameters = nlohmann::json::array();
  std::vector<std::string> unidentifiable;
  for (int i : result.unidentifiable)
    unidentifiable.push_back(numbers[static_cast<std::size_t>(i)].path);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    const double se = result.standard_errors[k];
    nlohmann::json p{
        {"path", numbers[i].path},
        {"start", start[k]},
        {"estimate", result.x[k]},
        {"standard_error", se},
        {"ci95_low", result.x[k] - result.t975 * se},
        {"ci95_high", result.x[k] + result.t975 * se},
        {"lower_bound", specs[i].lo > -1e308 ? nlohmann::json(specs[i].lo) : nlohmann::json()},
        {"upper_bound", specs[i].hi < 1e308 ? nlohmann::json(specs[i].hi) : nlohmann::json()},
        {"at_bound", result.x[k] <= specs[i].lo || result.x[k] >= specs[i].hi}};
    parameters.push_back(p);
  }
  nlohmann::json correlation = nlohmann::json::array();
  for (Eigen::Index a = 0; a < result.correlation.rows(); ++a) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index b = 0; b < result.correlation.cols(); ++b)
      row.push_back(result.correlation(a, b));
    correlation.push_back(row);
  }
  nlohmann::json signals = nlohmann::json::array();
  const Eigen::VectorXd r_start = evaluator.residuals_of(at_start);
  const Eigen::Index n = static_cast<Eigen::Index>(trace.times_s.size());
  for (std::size_t s = 0; s < trace.signals.size(); ++s) {
    const Eigen::Index off = static_cast<Eigen::Index>(s) * n;
    const double scale = trace.signals[s].scale;
    signals.push_back(
        {{"name", trace.signals[s].name},
         {"points", trace.times_s.size()},
         {"scale", scale},
         {"rms_start",
          scale * std::sqrt(r_start.segment(off, n).squaredNorm() / static_cast<double>(n))},
         {"rms_fitted", scale * std::sqrt(result.residuals.segment(off, n).squaredNorm() /
                                          static_cast<double>(n))}});
  }
  const double points = static_cast<double>(trace.points());
  const nlohmann::json report{
      {"scenario", options.scenario_path},
      {"data", options.data_path},
      {"vehicle", vehicle},
      {"parameters", parameters},
      {"correlation", correlation},
      {"signals", signals},
      {"residual_rms_scaled", std::sqrt(2.0 * result.cost / points)},
      {"residual_rms_scaled_start", std::sqrt(2.0 * result.start_cost / points)},
      {"sigma2_scaled", result.sigma2},
      {"dof", result.dof},
      {"t975", result.t975},
      {"iterations", result.iterations},
      {"evaluations", result.evaluations + 2},
      {"converged", result.converged},
      {"stop_reason", result.stop_reason},
      {"identifiable", result.identifiable},
      {"unidentifiable", unidentifiable},
      {"condition_number", result.condition},
      {"jobs", run_options.jobs},
      {"wall_time_s", wall_s}};
  write_text(dir / "fit.json", report.dump(2) + "\n");
  write_text(dir / "fitted.yaml", evaluator.scenario_text(result.x));
  write_plot(dir, trace, at_start, at_fit);
  run_gnuplot_script(dir.string(), "fit.gp");

  std::cout << "fit of " << options.scenario_path << " to " << options.data_path << " ("
            << trace.times_s.size() << " times x " << trace.signals.size()
            << " signals): " << result.stop_reason << " after " << result.iterations
            << " iterations, " << result.evaluations + 2 << " runs, " << describe(wall_s) << " s\n";
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    std::cout << "  " << numbers[i].path << " = " << describe(result.x[k]);
    if (result.identifiable)
      std::cout << " +- " << describe(result.standard_errors[k])
                << " (95 %: " << describe(result.x[k] - result.t975 * result.standard_errors[k])
                << " .. " << describe(result.x[k] + result.t975 * result.standard_errors[k]) << ")";
    std::cout << "  (start " << describe(start[k]) << ")\n";
  }
  if (!result.identifiable) {
    std::string names;
    for (const std::string& u : unidentifiable) names += (names.empty() ? "" : ", ") + u;
    std::cout << "  not identifiable: the data cannot tell apart " << names << " (condition number "
              << describe(result.condition) << "); no standard errors\n";
  }
  std::cout << "  wrote " << (dir / "fit.json").string() << ", " << (dir / "fitted.yaml").string()
            << ", " << (dir / "fit.png").string() << "\n";
  return result.converged ? kExitOk : kExitFailed;
}

}  // namespace cosim
