#pragma once
// Configuration of the logger service (scenario key `logger:`), the recorder of every topic.
#include <string>
#include <vector>

#include "cosim/participant_config.hpp"
#include "cosim/sim_time.hpp"

namespace cosim {

struct LoggerConfig : ParticipantConfig {
  LoggerConfig() : ParticipantConfig("logger") {}
  bool enabled = true;
  /// The logger commits a transaction whenever its pending rows span this much sim time.
  SimTimeNs commit_interval_ns = kNanosPerSecond;
};

}  // namespace cosim
