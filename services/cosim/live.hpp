#pragma once
// `cosim topics`, `cosim participants` and `cosim echo`: looking into a live DDS domain
// without taking part in any run. Each joins the domain as a participant of its own that
// writes nothing, and returns a process exit code: 0 when it ran (also when it saw
// nothing, or was interrupted), 1 when DDS failed, 2 for bad input (one line on stderr).
// A duration of 0 seconds means "until SIGINT/SIGTERM".
#include <string>
#include <vector>

#include "cosim/network.hpp"
#include "cosim/scenario.hpp"
#include "cosim/security.hpp"

namespace cosim {

/// The topics `echo_topic` knows: the step topics, then participant_status and run_control.
const std::vector<std::string>& echo_topics();

/// Watches discovery in `domain` for `seconds`, then prints a table: topic, type, writers
/// and readers (count and participant names), and the run (its DDS partition; "-": the
/// default partition), sorted by topic and run. Every command here joins with the transports
/// and discovery of `network` (a scenario's `network:` section), and under DDS-Security as
/// `security` when it is enabled; with a non-empty `run_id` each looks into that run only,
/// else into every run of the domain.
int list_topics(int domain, double seconds, const std::string& run_id = "",
                const NetworkConfig& network = {}, const JoinSecurity& security = {});

/// Reads participant_status in `domain` for `seconds` (its last state per participant
/// arrives on joining), then prints one line per participant, sorted by run and name:
/// run id, name, role, state, period, last step and sim time completed, what it waits for.
/// With a non-empty `run_id`, only that run's participants.
int list_participants(int domain, double seconds, const std::string& run_id,
                      const NetworkConfig& network = {}, const JoinSecurity& security = {});

/// Prints each sample of `topic` in `domain` as one JSON line as it arrives (step topics:
/// the recording's columns in IDL order), until `count` samples (0: no limit) or `seconds`
/// have passed. With `scenario`, the topics of its components of registered kinds too,
/// each value under its output's name. An unknown topic is one line naming the known ones
/// and exit code 2.
int echo_topic(const std::string& topic, int domain, const std::string& run_id, long long count,
               double seconds, const NetworkConfig& network = {},
               const Scenario* scenario = nullptr, const JoinSecurity& security = {});

}  // namespace cosim
