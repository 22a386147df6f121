#include "cosim/plot.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <locale>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "cosim/recording.hpp"
#include "terrain/terrain_kind.hpp"
#include "cosim/scenario.hpp"

namespace cosim {
namespace {

namespace fs = std::filesystem;

// Exit codes, as host.hpp's ExitCode (not included: it pulls in Fast DDS).
constexpr int kPlotOk = 0;
constexpr int kPlotFailed = 1;
constexpr int kPlotBadInput = 2;

constexpr int kWidthPx = 1000;
constexpr int kChartHeightPx = 650;    ///< one panel
constexpr int kStackedHeightPx = 900;  ///< three panels sharing the time axis
constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------
// The data: vehicle_state of each recording.

struct Sample {
  double time_s = 0.0;
  double position_m = 0.0;
  double velocity_mps = 0.0;
  double acceleration_mps2 = 0.0;
  double tractive_n = 0.0;
  double rolling_n = 0.0;
  double grade_n = 0.0;
  double inertia_n = 0.0;
  bool powered = true;  ///< the supply is on at this instant (the scenario's drive schedule)
};

struct VehicleSeries {
  std::string id;
  std::vector<Sample> samples;
};

/// The paper figures a run corresponds to, from its floor.
struct FloorInfo {
  std::string description;  ///< "flat floor", "3° upslope", ...; empty if unknown
  int motion_figure = 0;    ///< the paper's Fig. 2, 4 or 6; 0 if none
  int forces_figure = 0;    ///< Fig. 3, 5 or 7
};

struct PlotRun {
  std::string db_path;
  std::string scenario;  ///< metadata 'scenario'
  std::string stem;      ///< file-name stem, unique among the runs
  std::string label;     ///< legend label, unique among the runs
  FloorInfo floor;
  std::optional<double> cutoff_s;  ///< power cut-off, when the scenario is known
  std::vector<VehicleSeries> vehicles;
};

const std::vector<std::string> kStateColumns{
    "sim_time_ns",          "vehicle_id",         "position_m",
    "velocity_mps",         "acceleration_mps2",  "tractive_force_n",
    "rolling_resistance_n", "grade_resistance_n", "inertia_force_n"};

std::vector<std::size_t> column_indices(const Recording& recording, const std::string& table,
                                        const std::vector<std::string>& names) {
  const std::vector<std::string> columns = recording.columns(table);
  std::vector<std::size_t> indices;
  for (const std::string& name : names) {
    std::size_t i = 0;
    while (i < columns.size() && columns[i] != name) ++i;
    if (i == columns.size()) {
      throw RecordingError(recording.path() + ": " + table + " has no column " + name);
    }
    indices.push_back(i);
  }
  return indices;
}

double number(const CellValue& value, const Recording& recording, const std::string& column) {
  if (const auto* i = std::get_if<std::int64_t>(&value)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&value)) return *d;
  throw RecordingError(recording.path() + ": vehicle_state." + column + " is not a number");
}

std::string text(const CellValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  if (const auto* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  return std::to_string(std::get<double>(value));
}

FloorInfo floor_info(const Scenario& scenario) {
  FloorInfo floor;
  const std::vector<FloorSegment>& segments = terrain_of(scenario).segments;
  if (segments.size() != 1) {
    floor.description = std::to_string(segments.size()) + "-segment floor";
    return floor;
  }
  const double slope_deg = segments.front().slope_rad * 180.0 / kPi;
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(2);
  out << std::abs(slope_deg);
  if (std::abs(slope_deg) < 1e-9) {
    floor = {"flat floor", 2, 3};
  } else if (slope_deg > 0) {
    floor = {out.str() + "° upslope", 4, 5};
  } else {
    floor = {out.str() + "° downslope", 6, 7};
  }
  return floor;
}

/// The scenario recorded with the run, or nothing if its text no longer parses (the plots
/// then lack only the cut-off marker and the paper figure numbers).
std::optional<Scenario> recorded_scenario(const Recording& recording) {
  const std::string scenario_text = recording.metadata("scenario_text");
  if (scenario_text.empty()) return std::nullopt;
  try {
    return parse_scenario(scenario_text, recording.path() + " (scenario_text)");
  } catch (const ScenarioError& e) {
    // E.g. a replay: file that has moved since. Said, not hidden; other errors propagate.
    spdlog::warn("{}: the recorded scenario no longer loads, so the figures lack the cut-off "
                 "marker and the paper's figure numbers: {}",
                 recording.path(), e.what());
    return std::nullopt;
  }
}

std::vector<VehicleSeries> read_vehicle_state(const Recording& recording,
                                              const std::optional<Scenario>& scenario) {
  const std::vector<std::size_t> at = column_indices(recording, "vehicle_state", kStateColumns);
  std::map<std::string, VehicleSeries> by_id;
  recording.for_each_row("vehicle_state", [&](const std::vector<CellValue>& row) {
    const auto value = [&](std::size_t k) {
      return number(row[at[k]], recording, kStateColumns[k]);
    };
    const double time_ns = value(0);
    Sample s;
    s.time_s = time_ns * 1e-9;
    s.position_m = value(2);
    s.velocity_mps = value(3);
    s.acceleration_mps2 = value(4);
    s.tractive_n = value(5);
    s.rolling_n = value(6);
    s.grade_n = value(7);
    s.inertia_n = value(8);
    if (scenario) {
      s.powered = time_ns >= static_cast<double>(scenario->drive.power_on_ns) &&
                  time_ns < static_cast<double>(scenario->drive.cutoff_ns);
    }
    const std::string id = text(row[at[1]]);
    VehicleSeries& series = by_id[id];
    series.id = id;
    series.samples.push_back(s);
  });
  if (by_id.empty()) throw RecordingError(recording.path() + ": vehicle_state holds no samples");
  std::vector<VehicleSeries> out;
  for (auto& [id, series] : by_id) out.push_back(std::move(series));
  return out;
}

PlotRun load_run(const std::string& db_path) {
  const Recording recording(db_path);
  PlotRun run;
  run.db_path = db_path;
  run.scenario = recording.metadata("scenario", "run");
  const std::optional<Scenario> scenario = recorded_scenario(recording);
  if (scenario) {
    run.floor = floor_info(*scenario);
    run.cutoff_s = static_cast<double>(scenario->drive.cutoff_ns) * 1e-9;
  }
  run.vehicles = read_vehicle_state(recording, scenario);
  return run;
}

std::string file_stem(const std::string& name) {
  std::string stem;
  for (const char c : name) {
    const bool safe =
        std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
    stem += safe ? c : '_';
  }
  if (stem.empty() || stem.front() == '.') stem = "run" + stem;
  return stem;
}

/// Gives each run a unique file stem and legend label: a repeated name gets "-2", "-3"...
void name_runs(std::vector<PlotRun>& runs) {
  std::set<std::string> taken;
  for (PlotRun& run : runs) {
    const std::string base = file_stem(run.scenario);
    run.stem = base;
    for (int n = 2; taken.count(run.stem) != 0; ++n) run.stem = base + "-" + std::to_string(n);
    taken.insert(run.stem);
    run.label = run.stem == base ? run.scenario : run.scenario + " (" + run.stem + ")";
  }
}

// ---------------------------------------------------------------------------------------
// Writing data files and gnuplot scripts.

/// A number as gnuplot and the data files read it, whatever the global locale.
std::string num(double value, int digits = 10) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(digits);
  out << value;
  return out.str();
}

/// A value with `decimals` digits after the point, for titles and labels.
std::string fixed(double value, int decimals) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::fixed;
  out.precision(decimals);
  out << (value == 0.0 ? 0.0 : value);  // no "-0.000"
  return out.str();
}

