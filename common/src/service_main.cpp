#include "cosim/service_main.hpp"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "cosim/component_participant.hpp"
#include "cosim/components.hpp"
#include "cosim/dds.hpp"
#include "cosim/step_times.hpp"

namespace cosim {

int run_service(int argc, char** argv, const std::string& role,
                const std::function<std::string(const Scenario&, const ServiceArgs&)>& name_of,
                const ServiceBody& body, bool wants_db, bool plays_component) {
  CLI::App app{"cosim " + role + " service (normally started by `cosim run`)"};
  ServiceArgs args;
  app.add_option("--scenario", args.scenario_path, "scenario file")->required();
  app.add_option("--domain", args.host.domain_id, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--run-id", args.host.run_id,
                 "identifier of the run (and the name of its DDS partition)")
      ->required()
      ->check([](const std::string& id) { return partition_name_problem(id); });
  app.add_flag("--default-partition", args.host.default_partition,
               "meet the run in DDS's default partition, not in the run id's (a run started "
               "with `cosim run --default-partition`)");
  app.add_option("--log-level", args.log_level, kLogLevels);
  app.add_option("--realtime-factor", args.host.realtime_factor,
                 "pace against the wall clock (0: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--secure", args.secure_dir,
                 "DDS-Security folder (deploy/security/make-pki.sh; default: the scenario's "
                 "security.dir)");
  if (wants_db) app.add_option("--db", args.db_path, "recording to write")->required();
  if (plays_component)
    app.add_option("--component", args.component, "the component of the scenario to play")
        ->required();
  if (role == "motor")
    app.add_option("--component", args.component,
                   "which motor of the scenario to play (default: the first)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return run_reporting_errors([&] {
    const Scenario scenario = load_scenario(args.scenario_path);
    const std::string name = name_of(scenario, args);
    setup_logging(role, name, args.log_level);
    const SecurityConfig security =
        args.secure_dir.empty() ? scenario.security : SecurityConfig{args.secure_dir};
    if (security.enabled()) {
      // What this participant publishes and reads, from the scenario's structure.
      const std::vector<ParticipantAccess> access = scenario_access(scenario);
      if (const ParticipantAccess* own = find_access(access, name)) {
        validate_identity(security, name, *own, args.host.domain_id);
      } else {
        validate_identity(security, name, role, args.host.domain_id, scenario.network.samples);
      }
    }
    install_interrupt_handlers();
    ServiceArgs joined = args;
    joined.host.security = security;  // each participant of this service joins with it
    return body(scenario, joined);
  });
}

namespace {

/// The component `--component` names, played through a model by `program` ("component":
/// any kind with a model; else the kinds whose ComponentKind::program it is).
const ComponentConfig& played_component(const Scenario& s, const ServiceArgs& args,
                                        const std::string& program) {
  auto plays = [&](const ComponentConfig& c) {
    if (!c.setup->make_model) return false;  // the paper's kinds have programs of their own
    return program == "component" || kind_registry().find(c.kind)->program == program;
  };
  for (const ComponentConfig& c : s.components)
    if (plays(c) && c.name == args.component) return c;
  std::string names;
  for (const ComponentConfig& c : s.components)
    if (plays(c)) names += (names.empty() ? "" : ", ") + c.name;
  throw ScenarioError(s.file, "components",
                      "no component `" + args.component + "` that cosim-" + program +
                          " plays (components: " + (names.empty() ? "none" : names) + ")");
}

}  // namespace

int run_component_service(int argc, char** argv, const std::string& program) {
  return run_service(
      argc, argv, program,
      [program](const Scenario& s, const ServiceArgs& args) {
        return played_component(s, args, program).name;
      },
      [program](const Scenario& s, const ServiceArgs& args) {
        const ComponentConfig& component = played_component(s, args, program);
        ParticipantHost host(s, args.host, component.kind, component.name);
        std::vector<Sink<SignalSample>*> sinks;
        for (const TopicSpec& topic : s.structure.topics_of(*s.structure.find(component.name)))
          sinks.push_back(&host.signal_output(topic.name));
        ComponentParticipant participant(s, component, sinks);
        ParticipantHost::Inputs inputs(host);
        participant.attach_inputs(inputs);
        // Opt-in per-step wall-clock record for the benchmark (COSIM_STEP_TIMES=FILE) in a
        // run without the paper's vehicle (whose process records it otherwise): of the
        // component named vehicle, else of the first.
        const bool timed_here =
            s.first_of_kind("vehicle") == nullptr &&
            (s.component("vehicle") ? s.component("vehicle") == &component
                                    : &s.components.front() == &component);
        StepTimes timed(participant,
                        last_step_for(s.end.max_time_ns, component.period_ns), timed_here ? nullptr : "");
        return host.run(timed.participant());
      },
      false, true);
}

int run_reporting_errors(const std::function<int()>& body) {
  try {
    return body();
  } catch (const ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kExitFailed;
  }
}

}  // namespace cosim
