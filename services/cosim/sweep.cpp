// `cosim sweep`: the plan (sweep.json), one `cosim run` process per run in runs/<index>/
// (scenario.yaml, log.txt, result.json, and the run's own run.db and summary.json), and
// the table of them all (sweep.csv), also from shards run elsewhere (--collect).
#include "cosim/sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "cosim/host.hpp"
#include "cosim/plot.hpp"
#include "cosim/report.hpp"
#include "cosim/progress.hpp"
#include "cosim/scenario_error.hpp"
#include "cosim/spawn.hpp"

namespace cosim {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kMaxRuns = 100000;
const std::vector<std::string> kSweepKeys{"sweep", "description", "scenario", "grid", "random"};
const std::vector<std::string> kRandomKeys{"samples", "seed", "ranges"};

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& problem,
                       const YAML::Node& at) {
  fail_scenario(file, key, problem, line_of(at));
}

void check_keys(const std::string& file, const std::string& where, const YAML::Node& map,
                const std::vector<std::string>& known) {
  for (const auto& item : map) {
    const std::string key = item.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    const std::string hint = did_you_mean(key, known);
    fail(file, where.empty() ? key : where + "." + key,
         "unknown key" + (hint.empty() ? " (known keys: " + list + ")" : hint), item.first);
  }
}

double number_at(const std::string& file, const std::string& key, const YAML::Node& node) {
  if (!node.IsScalar()) fail(file, key, "expected a number", node);
  const auto value = parse_fit_number(node.Scalar());
  if (!value || !std::isfinite(*value))
    fail(file, key, "expected a finite number, got `" + node.Scalar() + "`", node);
  return *value;
}

/// The base scenario's number at `path` (ScenarioError naming the sweep file and key).
ScenarioNumber base_number(const SweepPlan& plan, const std::string& key, const YAML::Node& at,
                           const std::string& path) {
  try {
    return find_scenario_number(plan.base_text, plan.base_path, path);
  } catch (const ScenarioError& e) {
    fail(plan.file, key, "not a parameter of " + plan.base_path + ": " + e.what(), at);
  }
}

std::string shortest(double value) { return shortest_number(value); }

/// "mass_kg=0.8, slope_deg=-5": a run's values, for messages.
std::string values_text(const SweepPlan& plan, std::size_t index) {
  std::string out;
  for (std::size_t k = 0; k < plan.paths.size(); ++k)
    out += (k ? ", " : "") + plan.paths[k] + "=" + shortest(plan.runs[index][k]);
  return out;
}

Json plan_json(const SweepPlan& plan) {
  Json runs = Json::array();
  for (const auto& values : plan.runs) runs.push_back(values);
  return {{"sweep", plan.name},    {"file", plan.file}, {"scenario", plan.base_path},
          {"method", plan.method}, {"seed", plan.seed}, {"parameters", plan.paths},
          {"runs", runs}};
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// One run's outcome as result.json keeps it.
struct RunResult {
  bool present = false;
  int exit_code = -1;
  std::string message;
  double wall_time_s = 0.0;
};

RunResult read_result(const fs::path& run_dir) {
  RunResult r;
  std::error_code ec;
  if (!fs::exists(run_dir / "result.json", ec)) return r;
  try {
    const Json j = Json::parse(read_text(run_dir / "result.json"));
    r.present = true;
    r.exit_code = j.at("exit_code").get<int>();
    r.message = j.value("message", "");
    r.wall_time_s = j.value("wall_time_s", 0.0);
  } catch (const std::exception&) {
    r.present = false;  // half written: run it again
  }
  return r;
}

/// What a failed run's log says last: its last error line, else its last line.
std::string last_error(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("[error]") != std::string::npos) error = line;
  }
  std::string out = error.empty() ? last : error;
  // Without the log format's time and tag.
  if (out.size() > 15 && out[0] == '[') {
    const auto tag_end = out.find("] ", out.find("] ", out.find("] ") + 2) + 2);
    if (tag_end != std::string::npos) out = out.substr(tag_end + 2);
  }
  return out;
}