/// A gnuplot single-quoted string: only the quote itself needs escaping (doubled).
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void write_file(const fs::path& path, const std::string& content, PlotOutput& output) {
  std::ofstream out(path, std::ios::binary);
  out << content;
  out.close();
  if (!out) throw PlotError(path.string() + ": cannot write: " + std::strerror(errno));
  output.files.push_back(path.string());
}

/// data/<stem>.dat: one block per vehicle (gnuplot `index`), columns as the header says.
std::string data_file_text(const PlotRun& run) {
  std::ostringstream out;
  out << "# cosim plot: vehicle_state of " << run.db_path << " (scenario " << run.scenario
      << "); one block per vehicle, in the order listed\n"
      << "# columns: 1 time_s, 2 position_m, 3 velocity_mps, 4 acceleration_mps2, "
         "5 tractive_force_n, 6 rolling_resistance_n, 7 grade_resistance_n, "
         "8 inertia_force_n, 9 powered (1: supply on)\n";
  for (std::size_t v = 0; v < run.vehicles.size(); ++v) {
    if (v > 0) out << "\n\n";
    out << "# vehicle " << run.vehicles[v].id << " (index " << v << ")\n";
    for (const Sample& s : run.vehicles[v].samples) {
      out << num(s.time_s) << ' ' << num(s.position_m) << ' ' << num(s.velocity_mps) << ' '
          << num(s.acceleration_mps2) << ' ' << num(s.tractive_n) << ' ' << num(s.rolling_n) << ' '
          << num(s.grade_n) << ' ' << num(s.inertia_n) << ' ' << (s.powered ? 1 : 0) << '\n';
    }
  }
  return out.str();
}

