// cosim-logger: records every sample of every step topic into run.db (SQLite).
//
// It is not in any step's critical path: it may run behind, with back-pressure from the
// writers' bounded KEEP_ALL histories. On STOP it keeps recording until it holds every
// step up to the final time on every topic for every vehicle, commits, and reports
// `committed`; only then does the orchestrator end the run.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <thread>

#include "cosim/host.hpp"
#include "cosim/recorder.hpp"
#include "cosim/service_main.hpp"
#include "logger/ledger.hpp"

namespace cosim {
namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kBatch = std::chrono::milliseconds(10);

class LoggerService {
 public:
  LoggerService(const Scenario& scenario, const ServiceArgs& args)
      : scenario_(scenario),
        args_(args),
        dds_(args.host.domain_id, scenario.logger.name, scenario.network,
             JoinSecurity{args.host.security, scenario.logger.name},
             run_partitions(args.host.run_id, args.host.default_partition)),
        control_(dds_, args.host.run_id, "logger", scenario.logger.name),
        recorder_(args.db_path, scenario, "distributed"),
        ledger_(Recorder::topics_of(scenario), recorder_, scenario.vehicle_ids),
        // The logger's DDS-Security permissions do not include reading statuses: a
        // secured run records no GUID prefixes.
        statuses_(args.host.security.enabled()
                      ? nullptr
                      : dds_.reader<ParticipantStatus>(QosKind::status, kParticipantStatusTopic)) {
    control_.attach(waitset_);
    for (LedgerEntry& entry : ledger_.entries()) {
      const auto typed = [&](auto sample) { add_topic<decltype(sample)>(entry); };
      if (!with_step_type(entry.type_name, typed)) add_topic<SignalSample>(entry);
    }
  }

  int run() {
    try {
      return record();
    } catch (const RecorderError& e) {
      // A write that failed (a full disk, a recording deleted under the run): the
      // recording keeps what was committed and says `failed`; the run ends with the cause.
      spdlog::error("{}", e.what());
      control_.publish(ParticipantState::failed, -1, -1, e.what());
      control_.flush();
      return kExitFailed;
    }
  }

 private:
  int record() {
    control_.publish(ParticipantState::joining);
    const auto deadline = Clock::now() + 2 * std::chrono::nanoseconds(scenario_.join_timeout_ns) +
                          std::chrono::seconds(1);  // the orchestrator names who is missing
    std::string lacking_sent;
    for (std::string lacking = unmatched(); !lacking.empty(); lacking = unmatched()) {
      if (interrupt_requested()) return finish_interrupted();
      // What it still lacks: the orchestrator names it if admission times out.
      if (lacking != lacking_sent) {
        control_.publish(ParticipantState::joining, -1, -1, lacking);
        lacking_sent = lacking;
      }
      if (Clock::now() > deadline) {
        spdlog::error("not admitted: {}", lacking);
        control_.publish(ParticipantState::failed, -1, -1, "not admitted: " + lacking);
        return kExitTimeout;
      }
      waitset_.wait(std::chrono::milliseconds(2));
      control_.poll();
    }
    std::string matched_sent = matched_now();
    control_.publish(ParticipantState::ready, -1, -1, {}, {}, matched_sent);
    while (true) {
      // Nothing is taken before START: only then is it known whose samples belong to the
      // run (they wait in the readers' histories meanwhile).
      if (control_.started()) {
        if (!reported_running_) {
          control_.publish(ParticipantState::running);
          reported_running_ = true;
        }
        for (auto& drain : drains_) drain();
      }
      control_.poll();
      note_players();
      if (!control_.started() && matched_now() != matched_sent) {
        matched_sent = matched_now();  // the orchestrator checks who is matched before START
        control_.publish(ParticipantState::ready, -1, -1, {}, {}, matched_sent);
      }
      if (control_.aborted()) {
        // What the stepped participants completed before the abort may still be on its
        // way (the ABORT can overtake their samples, and a loaded machine delays them).
        // Each participant leaves once what it wrote is acknowledged: take samples until
        // every writer has left (or nothing more has come for a while once the instant the
        // ABORT names is complete), 2 s at most.
        const auto patience = Clock::now() + std::chrono::seconds(2);
        auto last_sample = Clock::now();
        drain_all();
        while (Clock::now() < patience && any_writer_matched() &&
               (complete_through_ns() < control_.abort_completed_ns() ||
                Clock::now() - last_sample < std::chrono::milliseconds(500))) {
          waitset_.wait(std::chrono::milliseconds(5));
          const std::size_t before = taken_;
          drain_all();
          if (taken_ != before) last_sample = Clock::now();
        }
        drain_all();
        recorder_.finish(complete_through_ns(), "aborted: " + control_.abort_reason());
        return kExitAborted;
      }
      if (interrupt_requested()) return finish_interrupted();
      if (control_.stop_requested() && missing().empty()) break;
      waitset_.wait(std::chrono::milliseconds(50));
      // The logger is on nobody's critical path: take what arrived in batches, so that it
      // wakes once per batch rather than once per sample and leaves the CPU to the models.
      if (control_.started() && !control_.stop_requested()) std::this_thread::sleep_for(kBatch);
    }
    // Recorded data is never deleted because of a command: a final instant before what
    // every topic already holds is refused (no participant can have completed less).
    SimTimeNs final_ns = control_.final_time_ns();
    if (final_ns < complete_through_ns()) {
      spdlog::error("refused STOP's final instant t = {} s: every topic holds its steps up to "
                    "t = {} s, which are kept",
                    to_seconds(final_ns), to_seconds(complete_through_ns()));
      final_ns = complete_through_ns();
    }
    recorder_.finish(final_ns, "completed");
    spdlog::info("committed every step up to t = {} s ({} rejected samples)", to_seconds(final_ns),
                 rejected_);
    control_.publish(ParticipantState::committed, -1, control_.final_time_ns());
    if (!control_.flush())
      spdlog::warn("the orchestrator did not acknowledge the committed state within 5 s");
    return kExitOk;
  }