/// The numbers of a summary.json, flattened: "steps", "vehicles.ev1.top_speed_mps", ...
void flatten(const Json& j, const std::string& prefix,
             std::vector<std::pair<std::string, double>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      flatten(*it, key, out);
    else if (it->is_number())
      out.emplace_back(key, it->get<double>());
  }
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

/// sweep.csv from the runs' folders under `run_dirs` (index -> folder; absent: missing).
std::string sweep_table(const SweepPlan& plan, const std::map<std::size_t, fs::path>& run_dirs) {
  std::vector<std::string> figures;
  std::map<std::size_t, std::map<std::string, double>> values;
  for (const auto& [index, dir] : run_dirs) {
    std::error_code ec;
    if (!fs::exists(dir / "summary.json", ec)) continue;
    std::vector<std::pair<std::string, double>> flat;
    try {
      flatten(Json::parse(read_text(dir / "summary.json")), "", flat);
    } catch (const std::exception&) {
      continue;
    }
    for (const auto& [key, value] : flat) {
      if (std::find(figures.begin(), figures.end(), key) == figures.end()) figures.push_back(key);
      values[index][key] = value;
    }
  }
  std::ostringstream out;
  out << "index";
  for (const std::string& p : plan.paths) out << "," << csv_cell(p);
  out << ",exit_code,message";
  for (const std::string& f : figures) out << "," << csv_cell(f);
  out << "\n";
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    out << i;
    for (double v : plan.runs[i]) out << "," << shortest(v);
    const auto dir = run_dirs.find(i);
    const RunResult r = dir == run_dirs.end() ? RunResult{} : read_result(dir->second);
    out << "," << (r.present ? std::to_string(r.exit_code) : "") << ","
        << csv_cell(r.present ? r.message : "not run");
    for (const std::string& f : figures) {
      out << ",";
      const auto run = values.find(i);
      if (r.present && r.exit_code == 0 && run != values.end() && run->second.count(f))
        out << shortest(run->second.at(f));
    }
    out << "\n";
  }
  return out.str();
}

/// A `cosim run` of one sweep run, its output in log.txt.
struct RunningChild {
  std::size_t index = 0;
  std::size_t slot = 0;
  pid_t pid = -1;
  Clock::time_point started;
};

/// The progress line, on a terminal only.
class SweepProgress {
 public:
  SweepProgress(std::string name, std::size_t total) : name_(std::move(name)), total_(total) {
    enabled_ = stderr_is_terminal();
  }
  ~SweepProgress() { finish(); }
  void update(std::size_t done, std::size_t failed, std::size_t running) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::string left = "";
    if (done > 0)
      left = ", about " +
             std::to_string(static_cast<long>(elapsed / static_cast<double>(done) *
                                              static_cast<double>(total_ - done))) +
             " s left";
    std::fprintf(stderr, "\r\033[Ksweep %s: %zu of %zu done, %zu failed, %zu running%s",
                 name_.c_str(), done, total_, failed, running, left.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (!drawn_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    drawn_ = false;
  }

 private:
  std::string name_;
  std::size_t total_;
  bool enabled_ = false;
  bool drawn_ = false;
  Clock::time_point start_ = Clock::now();
};

/// "K/N" as (K, N), 1 <= K <= N.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto k = parse_fit_number(text.substr(0, slash));
  const auto n =
      slash == std::string::npos ? std::nullopt : parse_fit_number(text.substr(slash + 1));
  if (!k || !n || *k != std::floor(*k) || *n != std::floor(*n) || *n < 1 || *k < 1 || *k > *n)
    throw std::invalid_argument("--shard " + text + ": expected K/N with 1 <= K <= N, e.g. 2/3");
  return {static_cast<std::size_t>(*k), static_cast<std::size_t>(*n)};
}

void write_checked(const fs::path& path, const std::string& text) { write_text(path, text); }

