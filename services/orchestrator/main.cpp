// cosim-orchestrator: admits the run's participants, starts the run when every one is
// ready, decides its final instant, and ends it once the logger has committed it.
// It is not in any step's path: participants advance on their inputs alone.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "cosim/host.hpp"
#include "cosim/recorder.hpp"
#include "cosim/service_main.hpp"
#include "orchestrator/supervision.hpp"

namespace cosim {
namespace {

using Clock = SupervisionClock;

/// How long an admitted participant's status writer must stay unmatched before the
/// participant counts as lost: long enough for a last status (`failed`, with its reason)
/// sent before leaving to be taken first.
constexpr auto kLossConfirmation = std::chrono::milliseconds(100);

class Orchestrator {
 public:
  Orchestrator(const Scenario& scenario, const ServiceArgs& args)
      : scenario_(scenario),
        args_(args),
        dds_(args.host.domain_id, "orchestrator", scenario.network,
             JoinSecurity{args.host.security, "orchestrator"},
             run_partitions(args.host.run_id, args.host.default_partition)) {
    control_ = dds_.writer<RunControl>(QosKind::status, kRunControlTopic);
    status_ = dds_.reader<ParticipantStatus>(QosKind::status, kParticipantStatusTopic);
    waitset_.attach(*status_);
    expected_ = expected_participants(scenario);
    // Someone else's program that never joins may have been written before runs had
    // partitions: a participant in the default partition, to be named if it announces
    // itself for this run there (not under DDS-Security, whose permissions it would need).
    const bool others_play = std::any_of(scenario.components.begin(), scenario.components.end(),
                                         [](const ComponentConfig& c) {
                                           return c.implementation == Implementation::external ||
                                                  c.implementation == Implementation::exec;
                                         });
    if (others_play && !args.host.default_partition && !args.host.security.enabled()) {
      outside_dds_ = std::make_unique<DdsParticipant>(
          args.host.domain_id, "orchestrator/default-partition", scenario.network);
      outside_status_ =
          outside_dds_->reader<ParticipantStatus>(QosKind::status, kParticipantStatusTopic);
    }
  }

  int run() {
    if (!admit())
      return interrupt_requested() ? abort("interrupted", kExitInterrupted) : kExitTimeout;
    std::string admitted;
    for (const auto& entry : expected_)
      admitted += (admitted.empty() ? "" : ",") + entry.second.guid_prefix;
    command(RunCommand::start, -1, "", admitted);
    spdlog::info("all {} participants ready; run started", expected_.size());
    const SimTimeNs final_time_ns = await_end();
    if (final_time_ns < 0) return exit_code_;
    command(RunCommand::stop, final_time_ns, "");
    spdlog::info("run ends at t = {} s", to_seconds(final_time_ns));
    if (!await_committed()) return exit_code_;
    control_->wait_for_acknowledgments(std::chrono::seconds(5));
    return kExitOk;
  }

 private:
  void poll() {
    status_->take_all([&](const ParticipantStatus& s, const SampleOrigin& origin) {
      const StatusReport report{s.run_id().c_str(),
                                s.name().c_str(),
                                s.role().c_str(),
                                static_cast<ParticipantState>(s.state()),
                                s.last_step(),
                                s.last_sim_time_ns(),
                                Wait{s.waiting_topic().c_str(), s.waiting_step()},
                                s.matched().c_str(),
                                s.message().c_str(),
                                origin.participant()};
      switch (apply_status(expected_, args_.host.run_id, report, Clock::now())) {
        case StatusVerdict::taken:
        case StatusVerdict::other_run:
          return;
        case StatusVerdict::stranger:
          if (strangers_.insert(report.origin).second)
            spdlog::warn("participant '{}' (role {}) is not part of this run; ignored", report.name,
                         report.role);
          return;
        case StatusVerdict::stale:
          if (strangers_.insert(report.origin).second)
            spdlog::warn(
                "participant {} (role {}) from {} refused: it reports step {} before the run has "
                "started, so it belongs to an earlier run with run id {}",
                report.name, report.role, report.origin, report.last_step, args_.host.run_id);
          return;
        case StatusVerdict::refused:
          if (strangers_.insert(report.origin).second)
            spdlog::warn(
                "participant {} (role {}) from {} refused: that role is already taken by {}",
                report.name, report.role, report.origin, expected_.at(report.name).guid_prefix);
          return;
      }
    });
  }

  /// Why `name` may have never joined: it announced itself for this run in DDS's default
  /// partition (a participant written before runs had partitions); else "".
  std::string outside_partition_hint(const std::string& name) {
    if (!outside_status_) return {};
    bool there = false;
    outside_status_->take_all([&](const ParticipantStatus& s, const SampleOrigin&) {
      there = there || (s.run_id() == args_.host.run_id && s.name() == name);
    });
    if (!there) return {};
    return " (a participant " + name +
           " announced itself for this run in DDS's default partition: it must join the "
           "run's partition \"" +
           args_.host.run_id +
           "\", docs/participants.md section 3, or the run be started with "
           "--default-partition)";
  }

