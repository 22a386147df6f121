#include "cosim/launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "cosim/host.hpp"
#include "cosim/in_process.hpp"

namespace cosim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Child {
  std::string role;
  std::string name;
  pid_t pid = -1;
  bool running = true;
  int exit_code = 0;
  std::string how;  ///< "exited with code N" / "killed by signal N"
};

fs::path service_binary(const std::string& role) {
  return fs::read_symlink("/proc/self/exe").parent_path() / ("cosim-" + role);
}

pid_t spawn(const fs::path& binary, const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(binary.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // The child dies with the launcher, so a killed launcher leaves no process behind.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "ended";
}

/// Reaps children that have ended; returns the first one that failed, if any.
Child* reap(std::vector<Child>& children) {
  Child* failed = nullptr;
  int status = 0;
  pid_t pid;
  while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
    for (Child& c : children) {
      if (c.pid != pid) continue;
      c.running = false;
      c.how = describe(status);
      c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      if (c.exit_code != 0 && failed == nullptr) failed = &c;
    }
  }
  return failed;
}

bool any_running(const std::vector<Child>& children) {
  return std::any_of(children.begin(), children.end(), [](const Child& c) { return c.running; });
}

/// SIGTERM to every child still running, SIGKILL after the grace period.
void stop_all(std::vector<Child>& children, std::chrono::milliseconds grace) {
  for (Child& c : children) {
    if (c.running) kill(c.pid, SIGTERM);
  }
  const auto deadline = Clock::now() + grace;
  while (any_running(children) && Clock::now() < deadline) {
    reap(children);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (Child& c : children) {
    if (c.running) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
      c.running = false;
      c.how = "killed after the grace period";
    }
  }
}

std::string make_run_id(const Scenario& scenario) {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return scenario.name.substr(0, 32) + "-" + std::to_string(getpid()) + "-" +
         std::to_string(std::chrono::duration_cast<std::chrono::microseconds>(now).count() %
                        1000000000);
}

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

}  // namespace

