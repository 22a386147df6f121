// cosim: the command line: run scenarios; inspect, export and replay recordings (README.md).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "cosim/check.hpp"
#include "cosim/fit.hpp"
#include "cosim/host.hpp"
#include "cosim/inspect.hpp"
#include "cosim/launcher.hpp"
#include "cosim/live.hpp"
#include "cosim/logging.hpp"
#include "cosim/plot.hpp"
#include "cosim/recorder.hpp"
#include "cosim/report.hpp"
#include "cosim/security.hpp"
#include "cosim/service_main.hpp"
#include "cosim/sweep.hpp"
#include "cosim/version.hpp"

int main(int argc, char** argv) {
  using namespace cosim;
  prepare_sqlite_for_recording();  // in-process runs record
  CLI::App app{"cosim: distributed co-simulation over DDS"};
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "run scenarios and print their results");
  run_cmd->add_option("scenarios", run.scenario_paths, "scenario files (YAML)")->required();
  run_cmd->add_option("--out", run.out_dir, "output folder (run.db, summary.json)")->required();
  run_cmd
      ->add_option("--mode", run.mode,
                   "distributed: a process per participant; "
                   "in-process: the reference, in one process")
      ->check(CLI::IsMember({"distributed", "in-process"}));
  run_cmd->add_option("--domain", run.domain_id, "DDS domain id (default: from the pid)")
      ->check(CLI::Range(0, 232));
  run_cmd
      ->add_option("--realtime-factor", run.realtime_factor,
                   "pace against the wall clock: 1 = real time (default: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--log-level", run.log_level, kLogLevels);
  run_cmd
      ->add_option("--run-id", run.run_id,
                   "identifier of the run, for external participants, and the name of its DDS "
                   "partition (default: generated)")
      ->check([](const std::string& id) { return partition_name_problem(id); });
  run_cmd->add_flag("--default-partition", run.default_partition,
                    "the participants meet in DDS's default partition, as before runs had "
                    "partitions of their own (for participants written then; the run must have "
                    "its domain to itself)");
  run_cmd->add_option("--service-log-level", run.service_log_level,
                      std::string("log level of the participant processes: ") + kLogLevels);
  run_cmd->add_option("--secure", run.secure_dir,
                      "run every participant under DDS-Security with the identities in DIR "
                      "(deploy/security/make-pki.sh; default: the scenario's security.dir)");

  std::string info_db;
  SweepOptions sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "many runs of a scenario over a grid or random samples of its parameters");
  sweep_cmd->add_option("sweep", sweep.sweep_path, "sweep file (YAML; docs/sweeps.md)");
  sweep_cmd->add_option("--out", sweep.out_dir, "output folder (sweep.csv, runs/<index>/)")->required();
  sweep_cmd->add_option("--jobs", sweep.jobs, "runs at a time (default: the number of cores)")
      ->check(CLI::Range(1, 256));
  sweep_cmd->add_option("--mode", sweep.mode, "each run: distributed (default) or in-process")
      ->check(CLI::IsMember({"distributed", "in-process"}));
  sweep_cmd->add_option("--domain", sweep.domain,
                        "first DDS domain (distributed; runs at once take the next ones)")
      ->check(CLI::Range(0, 232));
  sweep_cmd->add_option("--log-level", run.log_level, kLogLevels)
      ->description("the sweep's log level (each run's log, runs/<index>/log.txt, holds warnings and errors)");
  sweep_cmd->add_flag("--resume", sweep.resume, "run only the runs missing or failed in --out");
  sweep_cmd->add_option("--shard", sweep.shard, "run only the K-th of N shares of the runs (K/N)");
  sweep_cmd->add_option("--collect", sweep.collect,
                        "merge the results of these sweep folders (shards) into --out")
      ->expected(1, -1);
  std::vector<std::string> check_paths;
  CLI::App* check_cmd = app.add_subcommand(
      "check", "load scenarios without running them: every check, and each system's ports and wiring");
  check_cmd->add_option("scenarios", check_paths, "scenario files (YAML)")->required();
  CLI::App* info_cmd = app.add_subcommand("info", "describe a recording (run.db)");
  info_cmd->add_option("recording", info_db, "run.db")->required();

  ExportOptions export_options;
  CLI::App* export_cmd =
      app.add_subcommand("export", "write one recorded topic as CSV or JSON lines");
  export_cmd->add_option("recording", export_options.db_path, "run.db")->required();
  export_cmd->add_option("--topic", export_options.topic, "topic (table) to export")->required();
  export_cmd->add_option("--format", export_options.format, "csv (default) or json (JSON lines)");
  export_cmd->add_option("--out", export_options.out_path, "file to write (default: stdout)");

  ReplayOptions replay_options;
  CLI::App* replay_cmd =
      app.add_subcommand("replay", "publish recorded topics into a live DDS domain");
  replay_cmd->add_option("recording", replay_options.db_path, "run.db")->required();
  replay_cmd->add_option("--topics", replay_options.topics, "topics to publish (default: all)")
      ->delimiter(',');
  replay_cmd->add_option("--domain", replay_options.domain_id, "DDS domain id")
      ->check(CLI::Range(0, 232));
  replay_cmd
      ->add_option("--realtime-factor", replay_options.realtime_factor,
                   "pace against the wall clock (default: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  replay_cmd
      ->add_option("--wait-for-readers", replay_options.wait_for_readers_s,
                   "seconds to wait for a reader of each topic")
      ->check(CLI::NonNegativeNumber);

  std::vector<std::string> plot_dbs;
  std::string plot_out_dir;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "draw the paper's Figures 2-8 from recordings, or a sweep's figures against its parameters (PNG, with gnuplot)");
  plot_cmd->add_option("recordings", plot_dbs, "recordings (run.db), or one sweep folder")->required();
  plot_cmd->add_option("--out", plot_out_dir,
                       "output folder (PNG, gnuplot scripts, data/); a sweep's default: its figures/");

  std::vector<std::string> report_dirs;
  std::string report_out_file;
  CLI::App* report_cmd = app.add_subcommand(
      "report", "one Markdown page: results against the paper, figures, how each run ran");
  report_cmd->add_option("runs", report_dirs, "run folders (each holds run.db, summary.json)")
      ->required();
  report_cmd->add_option("--out", report_out_file,
                         "the page (default: report.md in the folder common to the runs; "
                         "figures go to figures/ beside it)");

  int live_domain = 0;
  double live_seconds = 2.0;
  CLI::App* topics_cmd = app.add_subcommand(
      "topics", "list the topics of a live DDS domain with their writers and readers");
  topics_cmd->add_option("--domain", live_domain, "DDS domain id (default 0)")
      ->check(CLI::Range(0, 232));
  topics_cmd->add_option("--seconds", live_seconds, "how long to watch (default 2; 0: until ^C)")
      ->check(CLI::NonNegativeNumber);

  std::string live_run_id;
  topics_cmd->add_option("--run-id", live_run_id, "only this run's topics (its DDS partition)");
  CLI::App* participants_cmd = app.add_subcommand(
      "participants", "list the participants of the runs in a live DDS domain and their state");
  participants_cmd->add_option("--domain", live_domain, "DDS domain id (default 0)")
      ->check(CLI::Range(0, 232));
  participants_cmd
      ->add_option("--seconds", live_seconds, "how long to watch (default 2; 0: until ^C)")
      ->check(CLI::NonNegativeNumber);
  participants_cmd->add_option("--run-id", live_run_id, "only this run's participants");

  std::string echo_topic_name;
  long long echo_count = 0;
  double echo_seconds = 0.0;
  CLI::App* echo_cmd =
      app.add_subcommand("echo", "print the samples of a live topic as JSON lines");
  echo_cmd->add_option("topic", echo_topic_name, "a step topic, participant_status or run_control")
      ->required();
  echo_cmd->add_option("--domain", live_domain, "DDS domain id (default 0)")
      ->check(CLI::Range(0, 232));
  std::string echo_scenario;
  echo_cmd->add_option("--scenario", echo_scenario,
                       "the run's scenario: its components' topics (NAME_state) by port name");
  echo_cmd->add_option("--run-id", live_run_id,
                       "only this run's samples (default: every run on the domain)");
  echo_cmd->add_option("--count", echo_count, "stop after this many samples (default 0: no limit)")
      ->check(CLI::NonNegativeNumber);
  echo_cmd->add_option("--seconds", echo_seconds, "stop after this long (default 0: until ^C)")
      ->check(CLI::NonNegativeNumber);

  FitOptions fit_options;
  CLI::App* fit_cmd = app.add_subcommand(
      "fit", "fit scenario parameters to a measured trace (Levenberg-Marquardt)");
  fit_cmd->add_option("scenario", fit_options.scenario_path, "scenario file (YAML)")->required();
  fit_cmd
      ->add_option("--data", fit_options.data_path,
                   "measured trace: CSV with time_s and TABLE.COLUMN columns")
      ->required();
  fit_cmd
      ->add_option("--fit", fit_options.parameters,
                   "parameters to fit: PATH[=START][[LO:HI]], comma-separated or repeated "
                   "(e.g. vehicle.mass_kg=1.0[0.5:2])")
      ->required();
  fit_cmd->add_option("--out", fit_options.out_dir, "folder for fit.json, fitted.yaml, fit.png")
      ->required();
  fit_cmd->add_option("--jobs", fit_options.jobs, "runs at a time (default: the number of cores)")
      ->check(CLI::Range(1, 256));
  fit_cmd->add_option("--max-iterations", fit_options.max_iterations, "iteration limit (100)")
      ->check(CLI::Range(1, 100000));
  fit_cmd->add_option("--vehicle", fit_options.vehicle,
                      "the vehicle the trace measured (default: the first)");

  std::string permissions_scenario;
  CLI::App* permissions_cmd = app.add_subcommand(
      "permissions",
      "list what each participant of a scenario publishes and subscribes (for make-pki.sh)");
  permissions_cmd->add_option("scenario", permissions_scenario, "scenario file (YAML)")->required();

  // Joining a secure domain from the command line: an identity of the security folder.
  SecurityConfig live_security;
  std::string live_identity = "cosim-cli";
  for (CLI::App* cmd : {topics_cmd, participants_cmd, echo_cmd}) {
    cmd->add_option("--secure", live_security.dir,
                    "join under DDS-Security with an identity of DIR (make-pki.sh)");
    cmd->add_option("--identity", live_identity, "the identity in DIR (default cosim-cli)");
  }
  SecurityConfig replay_security;
  std::string replay_identity = "cosim-replay";
  replay_cmd->add_option("--secure", replay_security.dir,
                         "join under DDS-Security with an identity of DIR (make-pki.sh)");
  replay_cmd->add_option("--identity", replay_identity,
                         "the identity in DIR (default cosim-replay)");
  // The live commands join a domain as the scenario's participants do (`network:`).
  std::string network_scenario;
  for (CLI::App* live : {replay_cmd, topics_cmd, participants_cmd, echo_cmd}) {
    live->add_option("--network-of", network_scenario,
                     "scenario whose network: section (transports, discovery) to join with");
  }

  // A first word that is no command is named as such, with the commands there are (CLI11
  // would only say that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string commands;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      commands += (commands.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "cosim: unknown command `" << argv[1] << "` (commands: " << commands << ")\n";
      return kExitUsage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return run_reporting_errors([&] {
    // Each command logs under its own name ([cosim/replay] ...); `run` is the launcher.
    std::string command = "launcher";
    for (const CLI::App* sub : app.get_subcommands())
      if (sub->get_name() != "run") command = sub->get_name();
    setup_logging("cosim", command, run.log_level);
    install_interrupt_handlers();
    const NetworkConfig network =
        network_scenario.empty() ? NetworkConfig{} : load_scenario(network_scenario).network;
    replay_options.network = network;
    if (*info_cmd) return print_recording_info(info_db);
    if (*check_cmd) return check_scenarios(check_paths);
    if (*sweep_cmd) return run_sweep(sweep);
    if (*permissions_cmd) {
      // One line per participant: NAME ROLE PUBLISHED SUBSCRIBED (comma-separated, "-"
      // for none), tab-separated; deploy/security/make-pki.sh --scenario reads it.
      const auto list = [](const std::vector<std::string>& topics) {
        std::string text;
        for (const std::string& t : topics) text += (text.empty() ? "" : ",") + t;
        return text.empty() ? std::string("-") : text;
      };
      for (const ParticipantAccess& a : scenario_access(load_scenario(permissions_scenario)))
        std::cout << a.name << '\t' << a.role << '\t' << list(a.topics.publish) << '\t'
                  << list(a.topics.subscribe) << '\n';
      return static_cast<int>(kExitOk);
    }
    if (*export_cmd) return export_topic(export_options);
    if (*fit_cmd) {
      // One line per run would drown the result: the runs log warnings only.
      if (run.log_level == "info") spdlog::set_level(spdlog::level::warn);
      return fit_scenario(fit_options);
    }
    // Checked first, so a bad identity is one line (exit 2) before any participant exists.
    // The identity each live command joins with (explicitly, by its participants).
    const auto secure = [](const SecurityConfig& security, const std::string& identity,
                           int domain) {
      if (security.enabled()) validate_identity(security, identity, "", domain);
      return JoinSecurity{security, identity};
    };
    if (*replay_cmd) {
      replay_options.security = secure(replay_security, replay_identity, replay_options.domain_id);
      return replay_to_domain(replay_options);
    }
    if (*plot_cmd) {
      // A sweep's folder: its figures against its parameters.
      if (plot_dbs.size() == 1 && std::filesystem::exists(std::filesystem::path(plot_dbs[0]) / "sweep.csv"))
        return plot_sweep(plot_dbs[0], plot_out_dir);
      if (plot_out_dir.empty()) throw std::invalid_argument("cosim plot: --out DIR is required for recordings");
      return plot_recordings(plot_dbs, plot_out_dir);
    }
    if (*report_cmd) return write_report(report_dirs, report_out_file);
    const JoinSecurity live_join = secure(live_security, live_identity, live_domain);
    if (*topics_cmd) return list_topics(live_domain, live_seconds, live_run_id, network, live_join);
    if (*participants_cmd)
      return list_participants(live_domain, live_seconds, live_run_id, network, live_join);
    if (*echo_cmd) {
      const Scenario scenario = echo_scenario.empty() ? Scenario{} : load_scenario(echo_scenario);
      return echo_topic(echo_topic_name, live_domain, live_run_id, echo_count, echo_seconds,
                        network, echo_scenario.empty() ? nullptr : &scenario, live_join);
    }
    return *run_cmd ? run_scenarios(run) : kExitOk;
  });
}
