// `cosim sweep`: a grid over the paper's floor against the closed form of its top speed,
// shards run through GNU parallel and collected into the unsharded table, distributed
// runs two at a time equal to in-process ones, failed runs recorded and resumed, bad
// sweep files refused before anything starts, Ctrl-C keeping the finished runs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

constexpr const char* kExample = "configs/examples/sweep_mass_slope.yaml";

/// sweep.csv as rows of cells (header first); no cell of these tables holds a comma.
std::vector<std::vector<std::string>> read_table(const std::string& dir) {
  std::ifstream in(dir + "/sweep.csv");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  return rows;
}

/// The table without its wall-clock column (the one thing two runs of a sweep differ in).
std::vector<std::vector<std::string>> without_wall_time(
    std::vector<std::vector<std::string>> rows) {
  if (rows.empty()) return rows;
  const auto& header = rows.front();
  const auto at = std::find(header.begin(), header.end(), "wall_time_s");
  if (at == header.end()) return rows;
  const std::size_t k = static_cast<std::size_t>(at - header.begin());
  for (auto& row : rows)
    if (row.size() > k) row.erase(row.begin() + static_cast<std::ptrdiff_t>(k));
  return rows;
}

std::size_t column(const std::vector<std::vector<std::string>>& rows, const std::string& name) {
  const auto& header = rows.front();
  const auto at = std::find(header.begin(), header.end(), name);
  EXPECT_NE(at, header.end()) << name;
  return static_cast<std::size_t>(at - header.begin());
}

std::string write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

/// The example's 24 runs, in-process, once per test binary.
const std::string& example_in_process() {
  static const std::string dir = [] {
    const std::string d = fresh_dir("sweep-example") + "/out";
    const ProcessResult r =
        run_cosim({"sweep", source_path(kExample), "--out", d, "--mode", "in-process"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return d;
  }();
  return dir;
}

TEST(Sweep, EachTopSpeedOfTheMassSlopeGridIsItsClosedForm) {
  const auto rows = read_table(example_in_process());
  ASSERT_EQ(rows.size(), 25u);
  const std::size_t mass = column(rows, "components.vehicle.mass_kg");
  const std::size_t slope = column(rows, "components.terrain.segments[0].slope_deg");
  const std::size_t top = column(rows, "vehicles.ev1.top_speed_mps");
  const std::size_t code = column(rows, "exit_code");
  // Table 1: F_t = 2.8 N - (K_m / r) v with K_m = 0.0284 N.m.s/m, r = 0.024 m; mu = 0.136,
  // g = 9.81. Euler steps of h = 0.2 s bring v towards v* = (F_max - m g (sin + mu cos)) /
  // (K_m / r) by the factor (1 - h c / m) a step: after the 50 powered steps the top speed
  // is v* (1 - (1 - h c / m)^50), or 0 where the motor cannot overcome the slope.
  const double c = 0.0284 / 0.024;
  std::size_t moving = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r][code], "0") << "run " << rows[r][0];
    const double m = std::stod(rows[r][mass]);
    const double theta = std::stod(rows[r][slope]) * M_PI / 180.0;
    const double resistance = m * 9.81 * (std::sin(theta) + 0.136 * std::cos(theta));
    const double v_star = std::max(0.0, (2.8 - resistance) / c);
    const double expected = v_star * (1.0 - std::pow(1.0 - 0.2 * c / m, 50));
    EXPECT_NEAR(std::stod(rows[r][top]), expected, 1e-9 * std::max(1.0, expected))
        << "mass " << m << ", slope " << rows[r][slope];
    moving += v_star > 0.0;
  }
  EXPECT_EQ(moving, 19u);  // five of the 24 cannot climb their slope
  // The row order: the last parameter varies fastest.
  EXPECT_EQ(rows[1][mass], "0.8");
  EXPECT_EQ(rows[1][slope], "-5");
  EXPECT_EQ(rows[2][slope], "-3");
  EXPECT_EQ(rows[24][mass], "2");
  // Each run's folder holds its recording and the scenario it ran.
  EXPECT_TRUE(fs::exists(example_in_process() + "/runs/23/run.db"));
  std::ifstream scenario(example_in_process() + "/runs/23/scenario.yaml");
  std::stringstream text;
  text << scenario.rdbuf();
  EXPECT_NE(text.str().find("mass_kg: 2 "), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("slope_deg: 5,"), std::string::npos) << text.str();
}

