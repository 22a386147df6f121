#pragma once
// The common `main` of every service: command line, scenario, logging, interrupts, and
// one-line errors with the exit codes of host.hpp.
#include <functional>
#include <string>

#include "cosim/host.hpp"
#include "cosim/logging.hpp"
#include "cosim/scenario.hpp"

namespace cosim {

struct ServiceArgs {
  std::string scenario_path;
  HostOptions host;
  std::string log_level = "info";
  std::string db_path;     ///< logger only
  std::string secure_dir;  ///< `--secure DIR`: DDS-Security, overriding the scenario's
  std::string component;   ///< `--component NAME`: which component (cosim-component, cosim-fmu, cosim-motor)
};

using ServiceBody = std::function<int(const Scenario&, const ServiceArgs&)>;

/// Parses `--scenario FILE --domain N --run-id ID [--log-level L] [--realtime-factor F]
/// [--secure DIR]` (and `--db FILE` when `wants_db`, `--component NAME` when
/// `plays_component`), loads the scenario, sets up logging as
/// `role` named by `name_of(scenario)`, checks the participant's DDS-Security identity
/// (that name) and makes the process's participants use it when `--secure` or the
/// scenario's `security.dir` asks for it, and runs `body`. Returns the process exit code.
int run_service(int argc, char** argv, const std::string& role,
                const std::function<std::string(const Scenario&, const ServiceArgs&)>& name_of,
                const ServiceBody& body, bool wants_db = false,
                bool plays_component = false);

/// The main of a program that plays one component through its kind's model
/// (cosim-component, cosim-fmu), the one `--component NAME` names: `program` is
/// "component" (any kind with a model) or a kind's ComponentKind::program.
int run_component_service(int argc, char** argv, const std::string& program);

/// Runs `body`; a bad scenario or argument becomes one line on stderr and exit code 2,
/// any other error one log line and exit code 1.
int run_reporting_errors(const std::function<int()>& body);

}  // namespace cosim
