#include "cosim/report.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <locale>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cosim/plot.hpp"
#include "cosim/recording.hpp"
#include "cosim/scenario.hpp"
#include "cosim/summary.hpp"

namespace cosim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Exit codes, as host.hpp's ExitCode (not included: it pulls in Fast DDS).
constexpr int kReportOk = 0;
constexpr int kReportFailed = 1;
constexpr int kReportBadInput = 2;

/// One run folder, read back.
struct ReportRun {
  std::string dir;      ///< as given
  std::string db_path;  ///< dir/run.db
  Scenario scenario;    ///< rebuilt from metadata scenario_text
  RunSummary summary;   ///< from dir/summary.json
  std::string tool_version;
  std::string outcome;
  std::string scenario_file;
  double vehicle_period_s = 0.0;
};

// ---------------------------------------------------------------------------------------
// Reading a run folder.

Scenario recorded_scenario(const Recording& recording) {
  const std::string text = recording.metadata("scenario_text");
  if (text.empty()) throw RecordingError(recording.path() + ": no scenario_text in metadata");
  try {
    return parse_scenario(text, recording.path() + " (scenario_text)");
  } catch (const ScenarioError& e) {
    throw RecordingError(e.what());
  }
}

VehicleSummary vehicle_from_json(const json& v) {
  VehicleSummary out;
  out.top_speed_mps = v.at("top_speed_mps").get<double>();
  out.cruise_start_s = v.value("cruise_start_s", 0.0);
  const json& d = v.at("distance_m");
  out.distance_m.acceleration = d.at("acceleration").get<double>();
  out.distance_m.cruising = d.at("cruising").get<double>();
  out.distance_m.deceleration = d.at("deceleration").get<double>();
  out.distance_m.total = d.at("total").get<double>();
  out.power_off_time_s = v.at("power_off_time_s").get<double>();
  const json& stop = v.at("deceleration_time_s");
  if (!stop.is_null()) out.deceleration_time_s = stop.get<double>();
  out.deceleration_time_paper_convention_s =
      v.at("deceleration_time_paper_convention_s").get<double>();
  const json& f = v.at("steady_state_forces_n");
  out.steady_state_forces_n.tractive = f.at("tractive").get<double>();
  out.steady_state_forces_n.rolling = f.at("rolling").get<double>();
  out.steady_state_forces_n.grade = f.at("grade").get<double>();
  return out;
}

/// summary.json (the contract of README "summary.json fields") as a RunSummary.
RunSummary read_summary(const std::string& path) {
  if (!fs::is_regular_file(path)) throw RecordingError(path + ": no such file");
  std::ifstream in(path);
  try {
    const json j = json::parse(in);
    RunSummary s;
    s.scenario = j.at("scenario").get<std::string>();
    s.mode = j.at("mode").get<std::string>();
    s.steps = j.at("steps").get<long long>();
    s.sim_time_s = j.at("sim_time_s").get<double>();
    s.wall_time_s = j.value("wall_time_s", 0.0);
    for (const auto& [id, v] : j.at("vehicles").items()) s.vehicles[id] = vehicle_from_json(v);
    return s;
  } catch (const json::exception& e) {
    throw RecordingError(path + ": not a cosim summary (" + e.what() + ")");
  }
}

ReportRun load_run_dir(const std::string& dir) {
  if (!fs::exists(dir)) throw RecordingError(dir + ": no such directory");
  if (!fs::is_directory(dir)) throw RecordingError(dir + ": not a directory");
  ReportRun run;
  run.dir = dir;
  run.db_path = (fs::path(dir) / "run.db").string();
  const Recording recording(run.db_path);
  run.scenario = recorded_scenario(recording);
  const std::string summary_path = (fs::path(dir) / "summary.json").string();
  run.summary = read_summary(summary_path);
  if (run.summary.scenario != run.scenario.name) {
    throw RecordingError(summary_path + ": of scenario '" + run.summary.scenario +
                         "', but run.db records '" + run.scenario.name + "'");
  }
  run.tool_version = recording.metadata("tool_version", "unknown");
  run.outcome = recording.metadata("outcome", "unknown");
  run.scenario_file = recording.metadata("scenario_file");
  run.vehicle_period_s = static_cast<double>(recording.topic("vehicle_state").period_ns) * 1e-9;
  return run;
}

// ---------------------------------------------------------------------------------------
// Formatting.

std::string fixed(double value, int digits) {
  if (std::isnan(value)) return "–";
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << std::fixed;
  out.precision(digits);
  out << value;
  return out.str();
}

/// A value as short as it is written in the paper (0.42973, 1, 4.25).
std::string shortest(double value) {
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(6);
  out << value;
  return out.str();
}

std::string signed_fixed(double value, int digits) {
  return (value >= 0 ? "+" : "") + fixed(value, digits);
}

/// Relative to the reference; absolute where the reference is 0.
std::string difference(double ours, double reference) {
  if (std::isnan(ours)) return "–";
  if (reference == 0.0) return signed_fixed(ours - reference, 4) + " (absolute)";
  return signed_fixed((ours - reference) / std::abs(reference) * 100.0, 1) + " %";
}

