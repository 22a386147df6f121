// cosim-bench: measures, in one run on one machine, what the framework costs against the
// raw Fast DDS round trip, and writes JSON and a Markdown table (README "Performance";
// deploy/run-bench.sh runs it). Timing comes from the runs themselves: the vehicle (or the
// benchmark hub) records each step's completion when COSIM_STEP_TIMES is set.
#include <fastrtps/config.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <thread>

#include "bench/bench_measures.hpp"
#include "bench/bench_report.hpp"
#include "bench/flooder.hpp"
#include "cosim/host.hpp"
#include "cosim/recorder.hpp"

namespace cosim::bench {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string out = "results/bench/bench.json";
  std::string work_dir;  ///< default: work/ beside --out
  std::string scenario = COSIM_SOURCE_DIR "/configs/paper/flat.yaml";
  /// The same floor played by the exported FMUs, and where they are ("": the build's).
  std::string fmu_scenario = COSIM_SOURCE_DIR "/configs/examples/fmu_flat.yaml";
  std::string fmu_dir;
  /// An open-structure system (registered kinds beside the paper's) run at 1 ms steps.
  std::string structure_scenario = COSIM_SOURCE_DIR "/configs/examples/camera_cruise.yaml";
  bool quick = false;
  int repeat = 3;
  int domain_base = 200;
  int round_trips = 5000;
  int warmup = 500;
  double flat_seconds = 10.0;
  std::vector<int> participants{2, 4, 8, 16, 32};
  long participant_steps = 2000;
  std::vector<int> fleet{1, 10, 100, 1000};
  long fleet_vehicle_steps = 200000;
  long fleet_min_steps = 200;
  long fleet_max_steps = 2000;
  bool fleet_logger = false;
  std::vector<std::string> only;  ///< "" : everything
};

const std::vector<std::string> kParts{"round_trip",   "flat",  "in_process", "startup",
                                      "participants", "fleet", "recorder",   "fmu",
                                      "sweep",        "flood", "structure"};

/// The sizes --quick uses unless given explicitly: a smoke run in seconds.
void apply_quick(Options& o, const CLI::App& app) {
  auto unset = [&](const char* name) { return app.get_option(name)->count() == 0; };
  if (unset("--repeat")) o.repeat = 1;
  if (unset("--round-trips")) o.round_trips = 300;
  if (unset("--warmup")) o.warmup = 50;
  if (unset("--flat-seconds")) o.flat_seconds = 0.3;
  if (unset("--participants")) o.participants = {2};
  if (unset("--participant-steps")) o.participant_steps = 300;
  if (unset("--fleet")) o.fleet = {1, 10};
  if (unset("--fleet-max-steps")) o.fleet_max_steps = 200;
  if (unset("--fleet-min-steps")) o.fleet_min_steps = 100;
}

std::string first_line_with(const std::string& path, const std::string& prefix) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line
                                        : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return "unknown";
}

Json machine() {
  utsname uts{};
  uname(&uts);
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  std::ifstream debian("/etc/debian_version");
  std::string debian_version = "unknown";
  std::getline(debian, debian_version);
  return {{"cpu_model", first_line_with("/proc/cpuinfo", "model name")},
          {"cpus", std::thread::hardware_concurrency()},
          {"kernel", uts.release},
          {"debian", debian_version},
          {"fast_dds", FASTRTPS_VERSION_STR},
          {"date", date}};
}

Json distribution_json(const Distribution& d, const std::string& unit) {
  return {{"median_" + unit, d.median},
          {"p99_" + unit, d.p99},
          {"min_" + unit, d.min},
          {"max_" + unit, d.max}};
}

/// One object of medians over the repetitions' objects (numbers only), with the runs.
Json combine(const Json& runs) {
  if (runs.empty()) throw std::runtime_error("interrupted before a run completed");
  Json out = Json::object();
  for (const auto& [key, value] : runs.front().items()) {
    if (!value.is_number()) continue;
    std::vector<double> values;
    for (const Json& run : runs) values.push_back(run[key].get<double>());
    if (value.is_number_integer()) {
      out[key] = static_cast<long long>(median_of(values));
    } else {
      out[key] = median_of(values);
    }
  }
  out["runs"] = runs;
  return out;
}

