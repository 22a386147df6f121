#include "bench/bench_measures.hpp"

#include <sqlite3.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>

#include "bench/federation_participants.hpp"
#include "cosim/dds.hpp"
#include "cosim/host.hpp"
#include "cosim/recorder.hpp"
#include "cosim/scenario.hpp"
#include "cosim/step_times.hpp"

namespace cosim::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr SimTimeNs kFederationPeriodNs = 1'000'000;
constexpr auto kJoinTimeout = std::chrono::seconds(30);

struct StepFigures {
  long steps = 0;
  double steps_per_s = 0.0;
  Distribution step_us;
};

/// Step rate and step times from the completions recorded by StepTimes.
StepFigures step_figures(const StepTimesRecord& record, const std::string& path) {
  const auto& done = record.completed_ns;
  if (done.size() < 2) throw std::runtime_error(path + ": fewer than 2 steps recorded");
  std::vector<double> intervals_us;
  intervals_us.reserve(done.size() - 1);
  for (std::size_t i = 1; i < done.size(); ++i)
    intervals_us.push_back(static_cast<double>(done[i] - done[i - 1]) / 1e3);
  StepFigures f;
  f.steps = static_cast<long>(done.size());
  f.steps_per_s = static_cast<double>(done.size() - 1) /
                  (static_cast<double>(done.back() - done.front()) / 1e9);
  f.step_us = distribution(std::move(intervals_us));
  return f;
}

std::string vehicle_id(int i) {
  char id[16];
  std::snprintf(id, sizeof id, "v%04d", i);
  return id;
}

/// Rows of the four step tables of a recording.
long long recorded_rows(const std::string& db_path) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error(db_path + ": cannot open the recording");
  }
  long long rows = 0;
  for (const char* table :
       {"vehicle_kinematics", "motor_state", "terrain_state", "vehicle_state"}) {
    sqlite3_stmt* statement = nullptr;
    const std::string sql = std::string("SELECT count(*) FROM ") + table;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK &&
        sqlite3_step(statement) == SQLITE_ROW) {
      rows += sqlite3_column_int64(statement, 0);
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return rows;
}

/// The last modification of a recording (its file or its write-ahead log), CLOCK_REALTIME ns.
std::int64_t last_write_ns(const std::string& db_path) {
  std::int64_t latest = 0;
  for (const std::string& path : {db_path, db_path + "-wal"}) {
    struct stat info {};
    if (stat(path.c_str(), &info) == 0) {
      latest = std::max(latest, static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1'000'000'000 +
                                    info.st_mtim.tv_nsec);
    }
  }
  return latest;
}

std::runtime_error failure(const std::string& what, const std::string& log_path) {
  return std::runtime_error(what + " (log: " + log_path + ")");
}

}  // namespace

std::string BenchContext::next_stem(const std::string& tag) {
  char number[16];
  std::snprintf(number, sizeof number, "%03d-", ++runs);
  return (fs::path(work_dir) / (number + tag)).string();
}

std::map<std::string, std::string> BenchContext::env(
    std::map<std::string, std::string> extra) const {
  extra.insert(child_env.begin(), child_env.end());
  return extra;
}