TEST(Sweep, PlotDrawsEachFigureAgainstEachParameter) {
  const std::string dir = example_in_process();
  const ProcessResult r = run_cosim({"plot", dir, "--out", dir + "/plots"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string stem :
       {"vehicles_ev1_top_speed_mps_vs_components_terrain_segments_0__slope_deg",
        "vehicles_ev1_top_speed_mps_vs_components_vehicle_mass_kg"}) {
    const std::string png = dir + "/plots/" + stem + ".png";
    ASSERT_TRUE(fs::exists(png)) << r.out;
    std::ifstream in(png, std::ios::binary);
    char magic[4] = {};
    in.read(magic, 4);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
    // One line per mass against the slope: four blocks of six points.
    std::ifstream data(dir + "/plots/data/" + stem + ".dat");
    std::string line;
    int points = 0, blocks = 0;
    while (std::getline(data, line)) {
      if (line.rfind("# ", 0) == 0)
        ++blocks;
      else if (!line.empty())
        ++points;
    }
    EXPECT_EQ(points, 24) << stem;
    EXPECT_EQ(blocks, stem.find("slope") != std::string::npos ? 4 : 6) << stem;
  }
  EXPECT_FALSE(fs::exists(dir + "/plots/wall_time_s_vs_components_vehicle_mass_kg.png"));
}

TEST(Sweep, ThreeShardsThroughGnuParallelCollectIntoTheUnshardedTable) {
  const std::string dir = fresh_dir("sweep-shards");
  const ProcessResult shards =
      run_program({"parallel", "--will-cite", "--halt", "now,fail=1", COSIM_BINARY, "sweep",
                   source_path(kExample), "--out", dir + "/shard{}", "--mode", "in-process",
                   "--shard", "{}/3", ":::", "1", "2", "3"});
  ASSERT_EQ(shards.exit_code, 0) << shards.out << shards.err;
  for (int k = 1; k <= 3; ++k)
    EXPECT_EQ(read_table(dir + "/shard" + std::to_string(k)).size(), 25u);  // all rows, 8 run
  const ProcessResult collected = run_cosim({"sweep", "--collect", dir + "/shard1", dir + "/shard2",
                                             dir + "/shard3", "--out", dir + "/all"});
  ASSERT_EQ(collected.exit_code, 0) << collected.err;
  const auto all = without_wall_time(read_table(dir + "/all"));
  ASSERT_EQ(all.size(), 25u);
  EXPECT_GT(all.front().size(), 10u);
  EXPECT_EQ(all, without_wall_time(read_table(example_in_process())));
  // A shard on its own is not the sweep: collecting one names the runs missing.
  const ProcessResult partial =
      run_cosim({"sweep", "--collect", dir + "/shard2", "--out", dir + "/partial"});
  EXPECT_EQ(partial.exit_code, 1) << partial.err;
  EXPECT_NE(partial.err.find("16 runs are in none of the folders"), std::string::npos)
      << partial.err;
}

TEST(Sweep, DistributedRunsTwoAtATimeGiveTheInProcessTable) {
  const std::string dir = fresh_dir("sweep-distributed");
  const std::string sweep = write_file(
      dir + "/small.yaml", "sweep: small\nscenario: " + source_path("configs/paper/flat.yaml") +
                               "\ngrid:\n  vehicle.mass_kg: [1.0, 1.4]\n  "
                               "terrain.segments[0].rolling_coefficient: [0.1, 0.15]\n");
  const ProcessResult local =
      run_cosim({"sweep", sweep, "--out", dir + "/local", "--mode", "in-process"});
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const ProcessResult spread =
      run_cosim({"sweep", sweep, "--out", dir + "/spread", "--jobs", "2", "--domain", "59"});
  ASSERT_EQ(spread.exit_code, 0) << spread.err;
  auto a = without_wall_time(read_table(dir + "/local"));
  auto b = without_wall_time(read_table(dir + "/spread"));
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a, b);
  // And every run's recording, bit for bit.
  for (int i = 0; i < 4; ++i) {
    const std::string run = "/runs/" + std::to_string(i) + "/run.db";
    expect_tables_identical(dir + "/spread" + run, dir + "/local" + run, 40);
  }
}

