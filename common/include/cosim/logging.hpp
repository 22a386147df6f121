#pragma once
// One logging setup for every process: stderr, one format, the role and name in each line.
#include <string>

namespace cosim {

/// Levels accepted by --log-level.
inline constexpr const char* kLogLevels = "trace|debug|info|warn|error|off";

/// Installs the default spdlog logger: "[time] [level] [role/name] message".
/// Throws std::invalid_argument for an unknown level.
void setup_logging(const std::string& role, const std::string& name, const std::string& level);

}  // namespace cosim