RttRun measure_round_trip(BenchContext& context, int round_trips, int warmup, RttMode mode,
                          int echoes) {
  const int domain = context.next_domain();
  const bool listener = mode == RttMode::listener;
  const std::string stem = context.next_stem(std::string(echoes > 1 ? "fan-out-" : "") +
                                             (listener ? "round-trip-listener" : "round-trip"));
  DdsParticipant dds(domain, "bench-ping");
  DeferringWriter<VehicleKinematics> ping(
      dds.writer<VehicleKinematics>(QosKind::step_data, "bench_ping"));
  // One reader per echo, each on its own topic: the vehicle of a step reads the motor's
  // and the terrain's answers on two topics too.
  std::vector<std::unique_ptr<DdsReader<VehicleKinematics>>> pongs;
  std::vector<std::unique_ptr<Process>> echo_processes;
  WaitSet waitset;
  for (int e = 0; e < echoes; ++e) {
    const std::string topic = echoes > 1 ? "bench_pong_" + std::to_string(e) : "bench_pong";
    pongs.push_back(dds.reader<VehicleKinematics>(QosKind::step_data, topic));
    waitset.attach(*pongs.back());
    std::vector<std::string> echo_args{"--role",       "echo", "--domain", std::to_string(domain),
                                       "--pong-topic", topic};
    if (listener) echo_args.emplace_back("--listener");
    const std::string log = stem + (echoes > 1 ? "-" + std::to_string(e) : "") + ".log";
    echo_processes.push_back(
        std::make_unique<Process>(ProcessSpec{context.node_binary, echo_args, context.env(), log}));
  }
  const std::string log_path = stem + (echoes > 1 ? "-*" : "") + ".log";
  const auto check_echoes = [&] {
    for (auto& echo : echo_processes)
      if (echo->poll())
        throw failure("echo exited with code " + std::to_string(echo->exit_code()), log_path);
  };

  const auto join_deadline = Clock::now() + kJoinTimeout;
  const auto all_matched = [&] {
    if (ping.base().matched_readers() < echoes) return false;
    for (const auto& pong : pongs)
      if (pong->matched_writers() < 1) return false;
    return true;
  };
  while (!all_matched()) {
    check_echoes();
    if (Clock::now() > join_deadline) throw failure("echo never matched", log_path);
    waitset.wait(milliseconds(10));
  }
  VehicleKinematics sample;
  sample.vehicle_id("ping");
  std::uint64_t sequence = 0;
  std::vector<char> answered(pongs.size(), 0);
  auto send = [&] {
    sample.step(++sequence);
    std::fill(answered.begin(), answered.end(), 0);
    ping.write(sample);
  };
  // Takes every answer that has arrived; true once each echo has answered this sample.
  auto take_answers = [&] {
    bool all = true;
    for (std::size_t e = 0; e < pongs.size(); ++e) {
      pongs[e]->take_all([&](const VehicleKinematics& s, const SampleOrigin&) {
        if (s.step() == sequence) answered[e] = 1;
      });
      all = all && answered[e] != 0;
    }
    return all;
  };
  // One round trip: true when the answers to this sample came back within `timeout`.
  auto round_trip = [&](std::chrono::microseconds timeout) {
    send();
    ping.flush();
    const auto deadline = Clock::now() + timeout;
    while (true) {
      const bool all = take_answers();
      const auto now = Clock::now();
      if (all || now >= deadline) return all;
      waitset.wait(std::chrono::duration_cast<std::chrono::microseconds>(deadline - now));
    }
  };
  // Matched on our side need not mean matched on the echo's: probe until one comes back.
  while (!round_trip(milliseconds(100))) {
    check_echoes();
    if (Clock::now() > join_deadline) throw failure("echo never answered", log_path);
  }
  for (int i = 0; i < warmup; ++i) {
    if (!round_trip(std::chrono::seconds(5))) throw failure("echo stopped answering", log_path);
  }
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(round_trips));
  const auto measured = static_cast<std::size_t>(round_trips);
  // The CPU of the measured round trips: this process's and the echoes', every thread.
  const auto echoes_cpu_ns = [&] {
    std::int64_t sum = 0;
    for (const auto& echo : echo_processes) {
      const std::int64_t cpu = process_cpu_ns(echo->pid());
      if (cpu < 0) return std::int64_t{-1};
      sum += cpu;
    }
    return sum;
  };
  const std::int64_t own_before = own_cpu_ns();
  const std::int64_t echo_before = echoes_cpu_ns();
  if (listener) {
    // Each last answer sends the next ping from the receive thread that delivered it, as
    // the participants' hosts step: no other thread wakes, unless a ping finds no room.
    WaitSet wakeup;
    auto sent = Clock::now();
    Coalescer answer([&] {
      if (!take_answers() || rtt_us.size() >= measured) return;
      rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
      if (rtt_us.size() < measured) {
        sent = Clock::now();
        send();
      }
      if (rtt_us.size() >= measured || ping.pending() > 0) wakeup.wake();
    });
    for (auto& pong : pongs) pong->on_data_available([&] { answer.request(); });
    const auto deadline = Clock::now() + std::chrono::seconds(5) + measured * milliseconds(10);
    std::unique_lock<std::mutex> lock(answer.mutex());
    sent = Clock::now();
    send();
    while (rtt_us.size() < measured && Clock::now() < deadline) {
      ping.flush();
      if (answer.requested()) {
        answer.run_locked();
        continue;
      }
      lock.unlock();
      wakeup.wait(milliseconds(100));
      lock.lock();
    }
    lock.unlock();
    for (auto& pong : pongs) pong->on_data_available(nullptr);
    if (rtt_us.size() < measured) throw failure("echo stopped answering", log_path);
  } else {
    for (std::size_t i = 0; i < measured; ++i) {
      const auto start = Clock::now();
      if (!round_trip(std::chrono::seconds(5))) throw failure("echo stopped answering", log_path);
      rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - start).count());
    }
  }
  const std::int64_t echo_after = echoes_cpu_ns();
  const std::int64_t own_cpu = own_cpu_ns() - own_before;
  for (auto& echo : echo_processes) echo->terminate();
  for (auto& echo : echo_processes) {
    if (echo->wait(std::chrono::seconds(10)) != 0)
      throw failure("echo exited with code " + std::to_string(echo->exit_code()), log_path);
  }
  const std::size_t trips = rtt_us.size();
  return {distribution(std::move(rtt_us)),
          echo_before < 0 || echo_after < 0
              ? 0.0
              : static_cast<double>(echo_after - echo_before + own_cpu) / 1e3 /
                    static_cast<double>(trips)};
}

