// Soak: one million lockstep steps (dynamic motor, vehicle and terrain all at 1 ms, for
// 1000 s of sim time) with every process's resident memory and the step rate sampled
// along the way. Opt-in (COSIM_SOAK=1, or ./deploy/run-soak.sh): it takes minutes.
//
// Passes when, after warm-up (the first fifth of the run), each service's resident memory
// stays within 5 % of its value at the end of warm-up, and the step rate of the last third
// is at least 90 % of that of the first third (medians of the sampling intervals). Writes
// the samples and the figures to COSIM_SOAK_OUT (default results/soak/soak.json).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// Resident set size of a process in kB (0 once it is gone).
long resident_kb(int pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      status >> kb;
      return kb;
    }
    status.ignore(4096, '\n');
  }
  return 0;
}

std::string service_of(int pid) {
  std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(comm, name);
  return name;
}

/// The last committed vehicle step (-1 before the first commit).
long long last_committed_step(const std::string& db_path) {
  return query_integer(db_path, "SELECT MAX(step) FROM vehicle_state", -1);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2.0;
}

struct Sample {
  double wall_s;
  long long step;
  std::map<std::string, long> rss_kb;
};

TEST(Soak, AMillionStepsKeepMemoryFlatAndTheStepRateSteady) {
  if (std::getenv("COSIM_SOAK") == nullptr) GTEST_SKIP() << "opt-in: set COSIM_SOAK=1";
  const std::string dir = fresh_dir("soak");
  const std::string scenario = dir + "/soak.yaml";
  std::ofstream(scenario) << R"(scenario: soak
description: one million 1 ms steps of the dynamic motor, vehicle and terrain
motor:
  model: dynamic
  period_ms: 1
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
  armature_inductance_h: 0.005
vehicle: { period_ms: 1 }
terrain: { period_ms: 1 }
drive: { cutoff_s: 1000 }
end: { max_time_s: 999.999, stop_when_at_rest: false }
)";
  const auto started = Clock::now();
  BackgroundProcess run =
      start_process(COSIM_BINARY, {"run", scenario, "--out", dir, "--domain", "145"});
  const std::string db = dir + "/run.db";
  std::vector<Sample> samples;
  const auto interval = std::chrono::seconds(5);
  auto next = Clock::now() + interval;
  while (run.running()) {
    // Sampling at a fixed wall-clock interval is the measurement here, not a synchronisation.
    std::this_thread::sleep_until(next);
    next += interval;
    Sample s{
        std::chrono::duration<double>(Clock::now() - started).count(), last_committed_step(db), {}};
    for (int pid : processes_matching(scenario)) {
      const std::string name = service_of(pid);
      if (name.rfind("cosim-", 0) == 0) s.rss_kb[name] = resident_kb(pid);
    }
    samples.push_back(s);
  }
  const ProcessResult r = run.wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(last_committed_step(db), 999'999);
  ASSERT_GE(samples.size(), 10u) << "the run was too short to judge";

  // Warm-up: the first fifth of the samples.
  const std::size_t warm = samples.size() / 5;
  nlohmann::ordered_json out;
  out["steps"] = 1'000'000;
  out["wall_time_s"] = std::chrono::duration<double>(Clock::now() - started).count();
  for (const auto& [name, kb] : samples[warm].rss_kb) {
    long low = kb, high = kb;
    for (std::size_t i = warm; i < samples.size(); ++i) {
      const auto it = samples[i].rss_kb.find(name);
      if (it == samples[i].rss_kb.end() || it->second == 0) continue;  // exiting
      low = std::min(low, it->second);
      high = std::max(high, it->second);
    }
    const double growth = static_cast<double>(high - kb) / static_cast<double>(kb);
    const double shrink = static_cast<double>(kb - low) / static_cast<double>(kb);
    out["rss_kb"][name] = {{"after_warmup", kb}, {"min", low}, {"max", high}};
    std::cout << name << ": RSS after warm-up " << kb << " kB, range " << low << "-" << high
              << " kB\n";
    EXPECT_LE(growth, 0.05) << name << " grew from " << kb << " to " << high << " kB";
    EXPECT_LE(shrink, 0.05) << name << " shrank from " << kb << " to " << low << " kB";
  }
  // Steps per second in each sampling interval after warm-up, while the run was stepping.
  std::vector<double> rates;
  for (std::size_t i = warm + 1; i < samples.size(); ++i) {
    if (samples[i - 1].step < 0 || samples[i].step >= 999'999) continue;
    rates.push_back(static_cast<double>(samples[i].step - samples[i - 1].step) /
                    (samples[i].wall_s - samples[i - 1].wall_s));
  }
  ASSERT_GE(rates.size(), 6u);
  const std::size_t third = rates.size() / 3;
  const double first = median({rates.begin(), rates.begin() + static_cast<long>(third)});
  const double last = median({rates.end() - static_cast<long>(third), rates.end()});
  out["steps_per_s"] = {{"first_third_median", first},
                        {"last_third_median", last},
                        {"ratio_last_to_first", last / first}};
  std::cout << "step rate: first third " << first << " /s, last third " << last << " /s (ratio "
            << last / first << ")\n";
  EXPECT_GE(last, 0.9 * first) << "the step rate decayed";
  for (const Sample& s : samples) {
    out["samples"].push_back({{"wall_s", s.wall_s}, {"step", s.step}, {"rss_kb", s.rss_kb}});
  }
  const char* out_path = std::getenv("COSIM_SOAK_OUT");
  const fs::path path =
      out_path != nullptr ? fs::path(out_path) : fs::path(source_path("results/soak/soak.json"));
  fs::create_directories(path.parent_path());
  std::ofstream(path) << out.dump(2) << "\n";
}

}  // namespace
}  // namespace cosim::testing