  /// Who actually plays each participant: the GUID prefix its status comes from, once START
  /// admitted it (the recording's `participants` metadata).
  void note_players() {
    if (!statuses_) return;
    statuses_->take_all([&](const ParticipantStatus& s, const SampleOrigin& origin) {
      if (s.run_id() == args_.host.run_id) players_[s.name().to_string()] = origin.participant();
    });
    if (!control_.started()) return;
    for (const auto& [name, prefix] : players_)
      if (control_.admitted_self(prefix)) recorder_.note_participant(name, "guid_prefix", prefix);
    players_.clear();
  }

  /// Records T from its entry's topic, or from its batch topic with `network.samples:
  /// batched` (SignalSample travels per vehicle in either layout).
  template <class T>
  void add_topic(LedgerEntry& entry) {
    auto record = [this, &entry](const T& s, const SampleOrigin& origin, const std::string& from) {
      if (!control_.admit(from, origin)) return;
      ++taken_;
      const std::string problem = take_sample(recorder_, entry, s);
      if (problem.empty()) return;
      ++rejected_;
      spdlog::warn("rejected sample on {} from writer {}: {}", from, origin.writer(), problem);
    };
    if constexpr (has_batch_v<T>) {
      if (scenario_.network.batched()) {
        add_reader<typename TopicTraits<T>::Batch>(record, batch_topic_name(entry.topic));
        return;
      }
      // A participant of ours sends its samples in blocks (RecordingWriter).
      if (recorded_in_blocks(scenario_, entry.topic)) {
        add_reader<typename TopicTraits<T>::Batch>(record, record_topic_name(entry.topic),
                                                   QosKind::step_record);
        return;
      }
    }
    add_reader<T>(record, entry.topic);
  }

  /// A reader of W (step samples, or their batches) on `topic` (default: W's own) whose
  /// step samples go to `on_sample`.
  template <class W, class OnSample>
  void add_reader(OnSample on_sample, const std::string& topic = TopicTraits<W>::topic,
                  QosKind kind = step_kind<W>) {
    auto reader = dds_.reader<W>(kind, topic);
    DdsReader<W>* raw = reader.get();
    waitset_.attach(*reader);
    drains_.push_back([raw, on_sample] {
      raw->take_items(
          [&](const auto& s, const SampleOrigin& origin) { on_sample(s, origin, raw->topic()); });
    });
    readers_.push_back(std::move(reader));
  }

  std::string matched_now() const {
    std::vector<std::pair<std::string, std::map<std::string, int>>> endpoints;
    for (const auto& r : readers_) endpoints.emplace_back(r->topic(), r->matched_participants());
    endpoints.push_back(control_.command_matches());
    return matched_text(endpoints);
  }

  /// Whether a writer of a step topic is still there (a participant that has not left).
  bool any_writer_matched() const {
    for (const auto& r : readers_)
      if (r->matched_writers() > 0) return true;
    return false;
  }

  /// The first step topic without a writer ("" when every one has its writer).
  std::string unmatched() const {
    for (const auto& r : readers_) {
      if (r->matched_writers() < 1) return r->topic() + " has no writer";
    }
    return {};
  }

  std::string missing() const { return ledger_.missing(control_.final_time_ns()); }
  SimTimeNs complete_through_ns() const { return ledger_.complete_through_ns(); }

  /// Takes every sample that has arrived (after START: before it, none belongs to the run).
  void drain_all() {
    if (!control_.started()) return;
    for (auto& drain : drains_) drain();
  }

  int finish_interrupted() {
    drain_all();  // what has arrived is kept
    const SimTimeNs through = complete_through_ns();
    recorder_.finish(through, "interrupted");
    if (through < 0) {
      spdlog::warn("interrupted before any complete step; the recording holds no steps");
    } else {
      spdlog::warn("interrupted; recording complete up to t = {} s", to_seconds(through));
    }
    return kExitInterrupted;
  }

  const Scenario& scenario_;
  const ServiceArgs& args_;
  DdsParticipant dds_;
  ControlChannel control_;
  Recorder recorder_;
  WaitSet waitset_;
  std::vector<std::unique_ptr<ReaderBase>> readers_;
  std::vector<std::function<void()>> drains_;
  Ledger ledger_;
  std::size_t rejected_ = 0;
  std::size_t taken_ = 0;  ///< samples of admitted writers taken so far
  bool reported_running_ = false;
  std::unique_ptr<DdsReader<ParticipantStatus>> statuses_;
  std::map<std::string, std::string> players_;  ///< participant name -> GUID prefix, not yet noted
};

}  // namespace
}  // namespace cosim

int main(int argc, char** argv) {
  using namespace cosim;
  prepare_sqlite_for_recording();
  return run_service(
      argc, argv, "logger", [](const Scenario& s, const ServiceArgs&) { return s.logger.name; },
      [](const Scenario& s, const ServiceArgs& args) { return LoggerService(s, args).run(); },
      /*wants_db=*/true);
}