std::string data_path(const PlotRun& run) { return "data/" + run.stem + ".dat"; }

std::string preamble(const std::string& png, int height_px) {
  std::ostringstream gp;
  gp << "# Written by cosim plot. Redraw with: cd <this folder> && gnuplot <this file>\n"
     << "set encoding utf8\n"
     << "set terminal pngcairo size " << kWidthPx << "," << height_px
     << " noenhanced font 'DejaVu Sans,12' linewidth 1.5\n"
     << "set output " << quoted(png) << "\n"
     << "set grid lc rgb '#c8c8c8' lw 0.8\n"
     << "set border lw 1\n"
     << "set tics nomirror\n";
  return gp.str();
}

const std::vector<std::string> kRunColors{"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                          "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string run_color(std::size_t index) { return kRunColors[index % kRunColors.size()]; }

/// A dashed vertical line at the power cut-off, with its label low in the current panel,
/// left of the line: where the speed is high and the forces positive before the cut-off.
std::string cutoff_marker(const std::optional<double>& cutoff_s, bool with_label) {
  if (!cutoff_s) return "unset arrow 1\nunset label 1\n";
  std::ostringstream gp;
  gp << "set arrow 1 from " << num(*cutoff_s) << ", graph 0 to " << num(*cutoff_s)
     << ", graph 1 nohead dt 2 lw 1.2 lc rgb '#555555' back\n";
  if (with_label) {
    gp << "set label 1 'power cut-off' at " << num(*cutoff_s)
       << ", graph 0.07 right offset -0.6,0 textcolor rgb '#555555'\n";
  } else {
    gp << "unset label 1\n";
  }
  return gp.str();
}

/// One line of a plot command: column `y` against column `x` of one vehicle's block.
struct Curve {
  std::string data;
  std::size_t index = 0;
  std::string using_spec;
  std::string style;
  std::string title;
};

std::string plot_command(const std::vector<Curve>& curves) {
  std::ostringstream gp;
  gp << "plot ";
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const Curve& c = curves[i];
    gp << (i > 0 ? ", \\\n     " : "") << quoted(c.data) << " index " << c.index << " using "
       << c.using_spec << " " << c.style << " title " << quoted(c.title);
  }
  return gp.str() + "\n";
}

/// A panel of the motion chart. Position and speed are states at the sample instants (the
/// Euler update is linear in between: lines); acceleration and forces hold over the step
/// that follows their instant (steps).
struct Panel {
  std::string ylabel;
  int column = 0;
  const char* style;
  const char* offsets;  ///< room above (and below) the curves
};

const std::vector<Panel> kMotionPanels{
    {"distance [m]", 2, "lines", "0, 0, graph 0.08, 0"},
    {"velocity [m/s]", 3, "lines", "0, 0, graph 0.08, 0"},
    {"acceleration [m/s²]", 4, "steps", "0, 0, graph 0.08, graph 0.05"}};

/// The time axis: from 0 to a little past the last sample of any run.
double axis_end_s(const std::vector<const PlotRun*>& runs) {
  double end = 0.0;
  for (const PlotRun* run : runs) {
    for (const VehicleSeries& v : run->vehicles) end = std::max(end, v.samples.back().time_s);
  }
  // A little room past the end, so the last step's value shows beside the right border.
  return end > 0.0 ? end * 1.025 : 1.0;
}

/// The power cut-off shared by every run, if they share one.
std::optional<double> common_cutoff_s(const std::vector<const PlotRun*>& runs) {
  const std::optional<double> first = runs.front()->cutoff_s;
  for (const PlotRun* run : runs) {
    if (run->cutoff_s != first) return std::nullopt;
  }
  return first;
}

