#pragma once
// Configuration of the logger service (scenario key `logger:`).
#include <string>
#include <vector>

#include "cosim/sim_time.hpp"

namespace cosim {

struct LoggerConfig {
  std::string implementation = "builtin";
  std::string name = "logger";
  bool enabled = true;
  /// The logger commits a transaction whenever its pending rows span this much sim time.
  SimTimeNs commit_interval_ns = kNanosPerSecond;
};

}  // namespace cosim
