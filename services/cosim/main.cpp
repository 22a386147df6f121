// cosim: the command line. `cosim run` runs scenarios (docs in README.md).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "cosim/host.hpp"
#include "cosim/launcher.hpp"
#include "cosim/logging.hpp"
#include "cosim/service_main.hpp"
#include "cosim/version.hpp"

int main(int argc, char** argv) {
  using namespace cosim;
  CLI::App app{"cosim: distributed co-simulation over DDS"};
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "run scenarios and print their results");
  run_cmd->add_option("scenarios", run.scenario_paths, "scenario files (YAML)")->required();
  run_cmd->add_option("--out", run.out_dir, "output folder (run.db, summary.json)")->required();
  run_cmd->add_option("--mode", run.mode, "distributed: a process per participant; "
                                          "in-process: the reference, in one process")
      ->check(CLI::IsMember({"distributed", "in-process"}));
  run_cmd->add_option("--domain", run.domain_id, "DDS domain id (default: from the pid)")
      ->check(CLI::Range(0, 232));
  run_cmd->add_option("--realtime-factor", run.realtime_factor,
                      "pace against the wall clock: 1 = real time (default: as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--log-level", run.log_level, kLogLevels);
  run_cmd->add_option("--service-log-level", run.service_log_level,
                      std::string("log level of the participant processes: ") + kLogLevels);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return run_reporting_errors([&] {
    setup_logging("cosim", "launcher", run.log_level);
    install_interrupt_handlers();
    return *run_cmd ? run_scenarios(run) : kExitOk;
  });
}