/// A line's legend: the run (when several) and the vehicle (when several, or alone).
std::string curve_title(const PlotRun& run, std::size_t vehicle, bool several_runs) {
  const std::string& id = run.vehicles[vehicle].id;
  if (!several_runs) return "vehicle " + id;
  return run.vehicles.size() > 1 ? run.label + " " + id : run.label;
}

/// Three panels (distance, velocity, acceleration) sharing the time axis; one line per
/// run and vehicle; the legend in the distance panel, which rises from zero at the left.
std::string motion_script(const std::string& png, const std::string& title,
                          const std::vector<const PlotRun*>& runs) {
  std::ostringstream gp;
  gp << preamble(png, kStackedHeightPx) << "set multiplot layout 3,1 title " << quoted(title)
     << " font ',14'\n"
     << "set lmargin 11\nset rmargin 4\n"
     << "set xrange [0:" << num(axis_end_s(runs)) << "]\n";
  const std::optional<double> cutoff = common_cutoff_s(runs);
  for (std::size_t p = 0; p < kMotionPanels.size(); ++p) {
    const bool last = p + 1 == kMotionPanels.size();
    gp << cutoff_marker(cutoff, p == 1) << "set ylabel " << quoted(kMotionPanels[p].ylabel) << "\n"
       << "set offsets " << kMotionPanels[p].offsets << "\n"
       << (last ? "set xlabel 'time [s]'\n" : "unset xlabel\n")
       << (p == 0 ? "set key top left box opaque width 1\n" : "unset key\n");
    std::vector<Curve> curves;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      for (std::size_t v = 0; v < runs[r]->vehicles.size(); ++v) {
        curves.push_back({data_path(*runs[r]), v, "1:" + std::to_string(kMotionPanels[p].column),
                          std::string("with ") + kMotionPanels[p].style + " lw 2 dt " +
                              std::to_string(v + 1) + " lc rgb '" +
                              run_color(runs.size() > 1 ? r : v) + "'",
                          curve_title(*runs[r], v, runs.size() > 1)});
      }
    }
    gp << plot_command(curves);
  }
  gp << "unset multiplot\n";
  return gp.str();
}

struct ForceColumn {
  std::string name;
  int column = 0;
  std::string color;
  double Sample::*field;
};

const std::vector<ForceColumn> kForces{{"tractive force", 5, "#1f77b4", &Sample::tractive_n},
                                       {"rolling resistance", 6, "#d62728", &Sample::rolling_n},
                                       {"grade resistance", 7, "#2ca02c", &Sample::grade_n},
                                       {"inertia force", 8, "#ff7f0e", &Sample::inertia_n}};

/// The last sample with the supply on (the steady state the paper quotes), if any.
const Sample* last_powered(const VehicleSeries& vehicle) {
  const Sample* last = nullptr;
  for (const Sample& s : vehicle.samples) {
    if (s.powered) last = &s;
  }
  return last;
}

/// "ev2 tractive force: 1.601 N": the value at the last powered step (the key's title says
/// when that is).
std::string force_title(const ForceColumn& force, const VehicleSeries& vehicle, bool with_id) {
  std::string title = (with_id ? vehicle.id + " " : "") + force.name;
  if (const Sample* s = last_powered(vehicle)) title += ": " + fixed(s->*force.field, 3) + " N";
  return title;
}

/// The key's title: when its values are taken.
std::string forces_key_title(const PlotRun& run) {
  const Sample* s = last_powered(run.vehicles.front());
  if (s == nullptr) return "";
  return "values at t = " + num(s->time_s, 4) + " s, the last step before the power cut-off";
}

std::string forces_script(const std::string& png, const std::string& title, const PlotRun& run) {
  std::ostringstream gp;
  gp << preamble(png, kChartHeightPx) << "set title " << quoted(title) << " font ',14'\n"
     << "set xlabel 'time [s]'\nset ylabel 'force [N]'\n"
     << "set xrange [0:" << num(axis_end_s({&run})) << "]\n"
     << "set offsets 0, 0, graph 0.05, graph 0.05\n"
     << "set xzeroaxis lt -1 lw 1\n"
     << "set key below horizontal maxcols 4 width 1 title " << quoted(forces_key_title(run)) << "\n"
     << cutoff_marker(run.cutoff_s, true);
  std::vector<Curve> curves;
  for (std::size_t v = 0; v < run.vehicles.size(); ++v) {
    for (const ForceColumn& force : kForces) {
      curves.push_back(
          {data_path(run), v, "1:" + std::to_string(force.column),
           "with steps lw 2 dt " + std::to_string(v + 1) + " lc rgb '" + force.color + "'",
           force_title(force, run.vehicles[v], run.vehicles.size() > 1)});
    }
  }
  gp << plot_command(curves);
  return gp.str();
}