int collect_shards(const SweepOptions& options) {
  if (options.out_dir.empty()) throw std::invalid_argument("--collect needs --out DIR");
  std::optional<Json> plan;
  SweepPlan merged;
  std::map<std::size_t, fs::path> runs;
  std::map<std::size_t, RunResult> results;  // of the folder each run is taken from
  for (const std::string& dir : options.collect) {
    const fs::path file = fs::path(dir) / "sweep.json";
    std::error_code ec;
    if (!fs::exists(file, ec)) throw ScenarioError(dir, "-", "not a sweep folder (no sweep.json)");
    Json j = Json::parse(read_text(file));
    j.erase("shard");
    if (!plan) {
      plan = j;
      merged.name = j.at("sweep");
      merged.file = j.at("file");
      merged.base_path = j.at("scenario");
      merged.method = j.at("method");
      merged.paths = j.at("parameters").get<std::vector<std::string>>();
      for (const auto& r : j.at("runs")) merged.runs.push_back(r.get<std::vector<double>>());
    } else if (j != *plan) {
      throw ScenarioError(dir, "sweep.json",
                          "another sweep than " + options.collect.front() + "'s");
    }
    for (std::size_t i = 0; i < merged.runs.size(); ++i) {
      const fs::path run = fs::path(dir) / "runs" / std::to_string(i);
      const RunResult r = read_result(run);
      if (!r.present) continue;
      const auto have = results.find(i);
      if (have == results.end() || (have->second.exit_code != 0 && r.exit_code == 0)) {
        runs[i] = run;
        results[i] = r;
      }
    }
  }
  fs::create_directories(options.out_dir);
  Json out = *plan;
  write_checked(fs::path(options.out_dir) / "sweep.json", out.dump(2) + "\n");
  write_checked(fs::path(options.out_dir) / "sweep.csv", sweep_table(merged, runs));
  std::size_t failed = 0, missing = 0;
  for (std::size_t i = 0; i < merged.runs.size(); ++i) {
    const auto have = results.find(i);
    if (have == results.end())
      ++missing;
    else if (have->second.exit_code != 0)
      ++failed;
  }
  std::cout << "sweep " << merged.name << ": " << merged.runs.size() - failed - missing << " of "
            << merged.runs.size() << " runs succeeded, " << failed << " failed, " << missing
            << " in no shard; " << (fs::path(options.out_dir) / "sweep.csv").string() << "\n";
  if (missing > 0)
    spdlog::warn("sweep {}: {} runs are in none of the folders", merged.name, missing);
  return failed + missing == 0 ? kExitOk : kExitFailed;
}

}  // namespace

std::vector<double> unit_draws(std::uint64_t seed, std::size_t count) {
  std::mt19937_64 generator(seed);
  std::vector<double> out(count);
  for (double& u : out) u = static_cast<double>(generator() >> 11) * 0x1.0p-53;
  return out;
}