std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string code(const std::string& text) { return "`" + text + "`"; }

/// One row of the results table: the same quantities, in the same order, as results_table.
struct Quantity {
  const char* label;
  const char* reference_key;
  double (*ours)(const VehicleSummary&);
};

const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> list{
      {"top speed [m/s]", "top_speed_mps", [](const VehicleSummary& v) { return v.top_speed_mps; }},
      {"distance, acceleration [m]", "distance_acceleration_m",
       [](const VehicleSummary& v) { return v.distance_m.acceleration; }},
      {"distance, cruising [m]", "distance_cruising_m",
       [](const VehicleSummary& v) { return v.distance_m.cruising; }},
      {"distance, powered [m]", "distance_powered_m",
       [](const VehicleSummary& v) { return v.distance_m.acceleration + v.distance_m.cruising; }},
      {"distance, deceleration [m]", "distance_deceleration_m",
       [](const VehicleSummary& v) { return v.distance_m.deceleration; }},
      {"distance, total [m]", "distance_total_m",
       [](const VehicleSummary& v) { return v.distance_m.total; }},
      {"deceleration time [s]", "deceleration_time_s",
       [](const VehicleSummary& v) { return v.deceleration_time_s.value_or(std::nan("")); }},
      {"deceleration time, paper convention [s]", "deceleration_time_paper_convention_s",
       [](const VehicleSummary& v) { return v.deceleration_time_paper_convention_s; }},
      {"steady tractive force [N]", "tractive_force_n",
       [](const VehicleSummary& v) { return v.steady_state_forces_n.tractive; }},
      {"steady rolling resistance [N]", "rolling_resistance_n",
       [](const VehicleSummary& v) { return v.steady_state_forces_n.rolling; }},
      {"steady grade resistance [N]", "grade_resistance_n",
       [](const VehicleSummary& v) { return v.steady_state_forces_n.grade; }},
  };
  return list;
}

const double* reference_of(const Scenario& scenario, const Quantity& q) {
  const auto found = scenario.reference.find(q.reference_key);
  return found == scenario.reference.end() ? nullptr : &found->second;
}

/// quantity | ours | paper | difference; without reference values, quantity | ours.
std::string results_markdown(const ReportRun& run, const VehicleSummary& v) {
  const bool has_reference = !run.scenario.reference.empty();
  std::ostringstream md;
  md << (has_reference ? "| quantity | ours | paper | difference |\n|---|---:|---:|---:|\n"
                       : "| quantity | ours |\n|---|---:|\n");
  for (const Quantity& q : quantities()) {
    const double ours = q.ours(v);
    md << "| " << q.label << " | " << fixed(ours, 4) << " |";
    if (has_reference) {
      const double* ref = reference_of(run.scenario, q);
      md << " " << (ref ? shortest(*ref) : "–") << " | " << (ref ? difference(ours, *ref) : "–")
         << " |";
    }
    md << "\n";
  }
  return md.str();
}

/// Every run (and vehicle) side by side: paper | ours for each.
std::string combined_markdown(const std::vector<ReportRun>& runs) {
  std::ostringstream head, rule;
  head << "| quantity |";
  rule << "|---|";
  for (const ReportRun& run : runs) {
    for (const auto& [id, v] : run.summary.vehicles) {
      const std::string who = run.scenario.name + (run.summary.vehicles.size() > 1 ? " " + id : "");
      head << " " << cell(who) << ": paper | ours |";
      rule << "---:|---:|";
    }
  }
  std::ostringstream md;
  md << head.str() << "\n" << rule.str() << "\n";
  for (const Quantity& q : quantities()) {
    md << "| " << q.label << " |";
    for (const ReportRun& run : runs) {
      const double* ref = reference_of(run.scenario, q);
      for (const auto& [id, v] : run.summary.vehicles) {
        md << " " << (ref ? shortest(*ref) : "–") << " | " << fixed(q.ours(v), 4) << " |";
      }
    }
    md << "\n";
  }
  return md.str();
}

std::string relative_link(const std::string& file, const fs::path& report_dir) {
  return fs::weakly_canonical(file)
      .lexically_relative(fs::weakly_canonical(report_dir))
      .generic_string();
}

std::string figures_markdown(const PlotOutput& plots, int run_index, const fs::path& report_dir) {
  std::ostringstream md;
  for (const Figure& f : plots.figures) {
    if (f.run_index != run_index) continue;
    md << "![" << f.title << "](" << relative_link(f.png_path, report_dir) << ")\n\n";
  }
  return md.str();
}