std::string write_flat_scenario(const BenchContext& context, const FlatScenario& flat,
                                const std::string& stem) {
  const std::string source = flat.source.empty() ? context.flat_scenario : flat.source;
  YAML::Node s = YAML::LoadFile(source);
  s["scenario"] = "bench-" + fs::path(stem).filename().string();
  s["description"] = "cosim-bench: generated from " + source;
  if (s["components"]) {
    for (auto component : s["components"])
      if (component.second["fmu"])
        component.second["fmu"] =
            (fs::path(flat.fmu_dir) / fs::path(component.second["fmu"].as<std::string>()).filename())
                .string();
  }
  YAML::Node vehicles(YAML::NodeType::Sequence);
  for (int i = 1; i <= flat.vehicles; ++i) vehicles.push_back(vehicle_id(i));
  s["vehicles"] = vehicles;
  // The paper's components, in either form of the scenario.
  for (const char* role : {"motor", "vehicle", "terrain"}) {
    if (s["components"]) {
      s["components"][role]["period_ms"] = flat.period_ms;
    } else {
      s[role]["period_ms"] = flat.period_ms;
    }
  }
  s["logger"]["enabled"] = flat.logger;
  if (flat.batched) s["network"]["samples"] = "batched";
  char max_time_s[32];  // the shortest text that reads back as the same double
  std::snprintf(max_time_s, sizeof max_time_s, "%.15g", flat.max_time_s);
  s["end"]["max_time_s"] = YAML::Load(max_time_s);
  s["end"]["stop_when_at_rest"] = false;
  // Long measurements are meant: as many steps as the run takes.
  s["end"]["max_steps"] =
      static_cast<long long>(std::llround(flat.max_time_s / flat.period_ms * 1e3)) + 2;
  s["timeouts"]["join_s"] = 60;
  s.remove("reference");  // the paper's figures are for its 200 ms run to rest, not these
  const std::string path = stem + ".yaml";
  std::ofstream(path) << YAML::Dump(s) << "\n";
  return path;
}

CosimRun run_cosim(BenchContext& context, const FlatScenario& flat, const std::string& mode,
                   bool sample_memory, const std::string& tag) {
  const int domain = context.next_domain();
  const std::string stem = context.next_stem(tag);
  const std::string scenario = write_flat_scenario(context, flat, stem);
  const std::string out_dir = stem + "-run";
  const std::string times_path = stem + ".steps";
  const std::string log_path = stem + ".log";
  fs::remove_all(out_dir);
  fs::remove(times_path);
  Process cosim({context.cosim_binary,
                 {"run", scenario, "--out", out_dir, "--mode", mode, "--domain",
                  std::to_string(domain), "--run-id", bench_run_id(domain), "--log-level", "warn"},
                 context.env({{StepTimes::kEnvironmentVariable, times_path}}),
                 log_path});
  MemorySampler sampler(cosim.pid());
  // 50 ms a step, and 1 ms a vehicle-step: a fleet of 1000 sent per vehicle and recorded
  // takes about 0.5 s a step.
  const double steps = flat.max_time_s / flat.period_ms * 1e3;
  const auto timeout = std::chrono::seconds(120) +
                       milliseconds(static_cast<long>(steps * std::max(50.0, 1.0 * flat.vehicles)));
  const int code = cosim.wait(std::chrono::duration_cast<milliseconds>(timeout),
                              sample_memory ? &sampler : nullptr);
  if (code != 0)
    throw failure(interrupt_requested() ? std::string("interrupted")
                                        : "cosim run exited with code " + std::to_string(code),
                  log_path);
  const StepTimesRecord record = read_step_times(times_path);
  const StepFigures figures = step_figures(record, times_path);
  CosimRun run;
  run.steps = figures.steps;
  run.cpu_s = cosim.cpu_s();
  run.cpu_us_per_step = run.cpu_s * 1e6 / static_cast<double>(std::max<long>(run.steps, 1));
  run.steps_per_s = figures.steps_per_s;
  run.step_us = figures.step_us;
  run.to_first_step_s = static_cast<double>(record.completed_ns.front() - cosim.started_ns()) / 1e9;
  run.command_s = static_cast<double>(cosim.ended_ns() - cosim.started_ns()) / 1e9;
  if (flat.logger) {
    const std::string db = out_dir + "/run.db";
    run.recorded_rows = recorded_rows(db);
    run.recorded_rows_per_s = static_cast<double>(run.recorded_rows) /
                              (static_cast<double>(last_write_ns(db) - record.begin_ns) / 1e9);
  }
  if (sample_memory) run.memory = sampler.result();
  return run;
}

