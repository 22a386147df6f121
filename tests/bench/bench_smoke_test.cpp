// cosim-bench at its smallest sizes: every figure of the JSON is there and sane. Speed is
// not asserted (the suite has no timed assertions); deploy/run-bench.sh measures it.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "bench/bench_stats.hpp"
#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

void expect_positive(const Json& object, const std::vector<std::string>& keys,
                     const std::string& where) {
  for (const std::string& key : keys) {
    ASSERT_TRUE(object.contains(key)) << where << "." << key << " is missing";
    ASSERT_TRUE(object[key].is_number()) << where << "." << key << " is not a number";
    EXPECT_GT(object[key].get<double>(), 0.0) << where << "." << key;
  }
}

TEST(Bench, Smoke) {
  const std::string dir = fresh_dir("bench-smoke");
  const std::string json_path = dir + "/bench.json";
  BackgroundProcess bench =
      start_process(COSIM_BENCH_BINARY, {"--quick", "--domain-base", "203", "--out", json_path});
  const ProcessResult result = bench.wait();
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::ifstream in(json_path);
  const Json r = Json::parse(in);
  EXPECT_TRUE(r["errors"].empty()) << r["errors"].dump();

  expect_positive(
      r["round_trip"],
      {"round_trips", "median_us", "p99_us", "min_us", "max_us", "cpu_us_per_round_trip"},
      "round_trip");
  // The step's traffic without the framework: one ping read by two echoes, both answers back.
  expect_positive(r["round_trip"],
                  {"fan_out_median_us", "fan_out_mean_us", "fan_out_p99_us", "fan_out_cpu_us"},
                  "round_trip");
  expect_positive(
      r["flat_distributed"],
      {"fan_out_before_us", "fan_out_cpu_before_us", "step_to_fan_out", "mean_step_to_fan_out",
       "fan_out_to_round_trip", "fan_out_cpu_to_round_trip_cpu"},
      "flat_distributed");
  EXPECT_TRUE(std::isfinite(r["flat_distributed"]["steady_cpu_to_fan_out_cpu"].get<double>()));
  const std::vector<std::string> run_keys{
      "steps",           "steps_per_s", "step_median_us",  "step_p99_us",
      "to_first_step_s", "command_s",   "cpu_us_per_step", "cpu_s"};
  for (const char* key : {"flat_distributed", "flat_distributed_no_logger", "flat_in_process",
                          "flat_in_process_no_logger"}) {
    expect_positive(r[key], run_keys, key);
    EXPECT_EQ(r[key]["steps"], 301) << key << ": 0.3 s at 1 ms is steps 0..300";
  }
  expect_positive(r["flat_distributed"], {"recorded_rows", "recorded_rows_per_s"},
                  "flat_distributed");
  EXPECT_EQ(r["flat_distributed"]["recorded_rows"], 4 * 301) << "four step tables";
  // A difference of two short runs' CPU: there, but noise may well outweigh 300 steps.
  for (const char* key : {"flat_distributed", "flat_distributed_no_logger"})
    EXPECT_TRUE(std::isfinite(r[key]["steady_cpu_us_per_step"].get<double>())) << key;

  expect_positive(
      r["logger"],
      {"steps_per_s_recording", "steps_per_s_not_recording", "recorded_rows", "samples_per_s"},
      "logger");
  EXPECT_TRUE(std::isfinite(r["logger"]["cost_fraction"].get<double>()));
  expect_positive(r["startup"], {"to_first_step_s", "one_step_run_s"}, "startup");
  // The open structure (camera_cruise) at 1 ms: 0.3 s is steps 0..300 of its vehicle.
  expect_positive(r["structure"], run_keys, "structure");
  EXPECT_EQ(r["structure"]["steps"], 301);
  EXPECT_LT(r["startup"]["to_first_step_s"].get<double>(),
            r["startup"]["one_step_run_s"].get<double>());

  ASSERT_EQ(r["participants"].size(), 1u);
  EXPECT_EQ(r["participants"][0]["participants"], 2);
  EXPECT_EQ(r["participants"][0]["steps"], 300);
  expect_positive(r["participants"][0], {"steps_per_s", "step_median_us", "step_p99_us"},
                  "participants[0]");

  ASSERT_EQ(r["fleet"].size(), 2u);
  EXPECT_EQ(r["fleet"][0]["vehicles"], 1);
  EXPECT_EQ(r["fleet"][1]["vehicles"], 10);
  for (const Json& size : r["fleet"]) {
    expect_positive(size,
                    {"steps", "steps_per_s", "vehicle_steps_per_s", "step_median_us",
                     "in_process_vehicle_steps_per_s"},
                    "fleet");
    EXPECT_DOUBLE_EQ(size["vehicle_steps_per_s"].get<double>(),
                     size["steps_per_s"].get<double>() * size["vehicles"].get<double>());
  }

  // The recorder's bound: every row it wrote is in the recording.
  expect_positive(r["recorder"], {"vehicles", "steps", "rows", "rows_per_s", "us_per_vehicle_step"},
                  "recorder");
  EXPECT_EQ(r["recorder"]["rows"].get<long long>(), 4 * r["recorder"]["vehicles"].get<long long>() *
                                                        r["recorder"]["steps"].get<long long>());

  for (const char* service :
       {"cosim-orchestrator", "cosim-logger", "cosim-motor", "cosim-terrain", "cosim-vehicle"}) {
    ASSERT_TRUE(r["memory"].contains(service)) << service << " was not sampled";
    expect_positive(r["memory"][service], {"peak_kb", "steady_kb"}, service);
  }

  // One target per figure README "Performance" holds to one: step and mean step against the
  // round trip, step rate, a recorded step's CPU, the open structure's rate, 32 participants,
  // the fleet, recording, start-up and memory; each with its ratio.
  ASSERT_EQ(r["targets"].size(), 10u) << r["targets"].dump(1);
  for (const Json& t : r["targets"]) {
    expect_positive(t, {"target"}, t["name"].get<std::string>());
    // A value may be 0 or below: recording may even look free on a noisy machine.
    EXPECT_TRUE(std::isfinite(t["value"].get<double>())) << t["name"];
    EXPECT_DOUBLE_EQ(t["ratio"].get<double>(),
                     t["value"].get<double>() / t["target"].get<double>());
    EXPECT_TRUE(t["met"].is_boolean());
  }

  std::ifstream md(dir + "/bench.md");
  std::stringstream table;
  table << md.rdbuf();
  EXPECT_NE(table.str().find("| measurement | figure | target | ratio |"), std::string::npos);
  EXPECT_NE(result.err.find("[bench] 10 vehicles 1/1"), std::string::npos) << result.err;
}

