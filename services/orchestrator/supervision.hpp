#pragma once
// The orchestrator's judgement, apart from its DDS endpoints: who the run expects, what a
// participant's status report tells of it, whether every admitted pair of endpoints has
// matched, and, when the run stops moving, who waits for what and who has not delivered
// it. Plain C++ over the scenario and the reports; services/orchestrator/main.cpp feeds
// it from participant_status and acts on its answers.
#include <chrono>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"
#include "cosim/topology.hpp"

namespace cosim {

using SupervisionClock = std::chrono::steady_clock;

/// What the orchestrator knows of one participant the run expects.
struct Expected {
  Expected() = default;
  Expected(std::string role_name, bool stepped, std::string host_name)
      : role(std::move(role_name)), steps(stepped), host(std::move(host_name)) {}
  std::string role;
  bool steps = true;  ///< a stepped participant (not the logger)
  std::string host;   ///< the scenario's `host:` for it ("" when not given)
  ParticipantState state = ParticipantState::joining;
  bool seen = false;
  SimTimeNs last_time_ns = -1;
  std::string message;
  std::string guid_prefix;  ///< of the participant admitted under this name
  Step last_step = -1;
  Wait waiting;
  std::map<std::string, std::set<std::string>> matched;  ///< topic -> matched prefixes
  SupervisionClock::time_point last_report{};
  SupervisionClock::time_point last_progress{};
  SupervisionClock::time_point absent_since{};  ///< when its status writer was last seen to vanish
  bool absent = false;
};

/// Every expected participant by name.
using Roster = std::map<std::string, Expected>;

/// The participants of `scenario`: each component's (its role: the component's kind) and
/// the logger when it records.
Roster expected_participants(const Scenario& scenario);

/// One participant_status sample, as its fields and its writer's participant.
struct StatusReport {
  std::string run_id;
  std::string name;
  std::string role;
  ParticipantState state = ParticipantState::joining;
  Step last_step = -1;
  SimTimeNs last_time_ns = -1;
  Wait waiting;
  std::string matched;  ///< ParticipantStatus.matched ("" when it does not report it)
  std::string message;
  std::string origin;  ///< the writer's participant GUID prefix
};

enum class StatusVerdict {
  taken,      ///< recorded for its participant
  other_run,  ///< of another run in this domain: ignored
  stranger,   ///< a name or role the run does not expect: ignored
  refused,    ///< the name is held by another participant (the first to claim it)
  /// Its first report already has steps done: a participant of an earlier run with the
  /// same run id (left over from a killed run), which may not claim the name.
  stale,
};

/// Records `report` (received at `now`) into `roster` for the run `run_id`. The first
/// participant to report under a name holds it; progress is when its last step changes.
StatusVerdict apply_status(Roster& roster, const std::string& run_id, const StatusReport& report,
                           SupervisionClock::time_point now);

/// The first writer/reader pair of `links` that the admitted participants have not both
/// matched ("" when all are). A participant that does not report `matched` (another
/// implementation) is trusted on its side.
std::string unmatched_pair(const std::vector<TopicLink>& links, const Roster& roster);

/// "" while the run moves; once no stepped participant has completed a step for the
/// scenario's step timeout (plus a step's wall time when paced by `realtime_factor`), who
/// waits for what and who has not delivered it, as one line.
std::string diagnose_hang(const Scenario& scenario, const Roster& roster, double realtime_factor,
                          SupervisionClock::time_point now);

/// "1.5 s".
std::string fixed_seconds(double s);

}  // namespace cosim