SweepPlan read_sweep(const std::string& path) {
  SweepPlan plan;
  plan.file = path;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(path, "-", "cannot open file");
  } catch (const YAML::Exception& e) {
    fail_scenario(path, "-", "not YAML: " + e.msg, e.mark.line + 1);
  }
  if (!root.IsMap()) throw ScenarioError(path, "-", "expected a map of sweep keys");
  check_keys(path, "", root, kSweepKeys);
  plan.name = root["sweep"] ? root["sweep"].as<std::string>() : fs::path(path).stem().string();
  if (!root["scenario"]) throw ScenarioError(path, "scenario", "missing (the base scenario file)");
  const fs::path given = root["scenario"].as<std::string>();
  plan.base_path = fs::absolute(given.is_absolute() ? given : fs::path(path).parent_path() / given)
                       .lexically_normal()
                       .string();
  {
    std::error_code ec;
    if (!fs::is_regular_file(plan.base_path, ec))
      fail(path, "scenario", "no such file: " + plan.base_path, root["scenario"]);
  }
  plan.base_text = read_text(plan.base_path);
  (void)parse_scenario(plan.base_text, plan.base_path);  // the base itself is sound
  if (YAML::Load(plan.base_text)["paths_relative_to"])
    fail(path, "scenario", "a base scenario with paths_relative_to cannot be swept",
         root["scenario"]);
  const bool grid = static_cast<bool>(root["grid"]), random = static_cast<bool>(root["random"]);
  if (grid == random)
    throw ScenarioError(path, grid ? "random" : "-",
                        grid ? "give either grid or random, not both"
                             : "missing grid (values to combine) or random (ranges to sample)");
  if (grid) {
    plan.method = "grid";
    const YAML::Node g = root["grid"];
    if (!g.IsMap() || g.size() == 0)
      fail(path, "grid", "expected a map of parameter paths to lists of values", g);
    std::vector<std::vector<double>> axes;
    for (const auto& item : g) {
      const std::string p = item.first.as<std::string>();
      const std::string key = "grid." + p;
      if (!item.second.IsSequence() || item.second.size() == 0)
        fail(path, key, "expected a non-empty list of values", item.second);
      std::vector<double> axis;
      for (std::size_t i = 0; i < item.second.size(); ++i)
        axis.push_back(number_at(path, key + "[" + std::to_string(i) + "]", item.second[i]));
      plan.numbers.push_back(base_number(plan, key, item.first, p));
      plan.paths.push_back(p);
      axes.push_back(axis);
    }
    std::size_t total = 1;
    for (const auto& axis : axes) {
      total *= axis.size();
      if (total > kMaxRuns)
        fail(path, "grid", "more than " + std::to_string(kMaxRuns) + " runs", g);
    }
    // Every combination, the last parameter varying fastest.
    for (std::size_t r = 0; r < total; ++r) {
      std::vector<double> values(axes.size());
      std::size_t rest = r;
      for (std::size_t k = axes.size(); k-- > 0;) {
        values[k] = axes[k][rest % axes[k].size()];
        rest /= axes[k].size();
      }
      plan.runs.push_back(values);
    }
  } else {
    plan.method = "random";
    const YAML::Node r = root["random"];
    if (!r.IsMap())
      fail(path, "random", "expected {samples: N, seed: S, ranges: {PATH: [LO, HI]}}", r);
    check_keys(path, "random", r, kRandomKeys);
    if (!r["samples"]) fail(path, "random.samples", "missing (how many runs)", r);
    const double samples = number_at(path, "random.samples", r["samples"]);
    if (samples < 1 || samples > static_cast<double>(kMaxRuns) || samples != std::floor(samples))
      fail(path, "random.samples", "must be a whole number from 1 to " + std::to_string(kMaxRuns),
           r["samples"]);
    if (r["seed"]) {
      const double seed = number_at(path, "random.seed", r["seed"]);
      if (seed < 0 || seed != std::floor(seed) || seed > 9.0e15)
        fail(path, "random.seed", "must be a whole number >= 0", r["seed"]);
      plan.seed = static_cast<std::uint64_t>(seed);
    }
    const YAML::Node ranges = r["ranges"];
    if (!ranges || !ranges.IsMap() || ranges.size() == 0)
      fail(path, "random.ranges", "expected a map of parameter paths to [LO, HI]",
           ranges ? ranges : r);
    std::vector<std::pair<double, double>> bounds;
    for (const auto& item : ranges) {
      const std::string p = item.first.as<std::string>();
      const std::string key = "random.ranges." + p;
      if (!item.second.IsSequence() || item.second.size() != 2)
        fail(path, key, "expected [LO, HI]", item.second);
      const double lo = number_at(path, key + "[0]", item.second[0]);
      const double hi = number_at(path, key + "[1]", item.second[1]);
      if (!(lo < hi)) fail(path, key, "LO must be below HI", item.second);
      plan.numbers.push_back(base_number(plan, key, item.first, p));
      plan.paths.push_back(p);
      bounds.emplace_back(lo, hi);
    }
    const std::size_t n = static_cast<std::size_t>(samples);
    // Run i, parameter k: draw i * (parameters) + k.
    const std::vector<double> u = unit_draws(plan.seed, n * bounds.size());
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> values;
      for (std::size_t k = 0; k < bounds.size(); ++k)
        values.push_back(bounds[k].first +
                         u[i * bounds.size() + k] * (bounds[k].second - bounds[k].first));
      plan.runs.push_back(values);
    }
  }
  for (std::size_t a = 0; a < plan.numbers.size(); ++a)
    for (std::size_t b = a + 1; b < plan.numbers.size(); ++b)
      if (plan.numbers[a].pos == plan.numbers[b].pos)
        throw ScenarioError(path, plan.paths[b], "names the same parameter as " + plan.paths[a]);
  // Every run's scenario loads, before anything starts.
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    try {
      (void)parse_scenario(sweep_run_text(plan, i), plan.base_path);
    } catch (const ScenarioError& e) {
      throw ScenarioError(path, "run " + std::to_string(i) + " (" + values_text(plan, i) + ")",
                          e.what());
    }
  }
  return plan;
}