TEST(Bench, DistributionUsesNearestRankAndTheMiddleForTheMedian) {
  std::vector<double> values;
  for (int i = 100; i >= 1; --i) values.push_back(i);
  const bench::Distribution d = bench::distribution(values);
  EXPECT_EQ(d.count, 100u);
  EXPECT_DOUBLE_EQ(d.median, 50.5);
  EXPECT_DOUBLE_EQ(d.mean, 50.5);
  EXPECT_DOUBLE_EQ(d.p99, 99.0);
  EXPECT_DOUBLE_EQ(d.min, 1.0);
  EXPECT_DOUBLE_EQ(d.max, 100.0);
  EXPECT_DOUBLE_EQ(bench::median_of({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(bench::distribution({}).count, 0u);
}

TEST(Bench, AnInterruptStopsTheRunItWaitsForAndKeepsWhatWasMeasured) {
  const std::string dir = fresh_dir("bench-interrupt");
  const std::string json_path = dir + "/bench.json";
  const fs::path work = fs::path(dir) / "work";
  // An hour of simulated time: the measured run would take minutes if it were not stopped.
  BackgroundProcess bench =
      start_process(COSIM_BENCH_BINARY, {"--only", "flat", "--repeat", "1", "--flat-seconds",
                                         "3600", "--domain-base", "84", "--out", json_path});
  // The measured run has started once its log exists (after the two short runs).
  const auto started = [&] {
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(work, error)) {
      const std::string name = entry.path().filename().string();
      if (name.size() > 9 && name.compare(name.size() - 9, 9, "-flat.log") == 0) return true;
    }
    return false;
  };
  const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!started() && bench.running() && std::chrono::steady_clock::now() < limit)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // polling, bounded
  ASSERT_TRUE(started()) << "the measured run never started";
  ASSERT_EQ(kill(bench.pid, SIGINT), 0);  // the benchmark alone, not its children's group
  const ProcessResult result = bench.wait();
  EXPECT_EQ(result.exit_code, 130) << result.err;
  // The run it waited for was stopped, not waited out, and nothing of it is left.
  std::ifstream in(json_path);
  ASSERT_TRUE(in.good()) << "no JSON written";
  const Json r = Json::parse(in);
  ASSERT_EQ(r["errors"].size(), 1u) << r["errors"].dump();
  EXPECT_EQ(r["errors"][0].get<std::string>().rfind("flat distributed: interrupted", 0), 0u)
      << r["errors"][0];
  EXPECT_TRUE(processes_matching(work.string()).empty());
}

}  // namespace
}  // namespace cosim::testing
