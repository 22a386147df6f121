#pragma once
// What every role's configuration has: who plays it and under which name.
#include <string>

namespace cosim {

/// How a role is played (scenario keys `implementation`, `replay`, `exec`).
enum class Implementation {
  builtin,   ///< this project's service
  replay,    ///< a recording (`replay: run.db`), for motor and terrain
  external,  ///< a participant started by someone else; the run waits for it to join
  exec,      ///< a command line (`exec: ...`) that the launcher starts and supervises
};

struct ParticipantConfig {
  explicit ParticipantConfig(std::string default_name) : name(std::move(default_name)) {}
  Implementation implementation = Implementation::builtin;
  std::string name;          ///< participant name, unique in the run
  std::string replay_path;   ///< Implementation::replay: the recording that stands in
  std::string exec_command;  ///< Implementation::exec: the command line, with {placeholders}
  std::string host;          ///< `host:`, a key of the scenario's `hosts:` ("": the launcher's)
};

}  // namespace cosim
