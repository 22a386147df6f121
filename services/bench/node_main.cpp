// cosim-bench-node: a participant of the benchmark (started by cosim-bench, not by users).
//   --role hub|spoke   one member of the benchmark federation (federation_participants.hpp),
//                      hosted by the project's ParticipantHost like every service;
//   --role echo        the far end of the raw Fast DDS round trip: every sample read on
//                      bench_ping is written back on bench_pong (or --pong-topic), until
//                      SIGTERM.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <mutex>

#include "bench/federation_participants.hpp"
#include "cosim/dds.hpp"
#include "cosim/host.hpp"
#include "cosim/logging.hpp"
#include "cosim/service_main.hpp"
#include "cosim/step_times.hpp"

namespace cosim::bench {
namespace {

struct NodeArgs {
  std::string role;
  std::string name;
  int participants = 2;
  Step steps = 1000;
  SimTimeNs period_ns = 1'000'000;
  HostOptions host;
  std::string log_level = "warn";
  bool listener = false;
  std::string pong_topic = "bench_pong";
};

/// The federation as a system structure, so that the host's topology is the run's: the
/// hub's vehicle_state read by every spoke, each spoke's motor_state read by the hub. Each
/// writer then waits for its readers before it reports READY, as in any run.
SystemStructure federation_structure(const NodeArgs& args) {
  SystemStructure system;
  ComponentDecl hub;
  hub.name = hub.participant = kHubName;
  hub.kind = "bench_hub";
  hub.period_ns = args.period_ns;
  hub.interface.inputs = {input_port("reply", "1", "a spoke's answer")};
  hub.interface.inputs.front().many = true;
  hub.interface.outputs = {{"state", "1", SignalType::real, {}, "the hub's step"}};
  hub.interface.topics = {{TopicTraits<VehicleState>::topic, {"state"}, "cosim::VehicleState"}};
  system.components.push_back(hub);
  for (const std::string& spoke : spoke_names(args.participants)) {
    ComponentDecl c;
    c.name = c.participant = spoke;
    c.kind = "bench_spoke";
    c.period_ns = args.period_ns;
    c.interface.inputs = {input_port("state", "1", "the hub's step")};
    c.interface.outputs = {{"reply", "1", SignalType::real, {"state"}, "the answer"}};
    c.interface.topics = {{TopicTraits<MotorState>::topic, {"reply"}, "cosim::MotorState"}};
    system.components.push_back(c);
    Connection to_spoke, to_hub;
    parse_port_ref(std::string(kHubName) + ".state", to_spoke.from);
    parse_port_ref(spoke + ".state", to_spoke.to);
    parse_port_ref(spoke + ".reply", to_hub.from);
    parse_port_ref(std::string(kHubName) + ".reply", to_hub.to);
    system.connections.push_back(to_spoke);
    system.connections.push_back(to_hub);
  }
  return system;
}

/// What the host needs to know of the run: its end, its timeouts, no logger, the topology.
Scenario federation_scenario(const NodeArgs& args) {
  Scenario s;
  s.structure = federation_structure(args);
  s.name = "bench-federation";
  s.file = "(cosim-bench-node)";
  s.logger.enabled = false;
  s.end.max_time_ns = (args.steps - 1) * args.period_ns;
  s.end.stop_when_at_rest = false;
  s.join_timeout_ns = 60 * kNanosPerSecond;
  s.step_timeout_ns = 30 * kNanosPerSecond;
  // Up to 40 processes on two cores: with the default 0.6 s lease, and still with 3 s once
  // stepping got faster, some participant missed its lease under that load, and Fast DDS
  // 2.9 then aborted on an assertion in its lease check (PDP::check_remote_participant_
  // liveliness, in 2 of 2 runs of 32 processes at 3 s; none in 3 at 10 s).
  s.network.lease_ns = 10 * kNanosPerSecond;
  return s;
}

int run_member(const NodeArgs& args) {
  const Scenario scenario = federation_scenario(args);
  const bool hub = args.role == "hub";
  const std::string name = hub ? kHubName : args.name;
  setup_logging(args.role, name, args.log_level);
  ParticipantHost host(scenario, args.host, args.role, name);
  if (hub) {
    HubParticipant participant(args.period_ns, spoke_names(args.participants),
                               host.output<VehicleState>());
    host.input(participant.replies);
    StepTimes timed(participant, args.steps - 1);  // COSIM_STEP_TIMES, set by cosim-bench
    return host.run(timed.participant());
  }
  SpokeParticipant participant(name, args.period_ns, host.output<MotorState>());
  host.input(participant.hub_state);
  return host.run(participant);
}

int run_echo(const NodeArgs& args) {
  setup_logging("echo", "echo", args.log_level);
  DdsParticipant dds(args.host.domain_id, "bench-echo");
  auto ping = dds.reader<VehicleKinematics>(QosKind::step_data, "bench_ping");
  DeferringWriter<VehicleKinematics> pong(
      dds.writer<VehicleKinematics>(QosKind::step_data, args.pong_topic));
  WaitSet waitset;
  Coalescer echo([&] {
    ping->take_all([&](const VehicleKinematics& sample, const SampleOrigin&) { pong.write(sample); });
    if (args.listener && pong.pending() > 0) waitset.wake();  // this thread must not wait
  });
  if (args.listener) {
    ping->on_data_available([&] { echo.request(); });  // answers on the receive thread
  } else {
    waitset.attach(*ping);
  }
  while (!interrupt_requested()) {
    // A request made while this thread held the work is served at once, not after a wait.
    if (!echo.requested()) waitset.wait(std::chrono::milliseconds(100));
    std::lock_guard<std::mutex> lock(echo.mutex());
    echo.run_locked();
    pong.flush();
  }
  ping->on_data_available(nullptr);
  pong.base().wait_for_acknowledgments(std::chrono::milliseconds(500));
  return kExitOk;
}

}  // namespace
}  // namespace cosim::bench

int main(int argc, char** argv) {
  using namespace cosim;
  using namespace cosim::bench;
  CLI::App app{"cosim-bench-node: a participant of cosim-bench (started by it)"};
  NodeArgs args;
  app.add_option("--role", args.role, "hub, spoke or echo")
      ->required()
      ->check(CLI::IsMember({"hub", "spoke", "echo"}));
  app.add_option("--name", args.name, "spoke name");
  app.add_option("--participants", args.participants, "federation size, hub included")
      ->check(CLI::Range(2, 200));
  app.add_option("--steps", args.steps, "steps of the run")->check(CLI::Range(2, 100'000'000));
  app.add_option("--period-ns", args.period_ns, "step period")->check(CLI::PositiveNumber);
  app.add_option("--domain", args.host.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", args.host.run_id, "identifier of the run");
  app.add_option("--log-level", args.log_level, kLogLevels);
  app.add_flag("--listener", args.listener, "echo: answer on the receive thread (no wait set)");
  app.add_option("--pong-topic", args.pong_topic, "echo: the topic it answers on");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return run_reporting_errors([&] {
    install_interrupt_handlers();
    return args.role == "echo" ? run_echo(args) : run_member(args);
  });
}