  /// The first expected participant for which `pred` is false, or nullptr.
  template <class Pred>
  const std::pair<const std::string, Expected>* first_not(Pred pred) const {
    for (const auto& entry : expected_) {
      if (!pred(entry.second)) return &entry;
    }
    return nullptr;
  }

  const std::pair<const std::string, Expected>* failed() const {
    return first_not([](const Expected& e) { return e.state != ParticipantState::failed; });
  }

  int abort(const std::string& reason, int code) {
    // The instant every stepped participant has reported complete: their samples up to it
    // were written, and the logger waits for them before it closes the recording.
    poll();
    SimTimeNs completed_ns = std::numeric_limits<SimTimeNs>::max();
    for (const auto& [name, e] : expected_)
      if (e.steps) completed_ns = std::min(completed_ns, e.last_time_ns);
    if (completed_ns == std::numeric_limits<SimTimeNs>::max()) completed_ns = -1;
    command(RunCommand::abort, completed_ns, reason);
    // Short: when aborting, some readers may be gone and never acknowledge.
    control_->wait_for_acknowledgments(std::chrono::milliseconds(300));
    exit_code_ = code;
    return code;
  }

  /// Names each participant (other than `failed_one`) still running that discovery saw
  /// say goodbye: a participant copying its GUID prefix that left makes every peer drop
  /// it, and what follows (lost samples, old ones sent again) fails the run elsewhere.
  /// Logged in full; the ABORT's reason (256 characters) gets the first name.
  std::string impostor_note(const std::string& failed_one) const {
    std::string note;
    for (const auto& [name, e] : expected_) {
      if (name == failed_one || e.guid_prefix.empty() || dds_.goodbyes(e.guid_prefix) == 0) continue;
      if (e.state == ParticipantState::failed || e.state == ParticipantState::exited) continue;
      spdlog::error("discovery saw participant {} ({}) leave while it was running: another "
                    "participant with its GUID prefix left the domain, and every peer dropped it",
                    name, e.guid_prefix);
      if (note.empty()) note = " (after " + name + "'s GUID prefix left the domain)";
    }
    return note;
  }

  /// A participant's reported failure comes before an interrupt: the launcher stops the
  /// run because that participant ended, and the ending should name why.
  bool check_failures() {
    if (const auto* f = failed()) {
      spdlog::error("participant {} ({}) failed: {}", f->first, f->second.role, f->second.message);
      const std::string note = impostor_note(f->first);
      abort(f->first + " failed" + note + ": " + f->second.message, kExitFailed);
      return true;
    }
    if (interrupt_requested()) {
      abort("interrupted", kExitInterrupted);
      return true;
    }
    return false;
  }

  /// Ends the run when an admitted participant has left the domain without finishing: its
  /// DDS participant was dropped by everyone when its lease ran out (killed, frozen, cut
  /// off from the network), or it left. This is what names a dead external participant,
  /// which no launcher supervises.
  bool check_lost(bool logger_only) {
    const std::map<std::string, int> present = status_->matched_participants();
    const auto now = Clock::now();
    for (auto& [name, e] : expected_) {
      if (logger_only && e.steps) continue;
      if (present.count(e.guid_prefix) > 0) {
        e.absent = false;
        continue;
      }
      if (!e.absent) {
        e.absent = true;
        e.absent_since = now;
        continue;
      }
      if (now - e.absent_since < kLossConfirmation) continue;
      // A participant that said goodbye without a final state: its DDS participant was
      // deleted (our hosts report `failed` or `exited` first), or another participant that
      // copied its GUID prefix left, which makes every peer drop the real one too.
      const std::string reason =
          "participant " + name + " (role " + e.role + ") was lost " +
          (e.last_step >= 0 ? "after step " + std::to_string(e.last_step)
                            : std::string("before it reported a step")) +
          ": " +
          (dds_.goodbyes(e.guid_prefix) > 0
               ? "its DDS participant " + e.guid_prefix +
                     " said goodbye without reporting an end (its process ended, or another "
                     "participant with its GUID prefix left the domain)"
               : "no sign of life for " + fixed_seconds(to_seconds(dds_.network().lease_ns)) +
                     " (its process ended, froze, or lost the network)");
      spdlog::error("{}", reason);
      abort(reason, kExitFailed);
      return true;
    }
    return false;
  }