/// Fig. 8: tractive force against velocity while powered, one line per run and vehicle,
/// its steady state (the last powered sample) marked and labelled.
std::string tractive_script(const std::string& png, const std::vector<PlotRun>& runs) {
  std::ostringstream gp;
  gp << preamble(png, kChartHeightPx)
     << "set title 'Tractive force against velocity while powered (cf. paper Fig. 8)' font ',14'\n"
     << "set xlabel 'velocity [m/s]'\nset ylabel 'tractive force [N]'\n"
     << "set xrange [0:*]\nset yrange [0:*]\nset offsets 0, graph 0.08, graph 0.08, 0\n"
     << "set key top right box opaque\n";
  std::vector<Curve> curves;
  int label = 1;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (std::size_t v = 0; v < runs[r].vehicles.size(); ++v) {
      const VehicleSeries& vehicle = runs[r].vehicles[v];
      const std::string who = runs[r].label + (runs[r].vehicles.size() > 1 ? " " + vehicle.id : "");
      curves.push_back({data_path(runs[r]), v, "3:($9 > 0 ? $5 : NaN)",
                        "with linespoints lw 2 pt " +
                            std::to_string(5 + 2 * static_cast<int>(r % 4)) + " ps 1.1 dt " +
                            std::to_string(v + 1) + " lc rgb '" + run_color(r) + "'",
                        who});
      if (const Sample* s = last_powered(vehicle)) {
        gp << "set label " << label++ << " "
           << quoted(fixed(s->velocity_mps, 3) + " m/s, " + fixed(s->tractive_n, 3) + " N")
           << " at " << num(s->velocity_mps) << "," << num(s->tractive_n)
           << " right offset -1,-1.2 textcolor rgb '" << run_color(r) << "'\n";
      }
    }
  }
  gp << plot_command(curves);
  return gp.str();
}

// ---------------------------------------------------------------------------------------
// Running gnuplot: fork + exec, no shell.

std::string find_program(const std::string& name) {
  const char* env = std::getenv("PATH");
  std::stringstream path(env != nullptr && *env != '\0' ? env : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(path, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    struct stat info {};
    if (stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
        access(candidate.c_str(), X_OK) == 0) {
      return candidate.string();
    }
  }
  return "";
}

std::string last_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t^") != std::string::npos) last = line;
  }
  return last.empty() ? "no message" : last;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "ended abnormally";
}

/// The gnuplot executable on PATH. Throws PlotError if there is none.
std::string gnuplot_program() {
  const std::string gnuplot = find_program("gnuplot");
  if (gnuplot.empty()) {
    throw PlotError("gnuplot not found on PATH: install it (Debian: apt-get install gnuplot-nox)");
  }
  return gnuplot;
}

/// Runs `gnuplot script` in `dir`; its output goes to script.log, kept only on failure.
void run_gnuplot(const std::string& gnuplot, const fs::path& dir, const std::string& script) {
  const std::string dir_text = dir.string();
  const fs::path log = dir / (script + ".log");
  const std::string log_text = log.string();
  std::vector<char*> argv{const_cast<char*>(gnuplot.c_str()), const_cast<char*>(script.c_str()),
                          nullptr};
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) throw PlotError(std::string("cannot start gnuplot: ") + std::strerror(errno));
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_RDONLY);
    const int log_fd = open(log_text.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (null_fd < 0 || log_fd < 0 || chdir(dir_text.c_str()) != 0) _exit(126);
    dup2(null_fd, 0);
    dup2(log_fd, 1);
    dup2(log_fd, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw PlotError(std::string("waiting for gnuplot: ") + std::strerror(errno));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw PlotError((dir / script).string() + ": gnuplot " + describe_status(status) + ": " +
                    last_line(log) + " (see " + log_text + ")");
  }
  std::error_code ignored;
  fs::remove(log, ignored);
}