TEST(Sweep, AFailedRunIsRecordedAndResumeRunsOnlyWhatIsMissingOrFailed) {
  const std::string dir = fresh_dir("sweep-failed");
  // Run 1's FMU fails at step 42; run 0's never does.
  const std::string base =
      write_file(dir + "/base.yaml",
                 "scenario: failing\ncomponents:\n"
                 "  lag:\n    kind: fmu\n    fmu: " +
                     std::string(COSIM_TEST_FMU_DIR) +
                     "/FirstOrderLag.fmu\n    period_ms: 10\n"
                     "  boom:\n    kind: fmu\n    fmu: " +
                     std::string(COSIM_TEST_FMU_DIR) +
                     "/FailAt.fmu\n    period_ms: 10\n"
                     "    parameters: { fail_step: 1000 }\n"
                     "connections:\n  - { from: lag.y, to: boom.u }\nend:\n  max_time_s: 1.0\n");
  const std::string sweep = write_file(
      dir + "/sweep.yaml", "scenario: base.yaml\ngrid:\n  boom.fail_step: [1000, 42, 2000]\n");
  const ProcessResult first =
      run_cosim({"sweep", sweep, "--out", dir + "/out", "--mode", "in-process"});
  EXPECT_EQ(first.exit_code, 1) << first.err;
  EXPECT_NE(first.err.find("run 1 (boom.fail_step=42) failed (1)"), std::string::npos) << first.err;
  auto rows = read_table(dir + "/out");
  ASSERT_EQ(rows.size(), 4u);
  const std::size_t code = column(rows, "exit_code");
  const std::size_t steps = column(rows, "steps");
  EXPECT_EQ(rows[1][code], "0");
  EXPECT_EQ(rows[1][steps], "101");
  EXPECT_EQ(rows[2][code], "1");
  EXPECT_EQ(rows[2][steps], "");  // no figures for a failed run
  EXPECT_EQ(rows[3][code], "0");
  {
    std::ifstream csv(dir + "/out/sweep.csv");
    std::stringstream text;
    text << csv.rdbuf();
    EXPECT_NE(text.str().find("failing on purpose at step 42"), std::string::npos) << text.str();
  }
  // --resume runs run 1 again, and only it.
  const auto untouched = fs::last_write_time(dir + "/out/runs/0/result.json");
  const ProcessResult again =
      run_cosim({"sweep", sweep, "--out", dir + "/out", "--mode", "in-process", "--resume"});
  EXPECT_EQ(again.exit_code, 1) << again.err;
  EXPECT_NE(again.err.find("1 runs (grid), "), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(dir + "/out/runs/0/result.json"), untouched);
  EXPECT_EQ(read_table(dir + "/out").size(), 4u);
  // --resume into a folder of another sweep is refused.
  const std::string other =
      write_file(dir + "/other.yaml", "scenario: base.yaml\ngrid:\n  boom.fail_step: [7]\n");
  const ProcessResult refused =
      run_cosim({"sweep", other, "--out", dir + "/out", "--mode", "in-process", "--resume"});
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("holds another sweep"), std::string::npos) << refused.err;
}