int run_distributed(const Scenario& scenario, const std::string& db_path,
                    const RunOptions& options, int domain_id) {
  const std::string run_id = make_run_id(scenario);
  const std::vector<std::string> common{"--scenario", scenario.file,    "--domain",
                                        std::to_string(domain_id), "--run-id", run_id,
                                        "--log-level", options.service_log_level,
                                        "--realtime-factor", std::to_string(options.realtime_factor)};
  std::vector<Child> children;
  auto start = [&](const std::string& role, const std::string& name,
                   std::vector<std::string> extra = {}) {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    const fs::path binary = service_binary(role);
    if (!fs::exists(binary)) throw std::runtime_error("missing service binary " + binary.string());
    Child child;
    child.role = role;
    child.name = name;
    child.pid = spawn(binary, args);
    children.push_back(child);
    spdlog::debug("started {} ({}) as pid {}", name, role, children.back().pid);
  };
  try {
    start("orchestrator", "orchestrator");
    if (scenario.logger.enabled) start("logger", scenario.logger.name, {"--db", db_path});
    start("motor", scenario.motor.name);
    start("terrain", scenario.terrain.name);
    start("vehicle", scenario.vehicle.name);
  } catch (const std::exception& e) {
    stop_all(children, std::chrono::milliseconds(2000));
    throw;
  }

  while (any_running(children)) {
    if (interrupt_requested()) {
      spdlog::warn("interrupted: stopping every participant");
      stop_all(children, std::chrono::milliseconds(1500));
      return kExitInterrupted;
    }
    if (Child* failed = reap(children)) {
      spdlog::error("participant {} (role {}, pid {}) {}", failed->name, failed->role,
                    failed->pid, failed->how);
      const int code = failed->exit_code == kExitUsage ? kExitFailed : failed->exit_code;
      stop_all(children, std::chrono::milliseconds(2000));
      return code == kExitInterrupted ? kExitFailed : code;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return kExitOk;
}

std::string results_table(const Scenario& scenario, const RunSummary& summary) {
  std::ostringstream out;
  for (const auto& [id, v] : summary.vehicles) {
    out << "\n" << scenario.name << " / " << id << " (" << summary.mode << ", "
        << summary.steps << " steps, " << fixed(summary.sim_time_s, 3) << " s simulated in "
        << fixed(summary.wall_time_s, 3) << " s)\n";
    struct Line {
      const char* label;
      double ours;
      const char* reference_key;
    };
    const std::vector<Line> lines{
        {"top speed [m/s]", v.top_speed_mps, "top_speed_mps"},
        {"distance, acceleration [m]", v.distance_m.acceleration, "distance_acceleration_m"},
        {"distance, cruising [m]", v.distance_m.cruising, "distance_cruising_m"},
        {"distance, powered [m]", v.distance_m.acceleration + v.distance_m.cruising,
         "distance_powered_m"},
        {"distance, deceleration [m]", v.distance_m.deceleration, "distance_deceleration_m"},
        {"distance, total [m]", v.distance_m.total, "distance_total_m"},
        {"deceleration time [s]", v.deceleration_time_s.value_or(std::nan("")),
         "deceleration_time_s"},
        {"deceleration time, paper convention [s]", v.deceleration_time_paper_convention_s,
         "deceleration_time_paper_convention_s"},
        {"steady tractive force [N]", v.steady_state_forces_n.tractive, "tractive_force_n"},
        {"steady rolling resistance [N]", v.steady_state_forces_n.rolling, "rolling_resistance_n"},
        {"steady grade resistance [N]", v.steady_state_forces_n.grade, "grade_resistance_n"},
    };
    out << "  " << std::left << std::setw(42) << "quantity" << std::right << std::setw(10)
        << "ours" << std::setw(10) << "paper" << std::setw(10) << "diff" << "\n";
    for (const Line& l : lines) {
      out << "  " << std::left << std::setw(42) << l.label << std::right << std::setw(10)
          << fixed(l.ours, 4);
      auto ref = scenario.reference.find(l.reference_key);
      if (ref != scenario.reference.end()) {
        const double diff = ref->second != 0.0 ? (l.ours - ref->second) / std::abs(ref->second) * 100.0
                                               : l.ours - ref->second;
        out << std::setw(10) << fixed(ref->second, 4) << std::setw(9)
            << (ref->second != 0.0 ? fixed(diff, 1) + "%" : fixed(diff, 3) + " ");
      }
      out << "\n";
    }
  }
  return out.str();
}

int run_scenarios(const RunOptions& options) {
  std::vector<Scenario> scenarios;
  for (const auto& path : options.scenario_paths) scenarios.push_back(load_scenario(path));
  const int base_domain = options.domain_id >= 0 ? options.domain_id : 1 + getpid() % 200;
  int exit_code = kExitOk;
  for (std::size_t i = 0; i < scenarios.size() && exit_code == kExitOk; ++i) {
    const Scenario& scenario = scenarios[i];
    const fs::path out = scenarios.size() == 1 ? fs::path(options.out_dir)
                                               : fs::path(options.out_dir) / scenario.name;
    fs::create_directories(out);
    const std::string db_path = (out / "run.db").string();
    spdlog::info("running {} ({}) into {}", scenario.name, options.mode, out.string());
    const auto wall_start = Clock::now();
    if (options.mode == "in-process") {
      run_in_process(scenario, db_path, options.realtime_factor);
      if (interrupt_requested()) exit_code = kExitInterrupted;
    } else {
      exit_code = run_distributed(scenario, db_path, options,
                                  (base_domain + static_cast<int>(i)) % 233);
    }
    if (exit_code != kExitOk) {
      spdlog::error("{}: run failed ({}); the recording in {} holds the steps completed so far",
                    scenario.name, exit_code, db_path);
      break;
    }
    RunSummary summary = summarize_recording(db_path, scenario);
    summary.mode = options.mode;
    summary.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    std::ofstream((out / "summary.json").string()) << to_json(summary).dump(2) << "\n";
    std::cout << results_table(scenario, summary) << std::flush;
  }
  return exit_code;
}

}  // namespace cosim
