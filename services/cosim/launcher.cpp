#include "cosim/launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <wordexp.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <thread>

#include "cosim/dds.hpp"
#include "cosim/host.hpp"
#include "cosim/in_process.hpp"
#include "cosim/progress.hpp"
#include "cosim/recording.hpp"
#include "cosim/report.hpp"
#include "cosim/results.hpp"
#include "cosim/spawn.hpp"
#include "motor/motor_kind.hpp"
#include "motor/motor_model.hpp"
#include "terrain/terrain_kind.hpp"
#include "vehicle/vehicle_kind.hpp"

namespace cosim {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Child {
  std::string role;
  std::string name;
  std::string host;  ///< "" on the launcher's machine
  pid_t pid = -1;
  bool running = true;
  int exit_code = 0;
  std::string how;  ///< "exited with code N" / "killed by signal N"
};

/// "motor (role motor)", or "motor (role motor, host h2)" on another host; `more` is added
/// inside the parentheses.
std::string who(const Child& child, const std::string& more = "") {
  return child.name + " (role " + child.role + (child.host.empty() ? "" : ", host " + child.host) +
         more + ")";
}

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& word : words) out += (out.empty() ? "" : " ") + word;
  return out;
}

/// Whose progress the progress line shows: the vehicle's, else the first component's.
const ComponentConfig& progress_component(const Scenario& scenario) {
  const ComponentConfig* vehicle = scenario.first_of_kind("vehicle");
  return vehicle != nullptr ? *vehicle : scenario.components.front();
}

fs::path service_binary(const std::string& role) {
  return fs::read_symlink("/proc/self/exe").parent_path() / ("cosim-" + role);
}