std::string sweep_run_text(const SweepPlan& plan, std::size_t index) {
  std::string text = substitute_numbers(plan.base_text, plan.numbers, plan.runs[index]);
  if (!text.empty() && text.back() != '\n') text += "\n";
  // One more key, at the end, so that every line keeps its number.
  Json folder = fs::path(plan.base_path).parent_path().string();
  return text + "# cosim sweep " + plan.name + ", run " + std::to_string(index) + ": " +
         values_text(plan, index) + "\npaths_relative_to: " + folder.dump() + "\n";
}

int run_sweep(const SweepOptions& options) {
  if (!options.collect.empty()) return collect_shards(options);
  if (options.sweep_path.empty())
    throw std::invalid_argument("a sweep file is required (or --collect DIR...)");
  if (options.mode != "distributed" && options.mode != "in-process")
    throw std::invalid_argument("--mode must be distributed or in-process");
  std::pair<std::size_t, std::size_t> shard{1, 1};
  if (!options.shard.empty()) shard = parse_shard(options.shard);
  const SweepPlan plan = read_sweep(options.sweep_path);
  const fs::path out = options.out_dir;
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) throw ScenarioError(out.string(), "--out", "cannot make the folder: " + ec.message());
  Json plan_file = plan_json(plan);
  const fs::path plan_path = out / "sweep.json";
  if (fs::exists(plan_path)) {
    Json before = Json::parse(read_text(plan_path));
    before.erase("shard");
    if (before != plan_file) {
      if (options.resume)
        throw ScenarioError(out.string(), "--resume",
                            "holds another sweep (its sweep.json differs)");
      spdlog::info("{} held another sweep: its runs are replaced", out.string());
    }
  }
  if (!options.shard.empty()) plan_file["shard"] = options.shard;
  write_checked(plan_path, plan_file.dump(2) + "\n");

  // This shard's runs, and of them those still to do.
  std::vector<std::size_t> todo;
  std::size_t skipped = 0;
  std::map<std::size_t, fs::path> mine;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (i % shard.second != shard.first - 1) continue;
    const fs::path dir = out / "runs" / std::to_string(i);
    mine[i] = dir;
    const RunResult before = options.resume ? read_result(dir) : RunResult{};
    if (before.present && before.exit_code == 0) {
      ++skipped;
      continue;
    }
    fs::remove(dir / "result.json", ec);
    todo.push_back(i);
  }
  const std::size_t jobs = static_cast<std::size_t>(
      options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency()));
  spdlog::info("sweep {}: {} runs ({}{}), {} at a time, {}{}", plan.name, todo.size(), plan.method,
               options.shard.empty() ? "" : ", shard " + options.shard, jobs, options.mode,
               skipped ? ", " + std::to_string(skipped) + " done before" : "");
  const std::string cosim = fs::read_symlink("/proc/self/exe").string();
  const int base_domain = options.domain >= 0 ? options.domain : 1 + getpid() % 200;
  std::vector<RunningChild> running;
  std::vector<bool> slot_busy(jobs, false);
  std::size_t next = 0, done = 0, failed = 0;
  SweepProgress progress(plan.name, todo.size());
  auto finish = [&](const RunningChild& c, int status) {
    const fs::path dir = out / "runs" / std::to_string(c.index);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    const double wall = std::chrono::duration<double>(Clock::now() - c.started).count();
    Json result{{"index", c.index},
                {"values", plan.runs[c.index]},
                {"exit_code", code},
                {"message", code == 0 ? "" : last_error(dir / "log.txt")},
                {"wall_time_s", wall}};
    write_checked(dir / "result.json", result.dump(2) + "\n");
    ++done;
    if (code != 0) {
      ++failed;
      progress.finish();
      spdlog::warn("sweep {}: run {} ({}) failed ({}): {}", plan.name, c.index,
                   values_text(plan, c.index), code, result["message"].get<std::string>());
    }
  };
  while ((next < todo.size() || !running.empty())) {
    if (interrupt_requested()) break;
    while (next < todo.size() && running.size() < jobs) {
      const std::size_t index = todo[next++];
      const fs::path dir = out / "runs" / std::to_string(index);
      fs::create_directories(dir);
      write_checked(dir / "scenario.yaml", sweep_run_text(plan, index));
      std::size_t slot = 0;
      while (slot_busy[slot]) ++slot;
      slot_busy[slot] = true;
      std::vector<std::string> words{cosim,        "run",         (dir / "scenario.yaml").string(),
                                     "--out",      dir.string(),  "--mode",
                                     options.mode, "--log-level", options.log_level};
      if (options.mode == "distributed") {  // runs at once never share a domain
        words.push_back("--domain");
        words.push_back(std::to_string((base_domain + static_cast<int>(slot)) % 233));
      }
      running.push_back({index, slot, spawn(words, (dir / "log.txt").string()), Clock::now()});
    }
    progress.update(done, failed, running.size());
    int status = 0;
    const pid_t ended = waitpid(-1, &status, WNOHANG);
    if (ended <= 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const auto it = std::find_if(running.begin(), running.end(),
                                 [&](const RunningChild& c) { return c.pid == ended; });
    if (it == running.end()) continue;
    slot_busy[it->slot] = false;
    finish(*it, status);
    running.erase(it);
  }
  if (interrupt_requested()) {
    progress.finish();
    spdlog::warn("sweep {}: interrupted: stopping {} runs; the {} finished stay", plan.name,
                 running.size(), done);
    for (const RunningChild& c : running) kill(c.pid, SIGTERM);
    for (const RunningChild& c : running) {
      int status = 0;
      waitpid(c.pid, &status, 0);
      const fs::path dir = out / "runs" / std::to_string(c.index);
      Json result{{"index", c.index},
                  {"values", plan.runs[c.index]},
                  {"exit_code", kExitInterrupted},
                  {"message", "interrupted"},
                  {"wall_time_s", 0.0}};
      write_checked(dir / "result.json", result.dump(2) + "\n");
    }
  }
  progress.finish();
  write_checked(out / "sweep.csv", sweep_table(plan, mine));
  std::cout << "sweep " << plan.name << ": " << mine.size() - failed - (todo.size() - done)
            << " of " << mine.size() << " runs succeeded, " << failed << " failed"
            << (interrupt_requested()
                    ? ", " + std::to_string(todo.size() - done) + " not run (interrupted)"
                    : "")
            << "; " << (out / "sweep.csv").string() << "\n";
  if (interrupt_requested()) return kExitInterrupted;
  return failed == 0 ? kExitOk : kExitFailed;
}