/// Where figures go and what draws them.
struct Canvas {
  fs::path dir;
  std::string gnuplot;
};

/// Writes `name`.gp, runs it and records `name`.png as a figure.
void draw(const Canvas& canvas, const std::string& name, const std::string& title, int run_index,
          const std::string& script, PlotOutput& output) {
  write_file(canvas.dir / (name + ".gp"), script, output);
  run_gnuplot(canvas.gnuplot, canvas.dir, name + ".gp");
  const fs::path png = canvas.dir / (name + ".png");
  if (!fs::is_regular_file(png)) throw PlotError(png.string() + ": gnuplot wrote no image");
  output.files.push_back(png.string());
  output.figures.push_back({png.string(), title, run_index});
}

std::string figure_ref(int number, const char* fallback) {
  return number > 0 ? "cf. paper Fig. " + std::to_string(number) : fallback;
}

std::string floor_suffix(const PlotRun& run) {
  return run.floor.description.empty() ? "" : ", " + run.floor.description;
}

/// The tables of the paper's figures; every other table is a component's.
bool is_paper_table(const std::string& topic) {
  for (const char* t : {"vehicle_kinematics", "vehicle_state", "motor_state", "terrain_state"})
    if (topic == t) return true;
  return false;
}

/// Panels of one figure: a component's outputs against time.
constexpr std::size_t kMaxComponentPanels = 8;

/// <stem>_<topic>.png for each component table of the run (a battery's, a controller's,
/// a second motor's): one panel per output, against time, each vehicle a curve; its data in
/// data/<stem>_<topic>.dat. Outputs past kMaxComponentPanels go into further figures
/// (<stem>_<topic>_2.png ...).
void draw_component_tables(const Canvas& canvas, const PlotRun& run, int run_index,
                           PlotOutput& output) {
  const Recording recording(run.db_path);
  for (const TopicInfo& topic : recording.topics()) {
    if (is_paper_table(topic.topic) || topic.columns.empty()) continue;
    // The data: time, then every output; one block per vehicle.
    std::map<std::string, std::vector<std::vector<double>>> by_vehicle;
    std::vector<std::string> order;
    const std::vector<std::string> columns = recording.columns(topic.topic);
    recording.for_each_row(topic.topic, [&](const std::vector<CellValue>& row) {
      std::vector<double> values;
      std::string vehicle;
      for (std::size_t c = 0; c < columns.size(); ++c) {
        if (columns[c] == "vehicle_id") {
          vehicle = text(row[c]);
        } else if (columns[c] == "sim_time_ns") {
          values.insert(values.begin(), number(row[c], recording, columns[c]) * 1e-9);
        } else if (columns[c] != "step") {
          values.push_back(number(row[c], recording, columns[c]));
        }
      }
      if (by_vehicle.find(vehicle) == by_vehicle.end()) order.push_back(vehicle);
      by_vehicle[vehicle].push_back(std::move(values));
    });
    if (order.empty()) continue;
    const std::string stem = run.stem + "_" + topic.topic;
    const std::string data = "data/" + stem + ".dat";
    std::ostringstream dat;
    dat << "# cosim plot: " << topic.topic << " of " << run.db_path << " (scenario "
        << run.scenario << ", writer " << topic.writer << "); one block per vehicle\n# columns: 1 time_s";
    for (std::size_t c = 0; c < topic.columns.size(); ++c)
      dat << ", " << c + 2 << ' ' << topic.columns[c] << " [" << topic.units[c] << "]";
    dat << "\n";
    for (std::size_t v = 0; v < order.size(); ++v) {
      if (v > 0) dat << "\n\n";
      dat << "# vehicle " << order[v] << " (index " << v << ")\n";
      for (const std::vector<double>& values : by_vehicle[order[v]]) {
        for (std::size_t c = 0; c < values.size(); ++c) dat << (c ? " " : "") << num(values[c]);
        dat << '\n';
      }
    }
    write_file(canvas.dir / data, dat.str(), output);
    for (std::size_t first = 0, part = 1; first < topic.columns.size();
         first += kMaxComponentPanels, ++part) {
      const std::size_t panels = std::min(kMaxComponentPanels, topic.columns.size() - first);
      const std::string name = part == 1 ? stem : stem + "_" + std::to_string(part);
      const std::string title = run.scenario + ": " + topic.topic + " (" + topic.writer + ", every " +
                                num(static_cast<double>(topic.period_ns) * 1e-6, 6) + " ms)";
      std::ostringstream gp;
      gp << preamble(name + ".png", static_cast<int>(std::max<std::size_t>(panels * 180, 420)))
         << "set multiplot layout " << panels << ",1 title " << quoted(title) << " font ',14'\n"
         << "set lmargin 12\nset rmargin 4\nset offsets 0, 0, graph 0.08, graph 0.05\n";
      for (std::size_t p = 0; p < panels; ++p) {
        const std::size_t c = first + p;
        gp << "set ylabel " << quoted(topic.columns[c] + " [" + topic.units[c] + "]") << "\n"
           << (p + 1 == panels ? "set xlabel 'time [s]'\n" : "unset xlabel\n")
           << (p == 0 && order.size() > 1 ? "set key top left box opaque\n" : "unset key\n");
        std::vector<Curve> curves;
        for (std::size_t v = 0; v < order.size(); ++v)
          curves.push_back({data, v, "1:" + std::to_string(c + 2),
                            "with steps lw 2 lc rgb '" + run_color(v) + "'", order[v]});
        gp << plot_command(curves);
      }
      gp << "unset multiplot\n";
      draw(canvas, name, title, run_index, gp.str(), output);
    }
  }
}

