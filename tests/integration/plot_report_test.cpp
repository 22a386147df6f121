// `cosim plot` and `cosim report` on the paper's three floors, and their refusal of
// recordings they cannot read. Every run here is in-process: no DDS domain is used.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPaperFloors{"configs/paper/flat.yaml", "configs/paper/upslope.yaml",
                                            "configs/paper/downslope.yaml"};
const std::vector<std::string> kPaperScenarios{"paper-flat", "paper-upslope", "paper-downslope"};
constexpr std::uintmax_t kMinPngBytes = 8 * 1024;  ///< a drawn chart, not an empty canvas

// ---------------------------------------------------------------------------------------
// Helpers, generic enough for any command that reads recordings.

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// Runs scenarios (paths relative to the source tree) in-process into a fresh folder; with
/// several, each lands in <folder>/<scenario name>.
std::string run_in_process(const std::vector<std::string>& scenarios, const std::string& name) {
  const std::string out = fresh_dir(name);
  std::vector<std::string> args{"run"};
  for (const std::string& s : scenarios) args.push_back(source_path(s));
  args.insert(args.end(), {"--out", out, "--mode", "in-process"});
  const ProcessResult r = run_cosim(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

/// The three paper floors' run folders, in the order of kPaperScenarios.
std::vector<std::string> paper_run_dirs(const std::string& name) {
  const std::string root = run_in_process(kPaperFloors, name);
  std::vector<std::string> dirs;
  for (const std::string& scenario : kPaperScenarios) dirs.push_back(root + "/" + scenario);
  return dirs;
}

/// The file exists, starts with the PNG signature and holds a drawn chart.
void expect_png(const std::string& path) {
  ASSERT_TRUE(fs::is_regular_file(path)) << path;
  const std::string bytes = read_text(path);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_GT(fs::file_size(path), kMinPngBytes) << path;
}

/// The image targets of a Markdown page: ![alt](target).
std::vector<std::string> image_links(const std::string& markdown) {
  static const std::regex link(R"(!\[[^\]]*\]\(([^)\s]+)\))");
  std::vector<std::string> targets;
  for (auto it = std::sregex_iterator(markdown.begin(), markdown.end(), link);
       it != std::sregex_iterator(); ++it) {
    targets.push_back((*it)[1].str());
  }
  return targets;
}

/// A copy of `db_path` claiming schema version `version`.
std::string newer_schema_copy(const std::string& db_path, const std::string& copy_path,
                              int version = 99) {
  fs::copy_file(db_path, copy_path, fs::copy_options::overwrite_existing);
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(copy_path.c_str(), &db), SQLITE_OK);
  const std::string sql =
      "UPDATE metadata SET value = '" + std::to_string(version) + "' WHERE key = 'schema_version'";
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  EXPECT_EQ(sqlite3_changes(db), 1);
  sqlite3_close(db);
  return copy_path;
}

/// A run folder whose run.db cannot be read, beside a valid summary.json, and the problem
/// the one-line error must state.
struct BadRecording {
  std::string dir;
  std::string db_path;  ///< dir/run.db
  std::string problem;
};

/// Three such folders under `root`, made from the valid run folder `valid_dir`: run.db
/// missing, not SQLite (text), and of schema version 99.
std::vector<BadRecording> bad_recordings(const std::string& valid_dir, const std::string& root) {
  std::vector<BadRecording> bad;
  for (const char* name : {"missing", "text", "newer"}) {
    const std::string dir = root + "/" + name;
    fs::create_directories(dir);
    fs::copy_file(valid_dir + "/summary.json", dir + "/summary.json");
    bad.push_back({dir, dir + "/run.db", ""});
  }
  bad[0].problem = "no such file";
  write_text(bad[1].db_path, "this is a text file, not a database\n");
  bad[1].problem = "not a cosim recording";
  newer_schema_copy(valid_dir + "/run.db", bad[2].db_path);
  bad[2].problem = "schema version 99 is newer";
  return bad;
}

/// Exit code 2 and exactly one line on stderr, naming `file` and stating `problem`.
void expect_one_line_error(const ProcessResult& r, const std::string& file,
                           const std::string& problem) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.back(), '\n') << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
}

/// Runs `args_for(bad)` for each bad recording of `bad_recordings` and expects the refusal.
void expect_refuses_bad_recordings(
    const std::string& valid_dir, const std::string& name,
    const std::function<std::vector<std::string>(const BadRecording&)>& args_for) {
  for (const BadRecording& bad : bad_recordings(valid_dir, fresh_dir(name))) {
    SCOPED_TRACE(bad.problem);
    expect_one_line_error(run_cosim(args_for(bad)), bad.db_path, bad.problem);
  }
}