/// The figures of one run's steps.
Json step_json(long steps, double steps_per_s, const Distribution& step_us) {
  return {{"steps", steps},
          {"steps_per_s", steps_per_s},
          {"step_median_us", step_us.median},
          {"step_p99_us", step_us.p99},
          {"step_max_us", step_us.max}};
}

Json cosim_run_json(const CosimRun& run) {
  Json j = step_json(run.steps, run.steps_per_s, run.step_us);
  j["to_first_step_s"] = run.to_first_step_s;
  j["command_s"] = run.command_s;
  j["cpu_s"] = run.cpu_s;
  j["cpu_us_per_step"] = run.cpu_us_per_step;
  if (run.recorded_rows > 0) {
    j["recorded_rows"] = run.recorded_rows;
    j["recorded_rows_per_s"] = run.recorded_rows_per_s;
  }
  return j;
}

/// Fast DDS's default reader resource limits hold 10 instances and the project's status QoS
/// keeps them (common/src/dds.cpp), so one participant_status reader sees at most 10
/// participants. The federation's controller must see every member: this process, and only
/// it, loads a default reader profile with room for 1024. The processes it starts get the
/// variable as the benchmark found it, so what they measure is the project's own QoS.
void allow_many_status_instances(BenchContext& context) {
  const char* variable = "FASTRTPS_DEFAULT_PROFILES_FILE";
  const char* inherited = std::getenv(variable);
  context.child_env[variable] = inherited != nullptr ? inherited : "";
  const std::string path = context.work_dir + "/bench-controller-profiles.xml";
  std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_reader profile_name="cosim_bench_controller_reader" is_default_profile="true">
      <topic>
        <resourceLimitsQos>
          <max_samples>65536</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>
  </profiles>
</dds>
)";
  setenv(variable, path.c_str(), 1);  // before this process's first DDS entity
}

class Bench {
 public:
  Bench(Options options, BenchContext context)
      : o_(std::move(options)), context_(std::move(context)) {}

  Json run() {
    results_["schema"] = "cosim-bench 1";
    results_["machine"] = machine();
    results_["config"] = {{"quick", o_.quick},
                          {"repeat", o_.repeat},
                          {"domain_base", o_.domain_base},
                          {"round_trips", o_.round_trips},
                          {"flat_seconds", o_.flat_seconds},
                          {"participants", o_.participants},
                          {"participant_steps", o_.participant_steps},
                          {"fleet", o_.fleet},
                          {"fleet_logger", o_.fleet_logger},
                          {"scenario", o_.scenario}};
    if (wanted("round_trip")) attempt("round trip", [&] { round_trip(); });
    if (wanted("flat")) attempt("flat distributed", [&] { flat_distributed(); });
    if (wanted("in_process")) attempt("flat in-process", [&] { flat_in_process(); });
    if (wanted("startup")) attempt("start-up", [&] { startup(); });
    if (wanted("participants")) attempt("participants", [&] { participants(); });
    if (wanted("fleet")) attempt("fleet", [&] { fleet(); });
    if (wanted("recorder")) attempt("recorder", [&] { recorder(); });
    if (wanted("fmu")) attempt("fmu", [&] { fmu(); });
    if (wanted("structure")) attempt("structure", [&] { structure(); });
    if (wanted("sweep")) attempt("sweep", [&] { sweep(); });
    if (wanted("flood")) attempt("flood", [&] { flood(); });
    results_["errors"] = errors_;
    results_["targets"] = targets(results_);
    return results_;
  }

 private:
  bool wanted(const std::string& part) const {
    return o_.only.empty() || std::find(o_.only.begin(), o_.only.end(), part) != o_.only.end();
  }

  void attempt(const std::string& what, const std::function<void()>& body) {
    try {
      body();
    } catch (const std::exception& e) {
      errors_.push_back(what + ": " + e.what());
      std::cerr << "[bench] " << what << " FAILED: " << e.what() << "\n";
      // Its processes were killed: their Fast DDS shared memory would slow the next runs.
      if (std::system("fastdds shm clean >/dev/null 2>&1") != 0)
        std::cerr << "[bench] could not clean stale shared memory (fastdds shm clean)\n";
    }
  }