std::string how_it_ran(const ReportRun& run, const fs::path& report_dir) {
  std::ostringstream md;
  md << "Mode **" << run.summary.mode << "**: " << run.summary.steps << " vehicle steps of "
     << shortest(run.vehicle_period_s) << " s, " << fixed(run.summary.sim_time_s, 3)
     << " s simulated; supply on from " << shortest(to_seconds(run.scenario.drive.power_on_ns))
     << " s to the cut-off at " << shortest(to_seconds(run.scenario.drive.cutoff_ns))
     << " s, then coasting; outcome: " << run.outcome << ". Vehicles: ";
  std::string ids;
  for (const auto& [id, v] : run.summary.vehicles) ids += (ids.empty() ? "" : ", ") + code(id);
  md << ids << ". Recorded by cosim " << run.tool_version << " in "
     << code(relative_link(run.db_path, report_dir));
  if (!run.scenario_file.empty()) md << " from " << code(run.scenario_file);
  md << ".\n\n";
  return md.str();
}

std::string run_section(const ReportRun& run, int index, const PlotOutput& plots,
                        const fs::path& report_dir) {
  std::ostringstream md;
  md << "## " << run.scenario.name << "\n\n";
  if (!run.scenario.description.empty()) md << run.scenario.description << ".\n\n";
  md << how_it_ran(run, report_dir);
  const bool several = run.summary.vehicles.size() > 1;
  md << "### Results";
  if (!run.scenario.reference_source.empty()) md << " against " << run.scenario.reference_source;
  md << "\n\n";
  for (const auto& [id, v] : run.summary.vehicles) {
    if (several) md << "#### " << id << "\n\n";
    md << results_markdown(run, v) << "\n";
  }
  md << "### Figures\n\n" << figures_markdown(plots, index, report_dir);
  return md.str();
}

std::string header(const std::vector<ReportRun>& runs, const fs::path& report_dir) {
  std::string names;
  for (const ReportRun& run : runs) names += (names.empty() ? "" : ", ") + run.scenario.name;
  std::ostringstream md;
  md << "# cosim report: " << names << "\n\n"
     << "| scenario | description | mode | run folder |\n|---|---|---|---|\n";
  for (const ReportRun& run : runs) {
    md << "| " << code(run.scenario.name) << " | " << cell(run.scenario.description) << " | "
       << run.summary.mode << " | " << code(relative_link(run.dir, report_dir) + "/") << " |\n";
  }
  md << "\nResults are read from each run's summary.json, figures drawn from its run.db. "
        "\"paper\" is the scenario's reference value; the difference is relative to it, "
        "absolute where it is 0.\n\n";
  return md.str();
}

std::string report_markdown(const std::vector<ReportRun>& runs, const PlotOutput& plots,
                            const fs::path& report_dir) {
  std::ostringstream md;
  md << header(runs, report_dir);
  if (runs.size() > 1) md << "## Side by side\n\n" << combined_markdown(runs) << "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    md << run_section(runs[i], static_cast<int>(i), plots, report_dir);
  }
  md << (runs.size() > 1 ? "## Every run together\n\n" : "## Tractive force against velocity\n\n")
     << figures_markdown(plots, -1, report_dir);
  std::string text = md.str();
  while (text.size() >= 2 && text[text.size() - 1] == '\n' && text[text.size() - 2] == '\n') {
    text.pop_back();
  }
  return text;
}

/// An absolute, normalised folder path without a trailing separator.
fs::path folder(const std::string& dir) {
  fs::path path = fs::absolute(dir).lexically_normal();
  if (!path.has_filename() && path.has_relative_path()) path = path.parent_path();
  return path;
}

fs::path common_prefix(const fs::path& a, const fs::path& b) {
  fs::path out;
  for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end() && *i == *j; ++i, ++j) {
    out /= *i;
  }
  return out;
}

}  // namespace

void write_text(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write: " + std::strerror(errno));
}

std::string default_report_path(const std::vector<std::string>& run_dirs) {
  fs::path common;
  for (std::size_t i = 0; i < run_dirs.size(); ++i) {
    const fs::path dir = folder(run_dirs[i]);
    common = i == 0 ? dir : common_prefix(common, dir);
  }
  return (common / "report.md").string();
}

int write_report(const std::vector<std::string>& run_dirs, const std::string& out_file) {
  try {
    if (run_dirs.empty()) throw RecordingError("cosim report: no run folder given");
    std::vector<ReportRun> runs;
    for (const std::string& dir : run_dirs) runs.push_back(load_run_dir(dir));
    const fs::path report =
        out_file.empty() ? fs::path(default_report_path(run_dirs)) : fs::path(out_file);
    const fs::path report_dir = fs::absolute(report).parent_path();
    std::vector<std::string> db_paths;
    for (const ReportRun& run : runs) db_paths.push_back(run.db_path);
    const PlotOutput plots = draw_figures(db_paths, (report_dir / "figures").string());
    write_text(report, report_markdown(runs, plots, report_dir) + "\n");
    for (const std::string& file : plots.files) std::cout << file << "\n";
    std::cout << report.string() << std::endl;
    return kReportOk;
  } catch (const RecordingError& e) {
    std::cerr << e.what() << std::endl;
    return kReportBadInput;
  } catch (const std::exception& e) {
    std::cerr << "cosim report: " << e.what() << std::endl;
    return kReportFailed;
  }
}

}  // namespace cosim