TEST(Sweep, ABadSweepFileIsOneLineAndExit2BeforeAnythingStarts) {
  const std::string dir = fresh_dir("sweep-bad");
  const std::string flat = source_path("configs/paper/flat.yaml");
  struct Case {
    std::string text;
    std::string says;
  };
  const std::vector<Case> cases{
      {"scenario: " + flat + "\ngrid:\n  vehicle.mass_kg: [1, 2]\ngird: {}\n",
       "gird: unknown key; did you mean `grid`?"},
      {"grid:\n  vehicle.mass_kg: [1]\n", "scenario: missing"},
      {"scenario: " + flat + "\n", "missing grid (values to combine) or random (ranges to sample)"},
      {"scenario: " + flat + "\ngrid:\n  vehicle.wheels: [4]\n",
       "grid.vehicle.wheels: not a parameter of"},
      {"scenario: " + flat + "\ngrid:\n  vehicle.mass_kg: [1, x]\n",
       "grid.vehicle.mass_kg[1]: expected a finite number, got `x`"},
      {"scenario: " + flat + "\ngrid:\n  vehicle.mass_kg: [1, -2]\n", "run 1 (vehicle.mass_kg=-2)"},
      {"scenario: " + flat + "\nrandom:\n  samples: 4\n  ranges:\n    vehicle.mass_kg: [2, 1]\n",
       "random.ranges.vehicle.mass_kg: LO must be below HI"},
      {"scenario: no-such.yaml\ngrid:\n  vehicle.mass_kg: [1]\n", "scenario: no such file"},
  };
  for (const Case& c : cases) {
    const std::string sweep = write_file(dir + "/bad.yaml", c.text);
    const ProcessResult r = run_cosim({"sweep", sweep, "--out", dir + "/out"});
    EXPECT_EQ(r.exit_code, 2) << c.text << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos)
        << "expected: " << c.says << "\ngot: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out")) << c.text;
  }
}

TEST(Sweep, RandomSamplesAreSeededAndWithinTheirRanges) {
  const std::string dir = fresh_dir("sweep-random");
  const std::string sweep = write_file(
      dir + "/random.yaml",
      "scenario: " + source_path("configs/paper/flat.yaml") +
          "\nrandom:\n  samples: 6\n  seed: 42\n  ranges:\n    vehicle.mass_kg: [0.8, 2.0]\n"
          "    terrain.segments[0].rolling_coefficient: [0.1, 0.16]\n");
  const ProcessResult a = run_cosim({"sweep", sweep, "--out", dir + "/a", "--mode", "in-process"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const ProcessResult b =
      run_cosim({"sweep", sweep, "--out", dir + "/b", "--mode", "in-process", "--jobs", "1"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto rows = read_table(dir + "/a");
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(without_wall_time(rows), without_wall_time(read_table(dir + "/b")));
  std::set<std::string> masses;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double mass = std::stod(rows[r][1]), rolling = std::stod(rows[r][2]);
    EXPECT_GE(mass, 0.8);
    EXPECT_LT(mass, 2.0);
    EXPECT_GE(rolling, 0.1);
    EXPECT_LT(rolling, 0.16);
    masses.insert(rows[r][1]);
  }
  EXPECT_EQ(masses.size(), 6u);
}

TEST(Sweep, CtrlCStopsEveryRunAndKeepsTheFinishedOnes) {
  const std::string dir = fresh_dir("sweep-interrupt");
  // Each run: every role at 10 ms for 200 s, distributed: a few seconds each.
  const std::string base = write_file(
      dir + "/base.yaml",
      "scenario: interrupted\n"
      "motor: { period_ms: 10, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }\n"
      "vehicle: { period_ms: 10 }\nterrain: { period_ms: 10 }\ndrive: { cutoff_s: 150 }\n"
      "end: { max_time_s: 200, stop_when_at_rest: false }\n");
  const std::string sweep = write_file(
      dir + "/sweep.yaml", "scenario: " + base + "\ngrid:\n  drive.cutoff_s: [1, 2, 3, 4]\n");
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"sweep", sweep, "--out", dir + "/out", "--jobs", "1", "--domain", "61"});
  // Until the first run has finished and the second has started (bounded): then interrupt.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir + "/out/runs/1/log.txt") && std::chrono::steady_clock::now() < deadline &&
         run.running())
    std::this_thread::yield();
  ASSERT_TRUE(fs::exists(dir + "/out/runs/0/result.json")) << "the first run never finished";
  ASSERT_TRUE(fs::exists(dir + "/out/runs/1/log.txt")) << "the second run never started";
  ASSERT_TRUE(run.running()) << "the sweep ended before it could be interrupted";
  ASSERT_EQ(kill(run.pid, SIGINT), 0);
  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  EXPECT_TRUE(processes_matching(dir + "/out").empty()) << "a run was left running";
  const auto rows = read_table(dir + "/out");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[1][column(rows, "exit_code")], "0");
  EXPECT_EQ(integrity_check(dir + "/out/runs/0/run.db"), "ok");
  EXPECT_EQ(rows[2][column(rows, "exit_code")], "130");
}

}  // namespace
}  // namespace cosim::testing