std::string describe(int status) {
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return "could not be started (exec failed)";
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

/// How long the rest of a run may take to end by the orchestrator's ABORT, after a
/// participant reported its failure and left: the orchestrator sees the report within
/// milliseconds, the models flush for 300 ms at most, the logger then closes the recording.
constexpr std::chrono::milliseconds kOrchestratorAbortGrace{3000};

/// How long the participants may take to exit once the orchestrator has ended the run
/// successfully, which it does only after the logger committed the recording. They take
/// milliseconds; a process still there after this is stuck in its teardown (Fast DDS 2.9
/// can deadlock deleting a secured participant: two receive threads and its event thread
/// wait on each other) and is stopped, and the run keeps its result.
constexpr std::chrono::seconds kExitAfterRunGrace{10};

/// Reaps children until every one has ended or `timeout` has passed.
void await_end_of_run(std::vector<Child>& children, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (any_running(children) && Clock::now() < deadline) {
    reap(children);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

/// SIGTERM to every child still running, SIGKILL after the grace period.
void stop_all(std::vector<Child>& children, std::chrono::milliseconds grace) {
  for (Child& c : children) {
    if (c.running) kill(c.pid, SIGTERM);
  }
  await_end_of_run(children, grace);
  for (Child& c : children) {
    if (c.running) {
      spdlog::warn("{} did not stop within {} ms of SIGTERM; killing it", who(c), grace.count());
      kill(c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
      c.running = false;
      c.how = "killed after the grace period";
      c.exit_code = 128 + SIGKILL;
    }
  }
}

/// A participant killed by a signal leaves Fast DDS shared-memory ports and segments in
/// /dev/shm. `fastdds shm clean` (fastdds-tools) removes those no live process uses.
void clean_shared_memory_after(const std::vector<Child>& children) {
  const bool killed = std::any_of(children.begin(), children.end(),
                                  [](const Child& c) { return c.exit_code >= 128; });
  if (!killed) return;
  const pid_t pid = fork();
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_WRONLY);
    dup2(null_fd, 1);
    dup2(null_fd, 2);
    execlp("fastdds", "fastdds", "shm", "clean", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  if (pid > 0) waitpid(pid, &status, 0);
  if (pid < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    spdlog::warn("could not clean stale shared memory (`fastdds shm clean` failed)");
  }
}

/// Whether the recording at `db_path` holds at least one step.
bool recorded_a_step(const std::string& db_path) {
  std::error_code ec;
  if (!fs::exists(db_path, ec)) return false;
  try {
    return Recording(db_path).stats(TopicTraits<VehicleState>::topic).rows > 0;
  } catch (const RecordingError&) {
    return false;
  }
}

/// What the recording of a failed run holds, read from it: the instant up to which every
/// topic has its rows, the last step, and the outcome it records.
std::string recording_holds(const std::string& db_path) {
  try {
    const Recording recording(db_path);
    long long through_ns = -1, last_step = -1;
    bool any = false, every = true;
    for (const TopicInfo& t : recording.topics()) {
      const TableStats s = recording.stats(t.topic);
      if (s.rows == 0) {
        every = false;
        continue;
      }
      through_ns = any ? std::min(through_ns, s.last_time_ns) : s.last_time_ns;
      last_step = std::max(last_step, s.last_step);
      any = true;
    }
    const std::string outcome = "outcome \"" + recording.metadata("outcome", "?") + "\"";
    if (!any || !every) return "holds no complete step (" + outcome + ")";
    return fmt::format("holds every topic up to t = {} s, last step {} ({})", to_seconds(through_ns),
                       last_step, outcome);
  } catch (const RecordingError& e) {
    return std::string("cannot be read: ") + e.what();
  }
}

/// How often a secured run is started in all, when its admission fails. Fast DDS 2.9 now
/// and then never completes the DDS-Security handshake of one pair of participants: a
/// participant that discovers two others at once, on two receive threads, races on the
/// SecurityManager's temporaries and never adds one's handshake reader (docs/security.md;
/// unicast discovery, one socket, avoids it). The orchestrator then ends the run at its
/// join timeout before any step, and starting the run afresh, with new participants,
/// works. Measured with the camera beside the paper's floor (6 participants, 2 vCPUs): 43
/// of 177 attempts stalled (24 %). At that rate 3 attempts leave about one run in 70
/// failing (it happened in CI), 5 one in 1300.
constexpr int kSecureRunAttempts = 5;

std::string make_run_id(const Scenario& scenario) {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  std::string name = scenario.name.substr(0, 32);
  // It names the run's DDS partition, where these are wildcards.
  for (char& c : name)
    if (std::string_view("*?[]\\").find(c) != std::string_view::npos) c = '_';
  return name + "-" + std::to_string(getpid()) + "-" +
         std::to_string(std::chrono::duration_cast<std::chrono::microseconds>(now).count() %
                        1000000000);
}

/// A command line split into words as a shell would (quotes, no command substitution).
/// `key` names the scenario key it came from, for the error.
std::vector<std::string> split_words(const std::string& text, const std::string& scenario_file,
                                     const std::string& key) {
  wordexp_t words{};
  if (wordexp(text.c_str(), &words, WRDE_NOCMD | WRDE_UNDEF) != 0) {
    throw std::invalid_argument(scenario_file + ": " + key +
                                ": cannot split command line: " + text);
  }
  std::vector<std::string> out(words.we_wordv, words.we_wordv + words.we_wordc);
  wordfree(&words);
  if (out.empty()) throw std::invalid_argument(scenario_file + ": " + key + ": empty command line");
  return out;
}

/// The words of an `exec:` command line with its {placeholders} filled in. The program, if
/// given as a relative path, is found beside the scenario file.
std::vector<std::string> exec_words(const std::string& command,
                                    const std::map<std::string, std::string>& values,
                                    const std::string& scenario_file) {
  std::string text = command;
  for (const auto& [key, value] : values) {
    const std::string placeholder = "{" + key + "}";
    for (auto at = text.find(placeholder); at != std::string::npos;
         at = text.find(placeholder, at)) {
      text.replace(at, placeholder.size(), value);
      at += value.size();
    }
  }
  std::vector<std::string> out = split_words(text, scenario_file, "exec");
  if (out[0].find('/') != std::string::npos && fs::path(out[0]).is_relative()) {
    out[0] = (fs::path(scenario_file).parent_path() / out[0]).string();
  }
  return out;
}

/// "" when `program` (a path, or a name looked up in PATH as execvp does) can be run, else
/// why not.
std::string not_runnable(const std::string& program) {
  const auto executable = [](const fs::path& p) {
    std::error_code error;
    return fs::is_regular_file(p, error) && ::access(p.c_str(), X_OK) == 0;
  };
  if (program.find('/') != std::string::npos) {
    std::error_code error;
    if (!fs::exists(program, error)) return "no such file";
    return executable(program) ? "" : "not an executable file";
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (executable(fs::path(dir.empty() ? "." : dir) / program)) return {};
  return "not found in PATH";
}

/// `word` quoted for a POSIX shell.
std::string shell_quoted(const std::string& word) {
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// The command that runs `command` on `host` (docs/multi-host.md): the host's launch prefix
/// followed by the command's words, or with its `{command}` word replaced by the whole command
/// line shell-quoted as one word (for `ssh`, which hands a remote shell one string).
std::vector<std::string> on_host(const Scenario& scenario, const std::string& host,
                                 const std::vector<std::string>& command) {
  if (host.empty() || scenario.hosts.at(host).launch.empty()) return command;
  // wordexp refuses braces: the placeholder becomes a plain word before the split.
  const std::string placeholder = "{command}", marker = "COSIM_COMMAND_LINE_MARKER";
  std::string launch = scenario.hosts.at(host).launch;
  for (auto at = launch.find(placeholder); at != std::string::npos; at = launch.find(placeholder))
    launch.replace(at, placeholder.size(), marker);
  const std::vector<std::string> prefix =
      split_words(launch, scenario.file, "hosts." + host + ".launch");
  std::string quoted;
  for (const auto& word : command) quoted += (quoted.empty() ? "" : " ") + shell_quoted(word);
  std::vector<std::string> out;
  bool placed = false;
  for (const auto& word : prefix) {
    if (word == marker) {
      out.push_back(quoted);
      placed = true;
    } else {
      out.push_back(word);
    }
  }
  if (!placed) out.insert(out.end(), command.begin(), command.end());
  return out;
}

}  // namespace

void check_security_identities(const Scenario& scenario, int domain_id) {
  if (!scenario.security.enabled()) return;
  // Participants played by an exec: command or an external process bring their own
  // identity; everyone the launcher starts, and the launcher itself, are checked here.
  std::set<std::string> others;
  for (const ComponentDecl& c : scenario.structure.components)
    if (c.implementation == Implementation::exec || c.implementation == Implementation::external)
      others.insert(c.participant_name());
  for (const ParticipantAccess& access : scenario_access(scenario)) {
    if (access.role == "cli" || access.role == "replay" || others.count(access.name) != 0)
      continue;
    validate_identity(scenario.security, access.name, access, domain_id);
  }
}

int run_distributed(const Scenario& scenario, const std::string& db_path, const RunOptions& options,
                    int domain_id, std::map<std::string, long long>* pids) {
  const std::string run_id = options.run_id.empty() ? make_run_id(scenario) : options.run_id;
  std::vector<std::string> common{"--scenario",        scenario.file,
                                  "--domain",          std::to_string(domain_id),
                                  "--run-id",          run_id,
                                  "--log-level",       options.service_log_level,
                                  "--realtime-factor", std::to_string(options.realtime_factor)};
  if (options.default_partition) common.push_back("--default-partition");
  const std::vector<std::string> partitions = run_partitions(run_id, options.default_partition);
  // Where to look at it live (cosim topics/participants/echo --domain N) and what an
  // external participant must join with.
  spdlog::info("{}: DDS domain {}, run id {}", scenario.name, domain_id, run_id);
  if (scenario.security.enabled()) {
    common.push_back("--secure");
    common.push_back(scenario.security.dir);
  }
  std::vector<Child> children;
  // Starts `command` for a role on its host, supervised.
  auto launch = [&](const std::string& role, const std::string& name, const std::string& host,
                    const std::vector<std::string>& command) {
    Child child;
    child.role = role;
    child.name = name;
    child.host = host;
    const std::vector<std::string> words = on_host(scenario, host, command);
    child.pid = spawn(words);
    if (pids != nullptr && host.empty() && child.pid > 0) (*pids)[name] = child.pid;
    children.push_back(child);
    spdlog::debug("started {} as pid {}: {}", who(child), child.pid, joined(words));
  };
  auto start = [&](const std::string& role, const std::string& name, const std::string& host,
                   std::vector<std::string> extra = {}) {
    const fs::path binary = service_binary(role);
    if (!fs::exists(binary)) throw std::runtime_error("missing service binary " + binary.string());
    std::vector<std::string> command{binary.string()};
    command.insert(command.end(), common.begin(), common.end());
    command.insert(command.end(), extra.begin(), extra.end());
    launch(role, name, host, command);
  };
  std::string vehicles;
  for (const auto& id : scenario.vehicle_ids) vehicles += (vehicles.empty() ? "" : ",") + id;
  // The words of `config`'s exec: command, its placeholders filled in.
  auto exec_command = [&](const std::string& role, const ParticipantConfig& config,
                          SimTimeNs period_ns, const std::string& params_json) {
    return exec_words(config.exec_command,
                      {{"domain", std::to_string(domain_id)},
                       {"run_id", run_id},
                       {"name", config.name},
                       {"role", role},
                       {"scenario", scenario.file},
                       {"period_ns", std::to_string(period_ns)},
                       {"vehicle_period_ns", std::to_string(scenario.period_of("vehicle"))},
                       {"max_time_ns", std::to_string(scenario.end.max_time_ns)},
                       {"vehicles", vehicles},
                       {"security_dir", scenario.security.dir},
                       {"params_json", shell_quoted(params_json)},
                       {"bindir", service_binary(role).parent_path().string()}},
                      scenario.file);
  };
  // Starts a stepped role as the scenario says: our service, a command line, or nobody.
  auto start_role = [&](const std::string& role, const ParticipantConfig& config,
                        SimTimeNs period_ns, const std::string& params_json = "{}",
                        const std::vector<std::string>& extra = {}) {
    if (config.implementation == Implementation::external) {
      spdlog::info("waiting for external participant {} (role {}): --domain {} --run-id {}{}{}",
                   config.name, role, domain_id, run_id,
                   options.default_partition ? " --default-partition (DDS's default partition)"
                                             : " (DDS partition \"" + run_id + "\")",
                   params_json == "{}" ? "" : "; its parameters: " + params_json);
      return;
    }
    if (config.implementation != Implementation::exec) {
      start(role, config.name, config.host, extra);
      return;
    }
    launch(role, config.name, config.host, exec_command(role, config, period_ns, params_json));
  };
  // Every exec: program that runs on this machine exists and may be run, before anything
  // starts (else the child's exit 127 would be all the user gets).
  for (const ComponentConfig& c : scenario.components) {
    if (c.implementation != Implementation::exec || !c.host.empty()) continue;
    const std::string program =
        exec_command(c.kind, c, c.period_ns, c.setup->parameters_json).front();
    const std::string problem = not_runnable(program);
    if (!problem.empty())
      throw ScenarioError(scenario.file, scenario.structure.find(c.component)->at.key + ".exec",
                          "cannot run `" + program + "`: " + problem);
  }
  try {
    start("orchestrator", "orchestrator", scenario.orchestrator_host);
    if (scenario.logger.enabled)
      start("logger", scenario.logger.name, scenario.logger.host, {"--db", db_path});
    for (const ComponentConfig& c : scenario.components) {
      // A kind with a program of its own (the paper's), or someone else's program.
      const ComponentKind* kind = kind_registry().find(c.kind);
      if (c.implementation != Implementation::builtin || !kind->service.empty()) {
        const std::string role = kind->service.empty() ? c.kind : kind->service;
        // A kind of one instance has one program; the others are told which to play.
        std::vector<std::string> which;
        if (!kind->service.empty() && !kind->singleton) which = {"--component", c.component};
        start_role(role, c, c.period_ns, c.setup->parameters_json, which);
        continue;
      }
      const fs::path binary = service_binary(kind->program.empty() ? "component" : kind->program);
      if (!fs::exists(binary))
        throw std::runtime_error("missing service binary " + binary.string());
      std::vector<std::string> command{binary.string()};
      command.insert(command.end(), common.begin(), common.end());
      command.insert(command.end(), {"--component", c.name});
      launch(c.kind, c.name, c.host, command);
    }
  } catch (const std::exception& e) {
    stop_all(children, std::chrono::milliseconds(2000));
    throw;
  }

  // On a terminal, follow the vehicle's progress reports for the progress line (else the
  // first component's).
  const ComponentConfig& followed = progress_component(scenario);
  ProgressDisplay progress(scenario.name, scenario.end.max_time_ns, followed.period_ns);
  std::unique_ptr<DdsParticipant> watcher;
  std::unique_ptr<DdsReader<ParticipantStatus>> statuses;
  if (progress.enabled()) {
    watcher = std::make_unique<DdsParticipant>(domain_id, "cosim-launcher", scenario.network,
                                               JoinSecurity{scenario.security, "cosim-launcher"},
                                               partitions);
    statuses = watcher->reader<ParticipantStatus>(QosKind::status, kParticipantStatusTopic);
  }
  // Started first, so always there; its end decides the run's.
  Child& orchestrator = *std::find_if(children.begin(), children.end(),
                                      [](const Child& c) { return c.role == "orchestrator"; });
  std::optional<Clock::time_point> run_ended;
  while (any_running(children)) {
    if (statuses) {
      statuses->take_all([&](const ParticipantStatus& s, const SampleOrigin&) {
        if (s.run_id() == run_id && s.name() == followed.name) progress.update(s.last_sim_time_ns());
      });
    }
    if (interrupt_requested()) {
      progress.finish();
      spdlog::warn("interrupted: stopping every participant");
      stop_all(children, std::chrono::milliseconds(1500));
      clean_shared_memory_after(children);
      return kExitInterrupted;
    }
    Child* failed = reap(children);
    if (failed != nullptr && failed->role != "orchestrator" && failed->exit_code == kExitAborted) {
      // Aborted by the orchestrator: its own exit code and log line say why.
      failed = nullptr;
    }
    if (failed == nullptr && !orchestrator.running && orchestrator.exit_code != 0)
      failed = &orchestrator;
    if (failed != nullptr) {
      progress.finish();
      spdlog::error("participant {} {}", who(*failed, ", pid " + std::to_string(failed->pid)),
                    failed->how);
      // Every ending is one of the documented codes: a participant that died of a signal
      // (137, 139), could not be started (127) or ended otherwise failed the run (1).
      const int code = failed->exit_code;
      const bool documented =
          code == kExitTimeout || code == kExitAborted || code == kExitRefused;
      // A participant that reported its failure before leaving (codes 1 and 3) told the
      // orchestrator, which aborts the run naming it: that reason is what the recording's
      // outcome and every survivor say, so the run gets a moment to end that way first.
      if (failed->role != "orchestrator" && (code == kExitFailed || code == kExitTimeout))
        await_end_of_run(children, kOrchestratorAbortGrace);
      stop_all(children, std::chrono::milliseconds(2000));
      clean_shared_memory_after(children);
      return documented ? code : kExitFailed;
    }
    if (!orchestrator.running && !run_ended) run_ended = Clock::now();  // it ended with 0
    if (run_ended && Clock::now() - *run_ended > kExitAfterRunGrace) {
      progress.finish();
      for (const Child& c : children) {
        if (!c.running) continue;
        spdlog::warn("participant {} had not exited {} s after the run ended; stopping it{}",
                     who(c, ", pid " + std::to_string(c.pid)), kExitAfterRunGrace.count(),
                     scenario.logger.enabled ? " (the recording is complete)" : "");
      }
      stop_all(children, std::chrono::milliseconds(2000));
      clean_shared_memory_after(children);
      return kExitOk;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return kExitOk;
}

/// What an earlier run (and `cosim report` / `cosim plot` into its folder) left in `out`:
/// removed, so that nothing stale stays beside the new run. Says what it removed.
/// An uphill segment whose grade and rolling resistance exceed what the motors give at
/// stall (at the wheel, at full supply) cannot be climbed: the vehicle rolls back. Said
/// before the run, for each vehicle of the fleet (their masses may differ), when every
/// motor is the project's own (others answer for their own torque).
static void warn_of_slopes_too_steep(const Scenario& scenario) {
  if (scenario.first_of_kind("vehicle") == nullptr) return;
  double stall_force_n = 0.0;
  for (const MotorConfig* m : motors(scenario)) {
    if (m->implementation != Implementation::builtin) return;
    stall_force_n += tractive_force_n(vehicle_of(scenario).drivetrain, m->stall_torque_nm);
  }
  if (terrain_of(scenario).implementation != Implementation::builtin) return;
  const std::vector<FloorSegment>& segments = terrain_of(scenario).segments;
  for (std::size_t v = 0; v < scenario.vehicle_ids.size(); ++v) {
    const VehicleConfig vehicle = vehicle_config(scenario, v);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const FloorSegment& s = segments[i];
      if (s.slope_rad <= 0.0) continue;
      const double weight_n = vehicle.mass_kg * vehicle.gravity_mps2;
      const double needed_n = weight_n * (std::sin(s.slope_rad) + s.rolling_coefficient * std::cos(s.slope_rad));
      if (needed_n <= stall_force_n) continue;
      spdlog::warn("{}: terrain.segments[{}] ({:.3g}° uphill) needs {:.4g} N to climb for vehicle {}, "
                   "more than the motors' {:.4g} N at stall: it stops and rolls back there",
                   scenario.name, i, s.slope_rad * 180.0 / 3.14159265358979323846, needed_n,
                   scenario.vehicle_ids[v], stall_force_n);
    }
  }
}

static void clear_earlier_run(const fs::path& out) {
  std::string removed;
  for (const char* name : {"run.db", "run.db-wal", "run.db-shm", "run.db-journal",
                           "run.db-reserve", "summary.json", "report.md", "figures"}) {
    std::error_code error;
    const fs::path path = out / name;
    if (!fs::exists(path, error)) continue;
    fs::remove_all(path, error);
    if (error)
      throw std::invalid_argument("--out " + out.string() + ": cannot remove the earlier run's " +
                                  name + " (" + error.message() + ")");
    removed += std::string(removed.empty() ? "" : ", ") + name;
  }
  if (!removed.empty())
    spdlog::info("{} held an earlier run: removed its {}", out.string(), removed);
}

int run_scenarios(const RunOptions& options) {
  std::vector<Scenario> scenarios;
  for (const auto& path : options.scenario_paths) scenarios.push_back(load_scenario(path));
  const int base_domain = options.domain_id >= 0 ? options.domain_id : 1 + getpid() % 200;
  const auto domain_of = [&](std::size_t i) { return (base_domain + static_cast<int>(i)) % 233; };
  // Every identity of every run is checked before the first process starts.
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    if (!options.secure_dir.empty()) scenarios[i].security.dir = options.secure_dir;
    if (scenarios[i].security.enabled())
      scenarios[i].security.dir = fs::absolute(scenarios[i].security.dir).string();
    if (options.mode != "in-process") check_security_identities(scenarios[i], domain_of(i));
  }
  // Several scenarios go to DIR/<scenario>: their names must differ.
  for (std::size_t j = 0; j < scenarios.size(); ++j)
    for (std::size_t i = 0; i < j && scenarios.size() > 1; ++i)
      if (scenarios[i].name == scenarios[j].name)
        throw ScenarioError(scenarios[j].file, "scenario",
                            "the name `" + scenarios[j].name + "` is also that of " +
                                scenarios[i].file + ": both runs would write " +
                                (fs::path(options.out_dir) / scenarios[j].name).string() +
                                " (give each its own `scenario:` name)");
  const auto out_of = [&](std::size_t i) {
    return scenarios.size() == 1 ? fs::path(options.out_dir)
                                 : fs::path(options.out_dir) / scenarios[i].name;
  };
  // Every output folder exists, and holds nothing of an earlier run, before the first
  // process starts.
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    std::error_code error;
    fs::create_directories(out_of(i), error);
    if (error || !fs::is_directory(out_of(i)))
      throw std::invalid_argument("--out " + out_of(i).string() + ": cannot create the folder (" +
                                  (error ? error.message() : "a file is in the way") + ")");
    clear_earlier_run(out_of(i));
  }
  for (const Scenario& scenario : scenarios) warn_of_slopes_too_steep(scenario);
  int exit_code = kExitOk;
  for (std::size_t i = 0; i < scenarios.size() && exit_code == kExitOk; ++i) {
    const Scenario& scenario = scenarios[i];
    const fs::path out = out_of(i);
    const std::string db_path = (out / "run.db").string();
    spdlog::info("running {} ({}) into {}", scenario.name, options.mode, out.string());
    const auto wall_start = Clock::now();
    int attempts = 1;
    if (options.mode == "in-process") {
      ProgressDisplay progress(scenario.name, scenario.end.max_time_ns,
                               progress_component(scenario).period_ns);
      run_in_process(scenario, db_path, options.realtime_factor,
                     [&](SimTimeNs reached_ns) { progress.update(reached_ns); });
      if (interrupt_requested()) exit_code = kExitInterrupted;
    } else {
      for (int attempt = 1;; ++attempt) {
        attempts = attempt;
        std::map<std::string, long long> pids;
        exit_code = run_distributed(scenario, db_path, options, domain_of(i), &pids);
        if (const std::string problem = settle_recording(
                db_path, "failed: the logger ended without closing the recording", pids);
            !problem.empty())
          spdlog::warn("{}: {}", scenario.name, problem);
        if (exit_code != kExitTimeout || !scenario.security.enabled() ||
            attempt == kSecureRunAttempts || recorded_a_step(db_path))
          break;
        spdlog::warn(
            "{}: the secured participants did not all authenticate each other (a Fast DDS 2.9 "
            "handshake that never completes; `network: {{peers: [...]}}` avoids it, "
            "docs/security.md); starting the run again ({} of {})",
            scenario.name, attempt + 1, kSecureRunAttempts);
      }
    }
    if (exit_code != kExitOk) {
      if (fs::exists(db_path))
        spdlog::error("{}: run failed ({}); the recording {} {}", scenario.name, exit_code, db_path,
                      recording_holds(db_path));
      else
        // before anything was recorded, or the recording was deleted while it was written
        spdlog::error("{}: run failed ({}); there is no recording (no {})", scenario.name,
                      exit_code, db_path);
      break;
    }
    const double wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
    if (!scenario.logger.enabled) {
      std::cout << "\n"
                << scenario.name << ": completed in " << wall_s
                << " s; not recorded (logger.enabled is false), so no results table\n";
      continue;
    }
    RunSummary summary = summarize_recording(db_path, scenario);
    summary.mode = options.mode;
    summary.wall_time_s = wall_s;
    summary.attempts = attempts;
    write_text(out / "summary.json", to_json(summary).dump(2) + "\n");
    // A vehicle that never moves is most often a unit slip (mass_kg: 1000 for 1.0 kg).
    for (const auto& [id, v] : summary.vehicles)
      if (v.top_speed_mps == 0.0 && v.distance_m.total == 0.0)
        spdlog::warn(
            "{}: vehicle {} never moved: its tractive force ({} N) never overcame rolling ({} N) "
            "and grade ({} N) resistance; check mass_kg, the motor's torque line and the slope "
            "for a unit slip",
            scenario.name, id, v.steady_state_forces_n.tractive, v.steady_state_forces_n.rolling,
            v.steady_state_forces_n.grade);
    std::cout << results_table(scenario, summary) << std::flush;
    if (attempts > 1)
      std::cout << scenario.name << ": started " << attempts
                << " times: the DDS-Security handshake stalled before (summary.json "
                   "\"attempts\")\n";
  }
  return exit_code;
}

}  // namespace cosim