std::string summary_value(const std::string& run_dir, const char* key) {
  const nlohmann::json s = nlohmann::json::parse(read_text(run_dir + "/summary.json"));
  std::ostringstream out;
  out << std::fixed;
  out.precision(4);
  out << s["vehicles"]["ev1"][key].get<double>();
  return out.str();
}

// ---------------------------------------------------------------------------------------
// cosim plot

TEST(Plot, DrawsThePaperFiguresForEachFloorAndTheirComparison) {
  const std::vector<std::string> dirs = paper_run_dirs("plot-floors");
  const std::string out = fresh_dir("plot-floors-figures");
  std::vector<std::string> args{"plot"};
  for (const std::string& dir : dirs) args.push_back(dir + "/run.db");
  args.insert(args.end(), {"--out", out});
  const ProcessResult r = run_cosim(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");

  std::vector<std::string> images{"tractive_vs_velocity", "motion_comparison"};
  for (const std::string& scenario : kPaperScenarios) {
    images.push_back(scenario + "_motion");
    images.push_back(scenario + "_forces");
    EXPECT_GT(fs::file_size(out + "/data/" + scenario + ".dat"), 1000u) << scenario;
  }
  for (const std::string& image : images) {
    expect_png(out + "/" + image + ".png");
    EXPECT_TRUE(fs::is_regular_file(out + "/" + image + ".gp")) << image;
    EXPECT_NE(r.out.find(out + "/" + image + ".png\n"), std::string::npos) << r.out;
  }
}

TEST(Plot, OneRecordingGetsItsFiguresAndFig8ButNoComparison) {
  const std::string run = run_in_process({"configs/paper/upslope.yaml"}, "plot-one");
  const std::string out = fresh_dir("plot-one-figures");
  const ProcessResult r = run_cosim({"plot", run + "/run.db", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_png(out + "/paper-upslope_motion.png");
  expect_png(out + "/paper-upslope_forces.png");
  expect_png(out + "/tractive_vs_velocity.png");
  EXPECT_FALSE(fs::exists(out + "/motion_comparison.png"));
  // The script names the paper figure it redraws.
  EXPECT_NE(read_text(out + "/paper-upslope_forces.gp").find("Fig. 5"), std::string::npos);
}

TEST(Plot, ARecordingWhoseScenarioNoLongerLoadsIsDrawnAndSaysSo) {
  // A run whose terrain replayed a recording that is gone since.
  const std::string original = run_in_process({"configs/paper/flat.yaml"}, "plot-gone-original");
  const std::string dir = fresh_dir("plot-gone");
  std::string scenario = read_text(source_path("tests/fixtures/role_form/flat.yaml"));
  scenario.replace(scenario.find("terrain:\n"), 9, "terrain:\n  replay: " + original + "/run.db\n");
  std::ofstream(dir + "/replayed.yaml") << scenario;
  ASSERT_EQ(run_cosim({"run", dir + "/replayed.yaml", "--out", dir + "/run", "--mode",
                       "in-process"})
                .exit_code,
            0);
  fs::remove_all(original);
  const ProcessResult r = run_cosim({"plot", dir + "/run/run.db", "--out", dir + "/figures"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_png(dir + "/figures/paper-flat_motion.png");
  EXPECT_NE(r.err.find("the recorded scenario no longer loads"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no such recording"), std::string::npos) << r.err;
}

TEST(Plot, EachComponentTableGetsAFigureOfItsOutputsWithTheirUnits) {
  const std::string run =
      run_in_process({"configs/examples/observed_flat.yaml"}, "plot-components");
  const std::string out = fresh_dir("plot-components-figures");
  const ProcessResult r = run_cosim({"plot", run + "/run.db", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* table : {"camera_state", "cruise_state", "pack_state"}) {
    const std::string stem = out + "/paper-flat-observed_" + table;
    expect_png(stem + ".png");
    EXPECT_TRUE(fs::is_regular_file(out + "/data/paper-flat-observed_" + table + ".dat")) << table;
  }
  // One panel per output, labelled with its unit from the recording.
  const std::string pack = read_text(out + "/paper-flat-observed_pack_state.gp");
  EXPECT_NE(pack.find("'terminal_voltage_v [V]'"), std::string::npos) << pack;
  EXPECT_NE(pack.find("'soc [1]'"), std::string::npos) << pack;
  EXPECT_NE(pack.find("layout 7,1"), std::string::npos) << pack;
  // The data file holds every recorded step of the camera (50 ms, until the vehicle rests).
  const std::string camera = read_text(out + "/data/paper-flat-observed_camera_state.dat");
  EXPECT_GT(std::count(camera.begin(), camera.end(), '\n'), 150);
}

TEST(Plot, TheSameScenarioTwiceGetsTwoSetsOfFigures) {
  const std::string run = run_in_process({"configs/paper/flat.yaml"}, "plot-twice");
  const std::string out = fresh_dir("plot-twice-figures");
  const ProcessResult r = run_cosim({"plot", run + "/run.db", run + "/run.db", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_png(out + "/paper-flat_motion.png");
  expect_png(out + "/paper-flat-2_motion.png");
  expect_png(out + "/motion_comparison.png");
}

TEST(PlotErrors, UnreadableRecordingsGiveOneLineAndExitCode2) {
  const std::string valid = run_in_process({"configs/paper/flat.yaml"}, "plot-errors-run");
  const std::string out = fresh_dir("plot-errors-figures");
  expect_refuses_bad_recordings(valid, "plot-errors", [&](const BadRecording& bad) {
    return std::vector<std::string>{"plot", valid + "/run.db", bad.db_path, "--out", out};
  });
}

// ---------------------------------------------------------------------------------------
// cosim report

TEST(Report, OnePageWithTablesAgainstThePaperAndEveryFigure) {
  const std::vector<std::string> dirs = paper_run_dirs("report-floors");
  std::vector<std::string> args{"report"};
  args.insert(args.end(), dirs.begin(), dirs.end());
  const ProcessResult r = run_cosim(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // By default the page goes to the folder common to the runs.
  const fs::path report = fs::path(dirs[0]).parent_path() / "report.md";
  ASSERT_TRUE(fs::is_regular_file(report)) << r.out;
  const std::string md = read_text(report.string());
  EXPECT_NE(md.find("# cosim report: paper-flat, paper-upslope, paper-downslope"),
            std::string::npos);
  EXPECT_NE(md.find("| quantity | ours | paper | difference |"), std::string::npos) << md;
  EXPECT_NE(md.find("| quantity | paper-flat: paper | ours | paper-upslope: paper | ours |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| top speed [m/s] | " + summary_value(dirs[0], "top_speed_mps") + " | 1 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("in-process"), std::string::npos);

  const std::vector<std::string> links = image_links(md);
  EXPECT_EQ(links.size(), 2 * dirs.size() + 2) << md;
  for (const std::string& link : links) {
    EXPECT_EQ(link.rfind("figures/", 0), 0u) << link;  // relative, beside the page
    expect_png((report.parent_path() / link).string());
  }
}

TEST(Report, IsDeterministicAndHonoursOut) {
  const std::string run = run_in_process({"configs/paper/downslope.yaml"}, "report-twice");
  // Two pages at the same depth beside the run, so even their relative links agree.
  const std::string first = fresh_dir("report-twice-a") + "/page.md";
  const std::string second = fresh_dir("report-twice-b") + "/page.md";
  ASSERT_EQ(run_cosim({"report", run, "--out", first}).exit_code, 0);
  ASSERT_EQ(run_cosim({"report", run, "--out", second}).exit_code, 0);
  EXPECT_FALSE(fs::exists(run + "/report.md"));
  expect_png((fs::path(second).parent_path() / "figures/paper-downslope_forces.png").string());
  const std::string page = read_text(first);
  EXPECT_EQ(page, read_text(second));
  EXPECT_EQ(page.find("wall"), std::string::npos) << "wall time would make pages differ";
}

TEST(Report, OneRunFolderGetsItsPageInsideAndARunWithoutReferenceShowsOursOnly) {
  const std::string run = run_in_process({"configs/examples/hilly_track.yaml"}, "report-noref");
  const ProcessResult r = run_cosim({"report", run});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string md = read_text(run + "/report.md");
  EXPECT_NE(md.find("| quantity | ours |\n|---|---:|\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("| paper |"), std::string::npos) << md;
  for (const std::string& link : image_links(md)) expect_png(run + "/" + link);
}

TEST(ReportErrors, UnreadableRunFoldersGiveOneLineAndExitCode2) {
  const std::string valid = run_in_process({"configs/paper/flat.yaml"}, "report-errors-run");
  expect_refuses_bad_recordings(valid, "report-errors", [&](const BadRecording& bad) {
    return std::vector<std::string>{"report", valid, bad.dir};
  });

  const std::string root = fresh_dir("report-errors-folders");
  expect_one_line_error(run_cosim({"report", root + "/absent"}), root + "/absent",
                        "no such directory");
  const std::string no_summary = root + "/no-summary";
  fs::create_directories(no_summary);
  fs::copy_file(valid + "/run.db", no_summary + "/run.db");
  expect_one_line_error(run_cosim({"report", no_summary}), no_summary + "/summary.json",
                        "no such file");
  const std::string bad_summary = root + "/bad-summary";
  fs::create_directories(bad_summary);
  fs::copy_file(valid + "/run.db", bad_summary + "/run.db");
  write_text(bad_summary + "/summary.json", "{\"scenario\": \"paper-flat\"\n\n}\n");
  expect_one_line_error(run_cosim({"report", bad_summary}), bad_summary + "/summary.json",
                        "not a cosim summary");
}

}  // namespace
}  // namespace cosim::testing