  void note(const std::string& what, int rep, const std::string& figure) const {
    std::cerr << "[bench] " << what << " " << rep + 1 << "/" << o_.repeat << ": " << figure
              << std::endl;
  }

  void round_trip() {
    Json runs = Json::array();
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      const RttRun waited =
          measure_round_trip(context_, o_.round_trips, o_.warmup, RttMode::wait_set);
      const RttRun heard =
          measure_round_trip(context_, o_.round_trips, o_.warmup, RttMode::listener);
      const RttRun fanned =
          measure_round_trip(context_, o_.round_trips, o_.warmup, RttMode::listener, 2);
      Json j = distribution_json(heard.round_trip_us, "us");
      j["round_trips"] = static_cast<long long>(heard.round_trip_us.count);
      j["cpu_us_per_round_trip"] = heard.cpu_us_per_round_trip;
      j["wait_set"] = distribution_json(waited.round_trip_us, "us");
      j["fan_out_median_us"] = fanned.round_trip_us.median;
      j["fan_out_mean_us"] = fanned.round_trip_us.mean;
      j["fan_out_p99_us"] = fanned.round_trip_us.p99;
      j["fan_out_cpu_us"] = fanned.cpu_us_per_round_trip;
      note("round trip", rep,
           std::to_string(heard.round_trip_us.median) + " us median with listeners, " +
               std::to_string(waited.round_trip_us.median) + " us with wait sets, " +
               std::to_string(fanned.round_trip_us.median) + " us fanned out to two echoes");
      runs.push_back(j);
    }
    results_["round_trip"] = combine(runs);
  }

  FlatScenario flat(bool logger) const {
    FlatScenario f;
    f.period_ms = 1.0;
    f.max_time_s = o_.flat_seconds;
    f.logger = logger;
    return f;
  }

  void flat_distributed() {
    Json on = Json::array(), off = Json::array();
    std::vector<double> limits;  // round-trip medians, measured just before each run
    std::map<std::string, std::vector<MemoryUse>> memory;
    // What a run costs whatever its length (start-up, admission, shutdown), from a run of
    // a few steps: a step's CPU in the steady state is the difference in CPU over the
    // difference in steps. Measured once, with and without the logger.
    FlatScenario fixed_on = flat(true), fixed_off = flat(false);
    fixed_on.max_time_s = fixed_off.max_time_s = std::min(0.01, o_.flat_seconds / 4);
    const CosimRun fixed_with = run_cosim(context_, fixed_on, "distributed", false, "flat-fixed");
    const CosimRun fixed_without =
        run_cosim(context_, fixed_off, "distributed", false, "flat-nolog-fixed");
    const auto steady_cpu = [](const CosimRun& run, const CosimRun& fixed) {
      return (run.cpu_s - fixed.cpu_s) * 1e6 / static_cast<double>(run.steps - fixed.steps);
    };
    // Alternating with and without the logger, so that drift in the machine's load falls
    // on both alike.
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      // A round trip just before each run, so that the step is compared with the limit as
      // the machine was at that moment (its load drifts between the parts of the bench).
      const RttRun limit =
          measure_round_trip(context_, o_.round_trips, o_.warmup, RttMode::listener);
      limits.push_back(limit.round_trip_us.median);
      // The same step's traffic without the framework: one write read by two echoes, two
      // answers read back (what no participant built on Fast DDS can go below).
      const RttRun fan_out =
          measure_round_trip(context_, o_.round_trips, o_.warmup, RttMode::listener, 2);
      const CosimRun with = run_cosim(context_, flat(true), "distributed", true, "flat");
      note("flat distributed", rep,
           std::to_string(with.steps_per_s) + " steps/s, step " +
               std::to_string(with.step_us.median / limit.round_trip_us.median) +
               " x the round trip just before");
      on.push_back(cosim_run_json(with));
      on.back()["round_trip_before_us"] = limit.round_trip_us.median;
      on.back()["round_trip_cpu_before_us"] = limit.cpu_us_per_round_trip;
      on.back()["cpu_to_round_trip_cpu"] = with.cpu_us_per_step / limit.cpu_us_per_round_trip;
      const double steady_us = steady_cpu(with, fixed_with);
      on.back()["steady_cpu_us_per_step"] = steady_us;
      on.back()["steady_cpu_to_round_trip_cpu"] = steady_us / limit.cpu_us_per_round_trip;
      on.back()["step_to_round_trip"] = with.step_us.median / limit.round_trip_us.median;
      on.back()["fan_out_before_us"] = fan_out.round_trip_us.median;
      on.back()["fan_out_mean_before_us"] = fan_out.round_trip_us.mean;
      on.back()["fan_out_cpu_before_us"] = fan_out.cpu_us_per_round_trip;
      on.back()["step_to_fan_out"] = with.step_us.median / fan_out.round_trip_us.median;
      on.back()["mean_step_to_fan_out"] = 1e6 / with.steps_per_s / fan_out.round_trip_us.mean;
      on.back()["steady_cpu_to_fan_out_cpu"] = steady_us / fan_out.cpu_us_per_round_trip;
      on.back()["fan_out_to_round_trip"] =
          fan_out.round_trip_us.median / limit.round_trip_us.median;
      on.back()["fan_out_cpu_to_round_trip_cpu"] =
          fan_out.cpu_us_per_round_trip / limit.cpu_us_per_round_trip;
      for (const auto& [process, use] : with.memory) memory[process].push_back(use);
      const CosimRun without = run_cosim(context_, flat(false), "distributed", false, "flat-nolog");
      note("flat distributed, no logger", rep, std::to_string(without.steps_per_s) + " steps/s");
      off.push_back(cosim_run_json(without));
      off.back()["steady_cpu_us_per_step"] = steady_cpu(without, fixed_without);
    }
    results_["flat_distributed"] = combine(on);
    results_["flat_distributed_no_logger"] = combine(off);
    // The target's ratio: the median step against the median of every listener round trip
    // of this run (those just before the flat runs, and the round-trip part's). On this
    // machine a round trip is bimodal, about 20 us while the host keeps the vCPUs polling and
    // 120 us once they halt, and a short measurement can sit in either mode: one ratio per
    // run read 1.2 or 6.7 for the same step. The per-run ratios stay in the runs.
    if (results_.contains("round_trip")) {
      for (const Json& run : results_["round_trip"]["runs"]) limits.push_back(run["median_us"]);
    }
    if (!limits.empty()) {
      results_["flat_distributed"]["round_trip_us"] = median_of(limits);
      results_["flat_distributed"]["step_to_round_trip"] =
          results_["flat_distributed"]["step_median_us"].get<double>() / median_of(limits);
    }
    const Json& a = results_["flat_distributed"];
    const Json& b = results_["flat_distributed_no_logger"];
    // The cost from each pair of neighbouring runs, then the median: the machine's load
    // drifts between repetitions more than between two neighbouring runs.
    std::vector<double> costs;
    for (std::size_t i = 0; i < std::min(on.size(), off.size()); ++i) {
      costs.push_back(1.0 -
                      on[i]["steps_per_s"].get<double>() / off[i]["steps_per_s"].get<double>());
    }
    results_["logger"] = {{"steps_per_s_recording", a["steps_per_s"]},
                          {"steps_per_s_not_recording", b["steps_per_s"]},
                          {"cost_fraction", median_of(costs)},
                          {"cost_fraction_runs", costs},
                          {"recorded_rows", a["recorded_rows"]},
                          {"samples_per_s", a["recorded_rows_per_s"]}};
    Json mem = Json::object();
    for (const auto& [process, uses] : memory) {
      std::vector<double> steady;
      long peak = 0;
      for (const MemoryUse& u : uses) {
        peak = std::max(peak, u.peak_kb);
        steady.push_back(static_cast<double>(u.steady_kb));
      }
      mem[process] = {{"peak_kb", peak}, {"steady_kb", static_cast<long>(median_of(steady))}};
    }
    results_["memory"] = mem;
  }

  void flat_in_process() {
    Json on = Json::array(), off = Json::array();
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      const CosimRun with = run_cosim(context_, flat(true), "in-process", false, "flat-inproc");
      note("flat in-process", rep, std::to_string(with.steps_per_s) + " steps/s");
      on.push_back(cosim_run_json(with));
      const CosimRun without =
          run_cosim(context_, flat(false), "in-process", false, "flat-inproc-nolog");
      note("flat in-process, no logger", rep, std::to_string(without.steps_per_s) + " steps/s");
      off.push_back(cosim_run_json(without));
    }
    results_["flat_in_process"] = combine(on);
    results_["flat_in_process_no_logger"] = combine(off);
  }

  void startup() {
    Json runs = Json::array();
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      FlatScenario f = flat(true);
      f.max_time_s = f.period_ms / 1e3;  // the shortest run: steps 0 and 1
      const CosimRun run = run_cosim(context_, f, "distributed", false, "startup");
      note("start-up", rep,
           std::to_string(run.to_first_step_s) + " s to first step, " +
               std::to_string(run.command_s) + " s in all");
      runs.push_back({{"to_first_step_s", run.to_first_step_s}, {"one_step_run_s", run.command_s}});
    }
    results_["startup"] = combine(runs);
  }

  void participants() {
    Json sizes = Json::array();
    for (int n : o_.participants) {
      Json runs = Json::array();
      for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
        const FederationRun run = run_federation(context_, n, o_.participant_steps);
        note(std::to_string(n) + " participants", rep,
             std::to_string(run.step_us.median) + " us median step");
        runs.push_back(step_json(run.steps, run.steps_per_s, run.step_us));
      }
      Json size = {{"participants", n}};
      size.update(combine(runs));
      sizes.push_back(size);
      results_["participants"] = sizes;  // what was measured, should a larger size fail
    }
  }

  void fleet() {
    Json sizes = Json::array();
    for (int vehicles : o_.fleet) {
      const long steps =
          std::clamp(o_.fleet_vehicle_steps / vehicles, o_.fleet_min_steps, o_.fleet_max_steps);
      FlatScenario f = flat(o_.fleet_logger);
      f.vehicles = vehicles;
      f.max_time_s = static_cast<double>(steps - 1) * f.period_ms / 1e3;
      const std::string tag = "fleet-" + std::to_string(vehicles);
      auto distributed = [&](bool batched, int rep) {
        FlatScenario layout = f;
        layout.batched = batched;
        const CosimRun run =
            run_cosim(context_, layout, "distributed", false, tag + (batched ? "-batched" : ""));
        note(std::to_string(vehicles) + " vehicles" + (batched ? ", batched" : ""), rep,
             std::to_string(run.steps_per_s * vehicles) + " vehicle-steps/s");
        Json j = step_json(run.steps, run.steps_per_s, run.step_us);
        j["vehicle_steps_per_s"] = run.steps_per_s * vehicles;
        return j;
      };
      // Per vehicle (one keyed sample per vehicle and step) and batched (one sample per
      // writer and step), alternately, so that both see the same machine.
      Json runs = Json::array();
      Json batched_runs = Json::array();
      for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
        Json j = distributed(false, rep);
        batched_runs.push_back(distributed(true, rep));
        // The same models and ports without DDS: what the transport adds per vehicle.
        const CosimRun local = run_cosim(context_, f, "in-process", false, tag + "-inproc");
        j["in_process_vehicle_steps_per_s"] = local.steps_per_s * vehicles;
        runs.push_back(j);
      }
      Json size = {{"vehicles", vehicles}};
      size.update(combine(runs));
      size["batched"] = combine(batched_runs);
      sizes.push_back(size);
      results_["fleet"] = sizes;
    }
  }

  /// The recording's own bound, for the largest fleet and as many steps as its fleet run:
  /// what a logger could record at most if DDS cost it nothing.
  void recorder() {
    const int vehicles = *std::max_element(o_.fleet.begin(), o_.fleet.end());
    const long steps =
        std::clamp(o_.fleet_vehicle_steps / vehicles, o_.fleet_min_steps, o_.fleet_max_steps);
    FlatScenario f = flat(true);
    f.vehicles = vehicles;
    f.max_time_s = static_cast<double>(steps - 1) * f.period_ms / 1e3;
    Json runs = Json::array();
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      const RecorderRun run = measure_recorder(context_, f, steps);
      note("recorder, " + std::to_string(vehicles) + " vehicles", rep,
           std::to_string(run.rows_per_s) + " rows/s");
      runs.push_back({{"rows", run.rows},
                      {"rows_per_s", run.rows_per_s},
                      {"us_per_vehicle_step", run.us_per_vehicle_step}});
    }
    Json result = {{"vehicles", vehicles}, {"steps", steps}};
    result.update(combine(runs));
    results_["recorder"] = result;
  }

  /// The flat 1 ms floor with its vehicle, motor and terrain as the exported FMUs
  /// (configs/examples/fmu_flat.yaml, FMUs from this build's fmus/) against the builtin
  /// ones, distributed, logger on, alternately: what an FMU component costs per step over
  /// DDS beside a builtin component of the same model.
  void fmu() {
    Json builtin = Json::array(), fmus = Json::array();
    std::vector<double> ratios;
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      const CosimRun b = run_cosim(context_, flat(true), "distributed", false, "fmu-builtin");
      FlatScenario f = flat(true);
      f.source = o_.fmu_scenario;
      f.fmu_dir = o_.fmu_dir;
      const CosimRun m = run_cosim(context_, f, "distributed", false, "fmu-exported");
      ratios.push_back(m.step_us.median / b.step_us.median);
      note("fmu", rep,
           std::to_string(m.steps_per_s) + " steps/s with FMUs, " + std::to_string(b.steps_per_s) +
               " builtin: step " + std::to_string(ratios.back()) + " x");
      builtin.push_back(cosim_run_json(b));
      fmus.push_back(cosim_run_json(m));
    }
    results_["fmu"] = {{"builtin", combine(builtin)},
                       {"exported_fmus", combine(fmus)},
                       {"step_ratio", median_of(ratios)},
                       {"step_ratio_runs", ratios}};
  }

  /// The open structure on the generic path: camera_cruise (a camera, a PI controller and a
  /// battery beside the paper's three, each component kind its own process) with the
  /// vehicle, the motor and the terrain at 1 ms, distributed and recorded; the vehicle's
  /// steps per second of wall time.
  void structure() {
    Json runs = Json::array();
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      FlatScenario f = flat(true);
      f.source = o_.structure_scenario;
      const CosimRun run = run_cosim(context_, f, "distributed", false, "structure");
      note("structure", rep, std::to_string(run.steps_per_s) + " steps/s");
      runs.push_back(cosim_run_json(run));
    }
    results_["structure"] = combine(runs);
    results_["structure"]["scenario"] = o_.structure_scenario;
  }

  /// The flat 1 ms floor, distributed with its logger, undisturbed and while an outsider on
  /// its domain writes vehicle_kinematics samples as fast as it can (a reliable KEEP_LAST
  /// writer, which never waits for its readers), alternately: what samples from a writer
  /// that was never admitted cost the run.
  void flood() {
    Json calm = Json::array(), flooded = Json::array();
    std::vector<double> ratios, rates;
    // Flooded, the floor crawls at tens of steps/s: its runs are at most kFloodSeconds long
    // (the full --flat-seconds took about 5 minutes a flooded run).
    FlatScenario floor = flat(true);
    floor.max_time_s = std::min(o_.flat_seconds, kFloodSeconds);
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      const CosimRun a = run_cosim(context_, floor, "distributed", false, "flood-calm");
      long long written = 0;
      double seconds = 0.0;
      CosimRun b;
      {
        // In the domain run_cosim takes next, and in its run's partition.
        const int domain = context_.next_domain();
        const Flooder outsider(domain, 0, run_partitions(bench_run_id(domain), false));
        const auto started = std::chrono::steady_clock::now();
        b = run_cosim(context_, floor, "distributed", false, "flood-flooded");
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        written = outsider.written();
      }
      rates.push_back(static_cast<double>(written) / seconds);
      ratios.push_back(b.steps_per_s / a.steps_per_s);
      note("flood", rep,
           std::to_string(b.steps_per_s) + " steps/s flooded (" + std::to_string(rates.back()) +
               " samples/s from the outsider), " + std::to_string(a.steps_per_s) +
               " undisturbed: " + std::to_string(ratios.back()) + " x");
      calm.push_back(cosim_run_json(a));
      flooded.push_back(cosim_run_json(b));
    }
    results_["flood"] = {{"undisturbed", combine(calm)},
                         {"flooded", combine(flooded)},
                         {"outsider_samples_per_s", median_of(rates)},
                         {"rate_ratio", median_of(ratios)},
                         {"rate_ratio_runs", ratios}};
  }

  /// The longest flood measurement, in simulated seconds of the 1 ms floor.
  static constexpr double kFloodSeconds = 1.0;

  /// `cosim sweep` of configs/examples/sweep_mass_slope.yaml (24 runs of the paper's flat
  /// floor, 200 ms steps): in-process with a job per core, against one in-process run's
  /// rate times the cores; and distributed runs per minute one, two and four at a time.
  void sweep() {
    const std::string file = fs::path(o_.scenario).parent_path().parent_path().string() +
                             "/examples/sweep_mass_slope.yaml";
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    auto timed = [&](const std::vector<std::string>& args, const std::string& tag) {
      const std::string stem = context_.next_stem(tag);
      std::vector<std::string> all = args;
      all.insert(all.end(), {"--out", stem + "-out", "--log-level", "warn"});
      const auto start = std::chrono::steady_clock::now();
      Process p({context_.cosim_binary, all, context_.env(), stem + ".log"});
      const int code = p.wait(std::chrono::minutes(10));
      if (code != 0) throw std::runtime_error("cosim " + args.front() + " exited with code " +
                                              std::to_string(code) + " (" + stem + ".log)");
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    Json runs = Json::array();
    for (int rep = 0; rep < o_.repeat && !interrupt_requested(); ++rep) {
      const double one = timed({"run", o_.scenario, "--mode", "in-process"}, "sweep-one");
      const double all = timed({"sweep", file, "--mode", "in-process", "--jobs",
                                std::to_string(cores)}, "sweep-inproc");
      Json j{{"single_run_s", one},
             {"in_process_runs_per_s", 24.0 / all},
             {"in_process_vs_single_times_cores", (24.0 / all) / (cores / one)}};
      for (int jobs : {1, 2, 4}) {
        const double wall =
            timed({"sweep", file, "--jobs", std::to_string(jobs), "--domain",
                   std::to_string(context_.next_domain())}, "sweep-dist");
        context_.runs += 4;  // the sweep took up to four domains from here
        j["distributed_runs_per_min_" + std::to_string(jobs)] = 24.0 / wall * 60.0;
      }
      note("sweep", rep,
           std::to_string(j["in_process_runs_per_s"].get<double>()) + " runs/s in-process, " +
               std::to_string(j["distributed_runs_per_min_1"].get<double>()) + "/" +
               std::to_string(j["distributed_runs_per_min_2"].get<double>()) + "/" +
               std::to_string(j["distributed_runs_per_min_4"].get<double>()) +
               " distributed runs/min at 1/2/4 at a time");
      runs.push_back(j);
    }
    results_["sweep"] = combine(runs);
    results_["sweep"]["cores"] = cores;
  }

  Options o_;
  BenchContext context_;
  Json results_;
  std::vector<std::string> errors_;
};

}  // namespace
}  // namespace cosim::bench