RecorderRun measure_recorder(BenchContext& context, const FlatScenario& flat, long steps) {
  const std::string stem = context.next_stem("recorder-" + std::to_string(flat.vehicles));
  const Scenario scenario = load_scenario(write_flat_scenario(context, flat, stem));
  const std::string db = stem + ".db";
  const auto period_ns = static_cast<SimTimeNs>(std::llround(flat.period_ms * 1e6));
  const auto began = std::chrono::steady_clock::now();
  {
    Recorder recorder(db, scenario, "in-process");
    VehicleKinematics kinematics;
    VehicleState state;
    MotorState motor;
    TerrainState terrain;
    for (long n = 0; n < steps; ++n) {
      const auto step = static_cast<std::uint64_t>(n);
      const SimTimeNs t = n * period_ns;
      for (const std::string& id : scenario.vehicle_ids) {
        // Values that change from row to row, as a run's do.
        const double x = 1e-3 * static_cast<double>(n) + static_cast<double>(id.size());
        kinematics.step(step), kinematics.sim_time_ns(t), kinematics.vehicle_id(id);
        kinematics.position_m(x), kinematics.velocity_mps(0.5 * x);
        state.step(step), state.sim_time_ns(t), state.vehicle_id(id);
        state.position_m(x), state.velocity_mps(0.5 * x), state.acceleration_mps2(0.1 * x);
        motor.step(step), motor.sim_time_ns(t), motor.vehicle_id(id);
        motor.shaft_torque_nm(2.0 - x), motor.current_a(1.0 + x);
        terrain.step(step), terrain.sim_time_ns(t), terrain.vehicle_id(id);
        terrain.rolling_coefficient(0.136);
        if (!(recorder.record(kinematics) && recorder.record(state) && recorder.record(motor) &&
              recorder.record(terrain)))
          throw std::runtime_error(db + ": a row of " + id + " at step " + std::to_string(n) +
                                   " was refused");
      }
    }
    recorder.finish((steps - 1) * period_ns, "completed");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  RecorderRun run;
  run.rows = recorded_rows(db);
  run.rows_per_s = static_cast<double>(run.rows) / seconds;
  run.us_per_vehicle_step =
      seconds * 1e6 / (static_cast<double>(steps) * static_cast<double>(flat.vehicles));
  return run;
}

namespace {

/// The benchmark's stand-in for the orchestrator: admits the federation, starts it, stops
/// it once every member has completed its last step.
class FederationControl {
 public:
  FederationControl(int domain, std::string run_id)
      : dds_(domain, "bench-controller", {}, {}, run_partitions(run_id, false)),  // the run's
        run_id_(std::move(run_id)),
        status_(dds_.reader<ParticipantStatus>(QosKind::status, kParticipantStatusTopic)),
        control_(dds_.writer<RunControl>(QosKind::status, kRunControlTopic)) {
    waitset_.attach(*status_);
  }

  struct Member {
    std::unique_ptr<Process> process;
    std::string log_path;
    ParticipantState state = ParticipantState::joining;
    bool seen = false;
    std::string prefix;
    std::string message;
    Step last_step = -1;
    std::map<std::string, std::set<std::string>> matched;
  };
  std::map<std::string, Member> members;

  /// Waits until `pending(name, member)` is "" for every member (checking that none
  /// failed or died); on timeout names the first member still pending and why.
  template <class Pending>
  void await(Pending pending, Clock::duration timeout, const std::string& what) {
    const auto deadline = Clock::now() + timeout;
    while (true) {
      poll();
      std::string first;
      for (auto& [name, m] : members) {
        if (m.process->poll() || m.state == ParticipantState::failed) {
          throw failure(
              name + " failed (exit " + std::to_string(m.process->exit_code()) + ") " + m.message,
              m.log_path);
        }
        const std::string why = m.seen ? pending(name, m) : "not seen";
        if (first.empty() && !why.empty()) first = name + ": " + why;
      }
      if (first.empty()) return;
      if (Clock::now() > deadline) {
        throw failure("federation: timed out " + what + "; " + first,
                      members.begin()->second.log_path);
      }
      waitset_.wait(milliseconds(20));
    }
  }

  /// "" when `writer`'s endpoint on `topic` matched `reader`'s and the other way round.
  std::string unlinked(const std::string& topic, const std::string& writer_name,
                       const std::string& reader_name) const {
    const Member& writer = members.at(writer_name);
    const Member& reader = members.at(reader_name);
    auto has = [&](const Member& side, const Member& peer) {
      const auto it = side.matched.find(topic);
      return it != side.matched.end() && it->second.count(peer.prefix) > 0;
    };
    if (!has(writer, reader)) return topic + " writer has not matched " + reader_name;
    if (!has(reader, writer)) return topic + " reader of " + reader_name + " has not matched it";
    return {};
  }

  void command(RunCommand c, SimTimeNs final_time_ns) {
    RunControl sample;
    sample.run_id(run_id_);
    sample.command(static_cast<int32_t>(c));
    sample.final_time_ns(final_time_ns);
    control_->write(sample);
  }

 private:
  void poll() {
    status_->take_all([&](const ParticipantStatus& s, const SampleOrigin& origin) {
      if (s.run_id() != run_id_) return;
      auto it = members.find(s.name().c_str());
      if (it == members.end()) return;
      Member& m = it->second;
      m.seen = true;
      m.prefix = origin.participant();
      m.state = static_cast<ParticipantState>(s.state());
      m.message = s.message().c_str();
      m.last_step = s.last_step();
      if (s.matched().size() > 0) m.matched = parse_matched(s.matched().c_str());
    });
  }

  DdsParticipant dds_;
  std::string run_id_;
  std::unique_ptr<DdsReader<ParticipantStatus>> status_;
  std::unique_ptr<DdsWriter<RunControl>> control_;
  WaitSet waitset_;
};

}  // namespace

FederationRun run_federation(BenchContext& context, int participants, long steps) {
  const int domain = context.next_domain();
  const std::string stem = context.next_stem("federation-" + std::to_string(participants));
  const std::string run_id = "bench-" + fs::path(stem).filename().string();
  const std::string times_path = stem + ".steps";
  fs::remove(times_path);
  FederationControl control(domain, run_id);
  const std::vector<std::string> spokes = spoke_names(participants);
  auto start = [&](const std::string& name, const std::string& role,
                   std::map<std::string, std::string> env) {
    FederationControl::Member& m = control.members[name];
    m.log_path = stem + "-" + name + ".log";
    m.process = std::make_unique<Process>(ProcessSpec{
        context.node_binary,
        {"--role", role, "--name", name, "--participants", std::to_string(participants), "--steps",
         std::to_string(steps), "--period-ns", std::to_string(kFederationPeriodNs), "--domain",
         std::to_string(domain), "--run-id", run_id},
        context.env(std::move(env)),
        m.log_path});
  };
  start(kHubName, "hub", {{StepTimes::kEnvironmentVariable, times_path}});
  for (const std::string& spoke : spokes) start(spoke, "spoke", {});

  control.await(
      [&](const std::string& name, const FederationControl::Member& m) -> std::string {
        if (m.state != ParticipantState::ready) return "state " + std::string(to_string(m.state));
        if (name != kHubName) return {};
        std::string whys;
        for (const std::string& spoke : spokes) {
          std::string why = control.unlinked(TopicTraits<VehicleState>::topic, kHubName, spoke);
          if (why.empty()) why = control.unlinked(TopicTraits<MotorState>::topic, spoke, kHubName);
          if (!why.empty()) whys += (whys.empty() ? "" : ", ") + why;
        }
        return whys;
      },
      kJoinTimeout, "admitting every member");
  control.command(RunCommand::start, -1);
  control.await(
      [](const std::string&, const FederationControl::Member& m) -> std::string {
        if (m.state == ParticipantState::finished) return {};
        return "state " + std::string(to_string(m.state)) + " after step " +
               std::to_string(m.last_step);
      },
      std::chrono::seconds(120) + milliseconds(steps * 20), "running");
  control.command(RunCommand::stop, (steps - 1) * kFederationPeriodNs);
  for (auto& [name, m] : control.members) {
    if (m.process->wait(std::chrono::seconds(30)) != 0)
      throw failure(name + " exited with code " + std::to_string(m.process->exit_code()),
                    m.log_path);
  }
  const StepFigures figures = step_figures(read_step_times(times_path), times_path);
  return {figures.steps, figures.steps_per_s, figures.step_us};
}

}  // namespace cosim::bench