  bool admit() {
    const auto deadline = Clock::now() + std::chrono::nanoseconds(scenario_.join_timeout_ns);
    while (true) {
      poll();
      if (check_failures()) return false;
      // Whoever never joined is the cause; those who joined may only lack that peer.
      const auto* missing = first_not([](const Expected& e) { return e.seen; });
      if (missing == nullptr) {
        missing = first_not([](const Expected& e) { return e.state != ParticipantState::joining; });
      }
      if (missing == nullptr) {
        std::string unmatched = unmatched_pair();
        if (unmatched.empty()) unmatched = unmatched_control();
        if (unmatched.empty()) return true;
        if (Clock::now() > deadline) {
          spdlog::error("not every admitted pair of participants matched within {} s: {}",
                        to_seconds(scenario_.join_timeout_ns), unmatched);
          abort("admission: " + unmatched, kExitTimeout);
          return false;
        }
        waitset_.wait(std::chrono::milliseconds(20));
        continue;
      }
      if (Clock::now() > deadline) {
        const Expected& e = missing->second;
        const std::string why = e.seen ? "joined but never matched its peers"
                                       : "never joined" + outside_partition_hint(missing->first);
        // What it said it still lacked (its last joining report).
        const std::string lacked = e.seen && !e.message.empty() ? ": " + e.message : "";
        const std::string where = e.host.empty() ? "" : ", host " + e.host;
        spdlog::error("participant {} (role {}{}) {} within {} s{}", missing->first, e.role, where,
                      why, to_seconds(scenario_.join_timeout_ns), lacked);
        abort("participant " + missing->first + " (role " + e.role + where + ") " + why + lacked,
              kExitTimeout);
        return false;
      }
      waitset_.wait(std::chrono::milliseconds(50));
    }
  }

  std::string unmatched_pair() const {
    return cosim::unmatched_pair(topology(scenario_), expected_);
  }

  /// "" once START can reach every admitted participant: the run_control writer has matched
  /// each of them and each (when it reports `matched`) has matched the writer. Without this,
  /// START sent while discovery is still under way (a lost discovery packet is resent only
  /// after Fast DDS's 1 s discovery heartbeat) reaches a participant seconds later.
  std::string unmatched_control() const {
    const std::map<std::string, int> ours = control_->matched_participants();
    const std::string self = dds_.guid_prefix();
    for (const auto& [name, e] : expected_) {
      if (ours.count(e.guid_prefix) == 0)
        return "the orchestrator's run_control writer has not matched " + name;
      if (e.matched.empty()) continue;  // another implementation: trusted on its side
      const auto it = e.matched.find(kRunControlTopic);
      if (it == e.matched.end() || it->second.count(self) == 0)
        return name + "'s run_control reader has not matched the orchestrator";
    }
    return {};
  }

  /// The final instant: where a model ended the run, else where every participant ended.
  SimTimeNs await_end() {
    while (true) {
      poll();
      if (check_failures() || check_lost(/*logger_only=*/false)) return -1;
      for (const auto& [name, e] : expected_) {
        if (e.state == ParticipantState::finished_early) {
          spdlog::info("{} ended the run at t = {} s", name, to_seconds(e.last_time_ns));
          return e.last_time_ns;
        }
      }
      if (const std::string stuck = diagnose_hang(); !stuck.empty()) {
        spdlog::error("{}", stuck);
        abort(stuck, kExitTimeout);
        return -1;
      }
      const auto* running = first_not(
          [](const Expected& e) { return !e.steps || e.state == ParticipantState::finished; });
      // Everyone reached the end time: each has computed every step up to it.
      if (running == nullptr) return scenario_.end.max_time_ns;
      waitset_.wait(std::chrono::milliseconds(50));
    }
  }

  std::string diagnose_hang() const {
    return cosim::diagnose_hang(scenario_, expected_, args_.host.realtime_factor, Clock::now());
  }

  bool await_committed() {
    if (!scenario_.logger.enabled) return true;
    const Expected& logger = expected_.at(scenario_.logger.name);
    while (logger.state != ParticipantState::committed) {
      // After STOP the stepped participants leave; only the logger must stay.
      if (check_failures() || check_lost(/*logger_only=*/true)) return false;
      waitset_.wait(std::chrono::milliseconds(50));
      poll();
    }
    return true;
  }

  void command(RunCommand c, SimTimeNs final_time_ns, const std::string& reason,
               const std::string& admitted = "") {
    RunControl sample;
    sample.run_id(args_.host.run_id);
    sample.command(static_cast<int32_t>(c));
    sample.final_time_ns(final_time_ns);
    sample.reason(reason.substr(0, 255));
    sample.admitted(admitted);
    control_->write(sample);
  }

  const Scenario& scenario_;
  const ServiceArgs& args_;
  DdsParticipant dds_;
  WaitSet waitset_;
  std::unique_ptr<DdsWriter<RunControl>> control_;
  std::unique_ptr<DdsReader<ParticipantStatus>> status_;
  /// In DDS's default partition, when others play components: outside_partition_hint.
  std::unique_ptr<DdsParticipant> outside_dds_;
  std::unique_ptr<DdsReader<ParticipantStatus>> outside_status_;
  Roster expected_;
  std::set<std::string> strangers_;  ///< participants already reported as refused or unknown
  int exit_code_ = kExitFailed;
};

}  // namespace
}  // namespace cosim

int main(int argc, char** argv) {
  using namespace cosim;
  return run_service(
      argc, argv, "orchestrator",
      [](const Scenario&, const ServiceArgs&) { return std::string("orchestrator"); },
      [](const Scenario& s, const ServiceArgs& args) { return Orchestrator(s, args).run(); });
}