std::vector<std::vector<std::string>> read_sweep_table(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "sweep.csv");
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          cell += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace cosim

// ---------------------------------------------------------------------------------------
// `cosim plot SWEEP_DIR`: each figure of the table against each varied parameter.

namespace cosim {
namespace {

std::string file_stem(const std::string& text) {
  std::string out;
  for (char c : text) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

std::string gp_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

int plot_sweep(const std::string& dir, const std::string& out_dir) {
  const std::vector<std::vector<std::string>> table = read_sweep_table(dir);
  if (table.size() < 2) throw ScenarioError(dir, "sweep.csv", "no runs in the table");
  const Json plan = Json::parse(read_text(fs::path(dir) / "sweep.json"));
  const std::vector<std::string> params = plan.at("parameters").get<std::vector<std::string>>();
  const std::vector<std::string>& header = table.front();
  const std::size_t first_figure = 1 + params.size() + 2;  // index, values, exit_code, message
  const fs::path out = out_dir.empty() ? fs::path(dir) / "figures" : fs::path(out_dir);
  fs::create_directories(out / "data");
  // The successful runs' numbers.
  std::vector<std::vector<double>> rows;
  for (std::size_t r = 1; r < table.size(); ++r) {
    if (table[r].size() != header.size() || table[r][1 + params.size()] != "0") continue;
    std::vector<double> row;
    for (const std::string& cell : table[r]) row.push_back(parse_fit_number(cell).value_or(NAN));
    rows.push_back(row);
  }
  if (rows.empty()) throw ScenarioError(dir, "sweep.csv", "no run succeeded: nothing to plot");
  std::size_t written = 0;
  for (std::size_t p = 0; p < params.size(); ++p) {
    for (std::size_t f = first_figure; f < header.size(); ++f) {
      // A figure that is the same in every run says nothing about the parameter.
      bool varies = false;
      for (const auto& row : rows)
        varies = varies || (row[f] != rows.front()[f] && !std::isnan(row[f]));
      if (!varies || header[f] == "wall_time_s") continue;
      // One line per combination of the other parameters' values (a grid), in order.
      std::map<std::vector<double>, std::vector<std::pair<double, double>>> lines;
      for (const auto& row : rows) {
        std::vector<double> others;
        for (std::size_t k = 0; k < params.size(); ++k)
          if (k != p) others.push_back(row[1 + k]);
        if (plan.at("method") == "random") others.clear();  // a scatter: one set
        if (!std::isnan(row[f])) lines[others].emplace_back(row[1 + p], row[f]);
      }
      const std::string stem = file_stem(header[f]) + "_vs_" + file_stem(params[p]);
      std::ostringstream data, gp;
      std::vector<std::string> titles;
      for (auto& [others, points] : lines) {
        std::sort(points.begin(), points.end());
        std::string title;
        for (std::size_t k = 0, j = 0; k < params.size(); ++k)
          if (k != p && j < others.size())
            title += (title.empty() ? "" : ", ") + params[k] + " = " + gnuplot_number(others[j++]);
        titles.push_back(title);
        data << "# " << (title.empty() ? "all runs" : title) << "\n";
        for (const auto& [x, y] : points)
          data << gnuplot_number(x) << " " << gnuplot_number(y) << "\n";
        data << "\n\n";
      }
      write_text(out / "data" / (stem + ".dat"), data.str());
      gp << "# Written by cosim plot from " << (fs::path(dir) / "sweep.csv").string()
         << ". Redraw with: cd <this folder> && gnuplot <this file>\n"
         << "set terminal pngcairo size 900,600 noenhanced\nset output " << gp_quoted(stem + ".png")
         << "\n"
         << "set title "
         << gp_quoted("sweep " + plan.at("sweep").get<std::string>() + ": " + header[f]) << "\n"
         << "set xlabel " << gp_quoted(params[p]) << "\nset ylabel " << gp_quoted(header[f]) << "\n"
         << "set grid\nset key below\n";
      gp << "plot ";
      for (std::size_t i = 0; i < titles.size(); ++i)
        gp << (i ? ", \\\n     " : "") << gp_quoted("data/" + stem + ".dat") << " index " << i
           << " with " << (plan.at("method") == "random" ? "points pt 7" : "linespoints pt 7")
           << " title " << gp_quoted(titles[i].empty() ? "runs" : titles[i]);
      gp << "\n";
      write_text(out / (stem + ".gp"), gp.str());
      run_gnuplot_script(out.string(), stem + ".gp");
      std::cout << (out / (stem + ".png")).string() << "\n";
      ++written;
    }
  }
  if (written == 0) spdlog::warn("sweep {}: no figure varies over the runs: nothing drawn", dir);
  return kExitOk;
}

}  // namespace cosim