int main(int argc, char** argv) {
  using namespace cosim;
  using namespace cosim::bench;
  prepare_sqlite_for_recording();  // as the logger does: the recorder part writes run.dbs
  CLI::App app{"cosim-bench: the framework's costs against a raw Fast DDS round trip"};
  Options o;
  app.add_option("--out", o.out, "JSON to write; the Markdown table goes beside it (.md)");
  app.add_option("--work-dir", o.work_dir,
                 "scenarios, runs and logs (default: work/ beside --out)");
  app.add_option("--scenario", o.scenario, "the paper's flat floor (configs/paper/flat.yaml)");
  app.add_option("--fmu-scenario", o.fmu_scenario,
                 "the floor played by FMUs (configs/examples/fmu_flat.yaml)");
  app.add_option("--fmu-dir", o.fmu_dir, "the exported FMUs (default: this build's fmus/)");
  app.add_option("--structure-scenario", o.structure_scenario,
                 "an open-structure system run at 1 ms (configs/examples/camera_cruise.yaml)");
  app.add_flag("--quick", o.quick, "tiny sizes, one repetition (CI smoke)");
  app.add_option("--repeat", o.repeat, "repetitions of each measurement (medians are reported)")
      ->check(CLI::Range(1, 100));
  app.add_option("--domain-base", o.domain_base,
                 "first of the 30 DDS domains used (default 200: domains 200-229)")
      ->check(CLI::Range(0, 232 - kBenchDomains + 1));
  app.add_option("--round-trips", o.round_trips, "measured ping-pong round trips")
      ->check(CLI::Range(10, 10'000'000));
  app.add_option("--warmup", o.warmup, "round trips before measuring")
      ->check(CLI::Range(0, 1'000'000));
  app.add_option("--flat-seconds", o.flat_seconds, "simulated seconds of the flat runs (1 ms step)")
      ->check(CLI::Range(0.002, 3600.0));
  // At most 40: the hub reports the peers it matched in ParticipantStatus.matched (2048
  // characters), 25 characters per spoke for each of its two endpoints.
  app.add_option("--participants", o.participants, "federation sizes (processes, 2 to 40)")
      ->delimiter(',')
      ->check(CLI::Range(2, 40));
  app.add_option("--participant-steps", o.participant_steps, "steps of each federation run")
      ->check(CLI::Range(10L, 10'000'000L));
  app.add_option("--fleet", o.fleet, "fleet sizes (vehicles)")
      ->delimiter(',')
      ->check(CLI::Range(1, 1000));
  app.add_option("--fleet-vehicle-steps", o.fleet_vehicle_steps,
                 "vehicle-steps per fleet run (steps = this / vehicles, clamped)")
      ->check(CLI::PositiveNumber);
  app.add_option("--fleet-min-steps", o.fleet_min_steps, "fewest steps of a fleet run")
      ->check(CLI::Range(10L, 10'000'000L));
  app.add_option("--fleet-max-steps", o.fleet_max_steps, "most steps of a fleet run")
      ->check(CLI::Range(10L, 10'000'000L));
  app.add_flag("--fleet-logger", o.fleet_logger, "record the fleet runs (default: logger off)");
  app.add_option("--only", o.only, "measure only these parts")
      ->delimiter(',')
      ->check(CLI::IsMember(kParts));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  if (o.quick) apply_quick(o, app);
  install_interrupt_handlers();

  namespace fs = std::filesystem;
  const fs::path out = fs::absolute(o.out);
  const fs::path bin_dir = fs::read_symlink("/proc/self/exe").parent_path();
  BenchContext context;
  context.cosim_binary = (bin_dir / "cosim").string();
  context.node_binary = (bin_dir / "cosim-bench-node").string();
  context.flat_scenario = fs::absolute(o.scenario).string();
  if (o.fmu_dir.empty()) o.fmu_dir = (bin_dir.parent_path() / "fmus").string();
  context.work_dir = o.work_dir.empty() ? (out.parent_path() / "work").string()
                                        : fs::absolute(o.work_dir).string();
  context.domain_base = o.domain_base;
  for (const std::string& binary :
       {context.cosim_binary, context.node_binary, context.flat_scenario}) {
    if (!fs::exists(binary)) {
      std::cerr << "cosim-bench: missing " << binary << "\n";
      return kExitUsage;
    }
  }
  fs::remove_all(context.work_dir);
  fs::create_directories(context.work_dir);
  fs::create_directories(out.parent_path());
  allow_many_status_instances(context);

  const Json results = Bench(o, context).run();
  std::ofstream(out) << results.dump(2) << "\n";
  const std::string table = markdown(results);
  fs::path md = out;
  md.replace_extension(".md");
  std::ofstream(md) << "# cosim-bench results\n\n" << table;
  std::cout << table << "\nwrote " << out.string() << " and " << md.string() << "\n";
  if (interrupt_requested()) return kExitInterrupted;
  return results["errors"].empty() ? kExitOk : kExitFailed;
}