void draw_run(const Canvas& canvas, const PlotRun& run, int run_index, PlotOutput& output) {
  write_file(canvas.dir / data_path(run), data_file_text(run), output);
  const std::string motion_title =
      run.scenario + ": distance, velocity and acceleration (" +
      figure_ref(run.floor.motion_figure, "as the paper's Figs. 2, 4, 6") + floor_suffix(run) + ")";
  draw(canvas, run.stem + "_motion", motion_title, run_index,
       motion_script(run.stem + "_motion.png", motion_title, {&run}), output);
  const std::string forces_title =
      run.scenario + ": forces against time (" +
      figure_ref(run.floor.forces_figure, "as the paper's Figs. 3, 5, 7") + floor_suffix(run) + ")";
  draw(canvas, run.stem + "_forces", forces_title, run_index,
       forces_script(run.stem + "_forces.png", forces_title, run), output);
  draw_component_tables(canvas, run, run_index, output);
}

}  // namespace

PlotOutput draw_figures(const std::vector<std::string>& db_paths, const std::string& out_dir) {
  if (db_paths.empty()) throw RecordingError("cosim plot: no recording given");
  std::vector<PlotRun> runs;
  for (const std::string& path : db_paths) runs.push_back(load_run(path));
  name_runs(runs);
  const Canvas canvas{fs::path(out_dir), gnuplot_program()};
  fs::create_directories(canvas.dir / "data");
  PlotOutput output;
  for (std::size_t r = 0; r < runs.size(); ++r)
    draw_run(canvas, runs[r], static_cast<int>(r), output);
  draw(canvas, "tractive_vs_velocity",
       "Tractive force against velocity while powered (cf. paper Fig. 8)", -1,
       tractive_script("tractive_vs_velocity.png", runs), output);
  if (runs.size() > 1) {
    std::vector<const PlotRun*> all;
    for (const PlotRun& run : runs) all.push_back(&run);
    const std::string title =
        "Distance, velocity and acceleration of every run (cf. paper Figs. 2, 4, 6)";
    draw(canvas, "motion_comparison", title, -1, motion_script("motion_comparison.png", title, all),
         output);
  }
  return output;
}

void run_gnuplot_script(const std::string& dir, const std::string& script) {
  run_gnuplot(gnuplot_program(), fs::path(dir), script);
}

std::string gnuplot_number(double value) { return num(value); }

int plot_recordings(const std::vector<std::string>& db_paths, const std::string& out_dir) {
  try {
    const PlotOutput output = draw_figures(db_paths, out_dir);
    for (const std::string& file : output.files) std::cout << file << "\n";
    std::cout << std::flush;
    return kPlotOk;
  } catch (const RecordingError& e) {
    std::cerr << e.what() << std::endl;
    return kPlotBadInput;
  } catch (const std::exception& e) {
    std::cerr << "cosim plot: " << e.what() << std::endl;
    return kPlotFailed;
  }
}

}  // namespace cosim
