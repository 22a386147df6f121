#include "cosim/host.hpp"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <thread>

#include "hex.hpp"

namespace cosim {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kWaitSlice = std::chrono::milliseconds(50);
constexpr auto kProgressReportInterval = std::chrono::milliseconds(250);

void on_interrupt(int) { interrupt_requested().store(true); }

}  // namespace

std::atomic<bool>& interrupt_requested() {
  static std::atomic<bool> requested{false};
  return requested;
}

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  for (const int signal : {SIGINT, SIGTERM})
    if (sigaction(signal, &action, nullptr) != 0)
      throw std::runtime_error(std::string("cannot handle ") + strsignal(signal) + ": " +
                               std::strerror(errno));
}

namespace {
std::string list_text(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : ",") + i;
  return out;
}

/// GUID prefixes given as 24 hex digits, as bytes; text that is not one matches no writer
/// and is left out.
std::vector<std::array<std::uint8_t, 12>> prefix_bytes(const std::vector<std::string>& prefixes) {
  std::vector<std::array<std::uint8_t, 12>> out;
  for (const std::string& text : prefixes) {
    std::array<std::uint8_t, 12> bytes{};
    if (detail::from_hex(text, bytes.data(), bytes.size())) out.push_back(bytes);
  }
  return out;
}
}  // namespace

ControlChannel::ControlChannel(DdsParticipant& dds, std::string run_id, std::string role,
                               std::string name)
    : run_id_(std::move(run_id)),
      role_(std::move(role)),
      name_(std::move(name)),
      status_(dds.writer<ParticipantStatus>(QosKind::status, kParticipantStatusTopic)),
      commands_(dds.reader<RunControl>(QosKind::status, kRunControlTopic)) {}

void ControlChannel::publish(ParticipantState state, Step last_step, SimTimeNs last_time_ns,
                             const std::string& message, const Wait& waiting,
                             const std::string& matched) {
  ParticipantStatus status;
  status.run_id(run_id_);
  status.name(name_);
  status.role(role_);
  status.state(static_cast<int32_t>(state));
  status.period_ns(period_ns_);
  status.last_step(last_step);
  status.last_sim_time_ns(last_time_ns);
  status.message(message.substr(0, 255));
  status.waiting_topic(waiting.topic.substr(0, 31));
  status.waiting_step(waiting.step);
  status.matched(matched.substr(0, 2047));
  status_->write(status);
}

void ControlChannel::poll() {
  commands_->take_all([&](const RunControl& c, const SampleOrigin& origin) {
    if (c.run_id() != run_id_) return;  // another run in this domain
    // Commands come from the run's orchestrator: the participant whose START was taken
    // first. Without DDS-Security this raises the bar only (a participant can claim any
    // GUID prefix); under --secure no other participant may write run_control at all.
    const std::string from = origin.participant();
    if (!orchestrator_.empty() && from != orchestrator_) {
      if (ignored_.insert(from).second)
        spdlog::error("ignored run commands from participant {}: not this run's orchestrator ({})",
                      from, orchestrator_);
      return;
    }
    switch (static_cast<RunCommand>(c.command())) {
      case RunCommand::start: {
        std::vector<std::string> admitted;
        std::string list = c.admitted().c_str();
        for (std::size_t at = 0; at < list.size();) {
          const std::size_t comma = std::min(list.find(',', at), list.size());
          admitted.push_back(list.substr(at, comma - at));
          at = comma + 1;
        }
        if (started_ && admitted != admitted_) {  // who takes part is decided once
          if (!restart_refused_)
            spdlog::error("refused a second START that changes the admitted participants "
                          "(from {} to {})",
                          list_text(admitted_), list);
          restart_refused_ = true;
          return;
        }
        orchestrator_ = from;
        started_ = true;
        admitted_ = std::move(admitted);
        admitted_prefixes_ = prefix_bytes(admitted_);
        break;
      }
      case RunCommand::stop:
        stop_ = true;
        final_time_ns_ = c.final_time_ns();
        break;
      case RunCommand::abort:
        abort_ = true;
        abort_reason_ = c.reason().c_str();
        abort_completed_ns_ = c.final_time_ns();
        break;
    }
  });
  // The orchestrator's death (a killed process, a host cut off) ends the run here too, once
  // its lease expires, instead of at the step timeout. Its leaving after STOP is the end.
  const int matched = commands_->matched_writers();
  if (matched == matched_commanders_) return;
  matched_commanders_ = matched;
  if (!started_ || stop_ || abort_) return;
  if (commands_->matched_participants().count(orchestrator_) == 0) {
    abort_ = orchestrator_lost_ = true;
    abort_reason_ = "the orchestrator (participant " + orchestrator_ +
                    ") was lost: it left or stopped answering within its lease";
  }
}

bool ControlChannel::admit(const std::string& topic, const SampleOrigin& origin) {
  if (admits(origin)) return true;
  if (refused_writers_.insert(origin.participant()).second) {
    spdlog::warn("rejected samples on {} from writer {}: not an admitted participant", topic,
                 origin.writer());
  }
  return false;
}

bool ControlChannel::admits(const SampleOrigin& origin) const {
  if (admitted_.empty()) return true;
  // Called for every sample (every vehicle of a batch): bytes, not text.
  return std::any_of(admitted_prefixes_.begin(), admitted_prefixes_.end(), [&](const auto& p) {
    return std::equal(p.begin(), p.end(), origin.writer_guid.begin());
  });
}

bool ControlChannel::admitted_self(const std::string& own_guid_prefix) const {
  return admitted_.empty() ||
         std::find(admitted_.begin(), admitted_.end(), own_guid_prefix) != admitted_.end();
}

ParticipantHost::ParticipantHost(const Scenario& scenario, HostOptions options, std::string role,
                                 std::string name)
    : scenario_(scenario),
      options_(std::move(options)),
      role_(std::move(role)),
      name_(std::move(name)),
      dds_(options_.domain_id, name_, scenario_.network, JoinSecurity{options_.security, name_},
           run_partitions(options_.run_id, options_.default_partition)),
      control_(dds_, options_.run_id, role_, name_) {
  control_.attach(waitset_);
}

ParticipantHost::~ParticipantHost() {
  // No data callback may run once destruction begins: it calls into the stepper and the
  // inputs, members destroyed before the readers. Replacing a reader's callback waits
  // for a call in progress to return (ReaderBase::on_data_available).
  for (auto& reader : readers_) reader->on_data_available({});
}

void ParticipantHost::reject(const std::string& topic, const SampleOrigin& origin,
                             const std::string& why) {
  spdlog::warn("rejected sample on {} from writer {}: {}", topic, origin.writer(), why);
  if (scenario_.faults.abort_on_bad_sample && bad_sample_.empty()) {
    bad_sample_ = "bad sample on " + topic + " from writer " + origin.writer() + ": " + why;
  }
}

void ParticipantHost::drain_inputs() {
  for (auto& in : inputs_) {
    if (in->ready.exchange(false)) in->drain();
  }
}

bool ParticipantHost::writes_pending() const {
  for (const auto& w : writers_) {
    if (w->pending() > 0) return true;
  }
  return false;
}

void ParticipantHost::write_pending() {
  for (auto& w : writers_) {
    if (w->pending() == 0) continue;
    if (waits_for_room_++ == 0) {
      spdlog::info("a reader of {} is behind and the history is full: stepping waits for room",
                   w->base().topic());
    }
    // In slices, so that the run is still watched (STOP, ABORT, interrupt, timeout).
    w->flush(std::chrono::duration_cast<std::chrono::milliseconds>(kWaitSlice));
  }
}

Step ParticipantHost::step_limit() const {
  if (options_.realtime_factor <= 0.0) return std::numeric_limits<Step>::max();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - wall_start_).count();
  return static_cast<Step>(elapsed_s * options_.realtime_factor * 1e9 /
                           static_cast<double>(runner_->participant().period_ns())) +
         1;
}

void ParticipantHost::step_now() {
  // A model that throws fails this participant with its message; the exception must not
  // leave here: on a DDS receive thread nothing would catch it (std::terminate).
  try {
    step_inputs();
  } catch (const std::exception& e) {
    if (failure_.empty()) failure_ = std::string("the model failed: ") + e.what();
    waitset_.wake();
  } catch (...) {
    if (failure_.empty()) failure_ = "the model failed with an unknown exception";
    waitset_.wake();
  }
}

void ParticipantHost::step_inputs() {
  // Before START nothing is taken: only START says whose samples belong to the run.
  if (runner_ == nullptr || !bad_sample_.empty() || !failure_.empty()) return;
  drain_inputs();
  // One step at a time, so that a participant whose inputs are far ahead stops as soon as a
  // sample finds no room: what waits for the main thread stays a step's worth. While one
  // waits there, no step is taken (later samples would queue behind it anyway).
  while (!writes_pending() && bad_sample_.empty()) {
    const Step limit = std::min(step_limit(), runner_->next_step() + 1);
    const auto progress = runner_->advance(limit);
    for (DeferringBase* w : prompt_) w->seal();  // a batch is what one advance wrote
    if (progress != LockstepRunner::Progress::advanced) break;
    last_progress_ = Clock::now();
  }
  // What only the logger reads goes out once the others have what they wait for.
  for (DeferringBase* w : held_) w->seal();
  if (runner_->done() || writes_pending() || !bad_sample_.empty()) waitset_.wake();
}

std::string ParticipantHost::matched_now() const {
  std::vector<std::pair<std::string, std::map<std::string, int>>> endpoints;
  for (const Expectation& e : expected_) {
    if (e.writer != nullptr)
      endpoints.emplace_back(e.writer->topic(), e.writer->matched_participants());
    if (e.reader != nullptr)
      endpoints.emplace_back(e.reader->topic(), e.reader->matched_participants());
  }
  endpoints.push_back(control_.command_matches());
  return matched_text(endpoints);
}

std::string ParticipantHost::unmatched() const {
  for (const Expectation& e : expected_) {
    if (e.writer != nullptr && e.writer->matched_readers() < e.count) {
      return e.writer->topic() + " has " + std::to_string(e.writer->matched_readers()) + " of " +
             std::to_string(e.count) + " readers";
    }
    if (e.reader != nullptr && e.reader->matched_writers() < e.count) {
      return e.reader->topic() + " has no writer";
    }
  }
  return {};
}

bool ParticipantHost::wait_admitted() {
  control_.publish(ParticipantState::joining, -1, -1);
  // Longer than the orchestrator's own admission timeout, so that when someone never joins
  // the orchestrator, which knows who is missing, is the one that says so.
  const auto deadline = Clock::now() + 2 * std::chrono::nanoseconds(scenario_.join_timeout_ns) +
                        std::chrono::seconds(1);
  bool ready_sent = false;
  std::string matched_sent;
  std::string missing_sent;
  while (!control_.started()) {
    if (interrupt_requested() || control_.aborted() || control_.stop_requested()) return false;
    const std::string missing = unmatched();
    // While joining, what it still lacks: the orchestrator names it if admission times out.
    if (!ready_sent && !missing.empty() && missing != missing_sent) {
      control_.publish(ParticipantState::joining, -1, -1, missing);
      missing_sent = missing;
    }
    // Ready once every endpoint has as many peers as the topology says; the orchestrator
    // then checks, from `matched`, that they are the admitted ones (not an intruder).
    const std::string matched = matched_now();
    if (missing.empty() && (!ready_sent || matched != matched_sent)) {
      control_.publish(ParticipantState::ready, -1, -1, {}, {}, matched);
      if (!ready_sent) spdlog::debug("matched every peer; ready");
      ready_sent = true;
      matched_sent = matched;
    }
    if (Clock::now() > deadline) {
      const std::string why = ready_sent ? "no START from the orchestrator" : missing;
      spdlog::error("not admitted within {} s: {}", to_seconds(scenario_.join_timeout_ns), why);
      control_.publish(ParticipantState::failed, -1, -1, "not admitted: " + why);
      return false;
    }
    // Matching is reported by listeners, not by the wait set: poll it in short slices.
    waitset_.wait(ready_sent ? std::chrono::microseconds(kWaitSlice)
                             : std::chrono::microseconds(2000));
    control_.poll();
  }
  return true;
}

void ParticipantHost::flush_writers(std::chrono::milliseconds timeout) {
  // One deadline for every writer: a participant being stopped has a grace period, not a
  // grace period per topic.
  const auto deadline = Clock::now() + timeout;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  };
  for (auto& w : writers_) {
    const std::size_t kept = w->pending();
    if (!w->flush(left())) {
      spdlog::warn("{}: {} of {} samples that waited for room could not be written before leaving",
                   w->base().topic(), w->pending(), kept);
    }
  }
  for (auto& w : writers_) {
    if (!w->wait_for_acknowledgments(left())) {
      spdlog::warn("{}: not every sample was acknowledged before leaving", w->base().topic());
    }
  }
}

int ParticipantHost::run(SteppedParticipant& participant) {
  control_.set_period(participant.period_ns());
  if (!wait_admitted()) {
    if (control_.aborted()) return kExitAborted;
    return interrupt_requested() ? kExitInterrupted : kExitTimeout;
  }
  if (!control_.admitted_self(dds_.guid_prefix())) {
    spdlog::error("refused by the orchestrator: role {} is already taken in run {}", role_,
                  options_.run_id);
    return kExitRefused;
  }
  const Step last_step = last_step_for(scenario_.end.max_time_ns, participant.period_ns());
  LockstepRunner runner(participant, last_step);
  control_.publish(ParticipantState::running, -1, -1);
  spdlog::info("started: period {} ms, last step {}", to_seconds(participant.period_ns()) * 1e3,
               last_step);

  // Steps are taken by whichever thread holds the last input they need: mostly Fast DDS's
  // receive thread, in its data callback, which saves waking this thread for every sample
  // (stepper_). This thread takes the first step, writes what found no room in a writer's
  // history, and reports, watches and ends the run.
  std::unique_lock<std::mutex> lock(stepper_.mutex());
  wall_start_ = last_progress_ = Clock::now();
  runner_ = &runner;
  // However run() ends, the receive threads take no more steps: they get the lock only once
  // this is gone, and then find no runner.
  struct Unset {
    LockstepRunner*& runner;
    ~Unset() { runner = nullptr; }
  } unset{runner_};
  auto last_report = wall_start_;
  bool reported_done = false;
  // Longer than the orchestrator's watch, so that the orchestrator, which sees everyone,
  // names who is blocking; this is the fallback when it cannot.
  const auto step_timeout =
      2 * std::chrono::nanoseconds(scenario_.step_timeout_ns) + std::chrono::seconds(1);
  // STOP names the run's final instant; a participant that is behind it (one that nobody
  // waits for, such as an observer of the vehicle) first completes its steps up to it.
  const auto caught_up = [&] {
    return runner.done() || runner.time_of(runner.next_step()) > control_.final_time_ns();
  };
  while (!(control_.stop_requested() && caught_up()) && !control_.aborted() &&
         !interrupt_requested()) {
    write_pending();  // waits for room, which the receive threads must never do
    // Every reader, not only those whose callback said so: should Fast DDS ever fold a data
    // callback into another, what arrived is still taken within a slice.
    for (auto& in : inputs_) in->ready.store(true);
    stepper_.run_locked();
    if (!bad_sample_.empty() || !failure_.empty()) {
      const std::string why = !bad_sample_.empty() ? bad_sample_ : failure_;
      spdlog::error("{}{}", why, !bad_sample_.empty() ? " (faults.bad_sample: abort)" : "");
      control_.publish(ParticipantState::failed, runner.last_completed_step(),
                       runner.time_of(runner.last_completed_step()), why);
      // The orchestrator names this failure in the run's ending only if it has it.
      control_.flush(std::chrono::milliseconds(300));
      flush_writers(std::chrono::milliseconds(300));
      return kExitFailed;
    }
    const auto now = Clock::now();
    // What a writer holds back for the logger goes out once it has waited long enough, and
    // all of it once the last step is done.
    for (auto& w : writers_) w->send_due(runner.done() ? now + std::chrono::hours(1) : now);
    if (runner.done() && !reported_done) {
      const Step last = runner.last_completed_step();
      control_.publish(
          runner.finished_early() ? ParticipantState::finished_early : ParticipantState::finished,
          last, runner.time_of(last));
      reported_done = true;
    } else if (!runner.done() && now - last_report > kProgressReportInterval) {
      const Step last = runner.last_completed_step();
      control_.publish(ParticipantState::running, last, last >= 0 ? runner.time_of(last) : -1, {},
                       parse_wait(runner.waiting_for()));
      last_report = now;
    }
    const bool paced = runner.next_step() >= step_limit() && !runner.done();
    if (!runner.done() && !paced && now - last_progress_ > step_timeout) {
      const std::string waiting = writes_pending()
                                      ? "room in a writer's history (a reader is behind)"
                                      : runner.waiting_for();
      spdlog::error("step {} (t = {} s) timed out after {} s waiting for {}", runner.next_step(),
                    to_seconds(runner.time_of(runner.next_step())),
                    std::chrono::duration<double>(step_timeout).count(), waiting);
      control_.publish(ParticipantState::failed, runner.last_completed_step(),
                       runner.time_of(runner.last_completed_step()),
                       "step " + std::to_string(runner.next_step()) + " waiting for " + waiting);
      control_.flush(std::chrono::milliseconds(300));
      flush_writers();
      return kExitTimeout;
    }
    const bool more = writes_pending() || stepper_.requested();
    lock.unlock();
    if (!more) {
      waitset_.wait(paced ? std::chrono::microseconds(500) : std::chrono::microseconds(kWaitSlice));
    }
    lock.lock();
    control_.poll();
  }
  if (interrupt_requested()) {
    spdlog::warn("interrupted at step {}", runner.next_step());
    // Being stopped: a reader that died may never acknowledge, so do not wait for long.
    flush_writers(std::chrono::milliseconds(300));
    return kExitInterrupted;
  }
  if (control_.aborted()) {
    spdlog::error("run aborted{}: {}", control_.orchestrator_lost() ? "" : " by the orchestrator",
                  control_.abort_reason());
    // What was written is delivered before leaving: the logger keeps the completed steps.
    flush_writers(std::chrono::milliseconds(300));
    return kExitAborted;
  }
  flush_writers();
  if (waits_for_room_ > 0) {
    spdlog::info("stepping waited {} times for a reader that was behind", waits_for_room_);
  }
  control_.publish(ParticipantState::exited, runner.last_completed_step(),
                   runner.time_of(runner.last_completed_step()));
  spdlog::info("stopped after step {} (final time {} s)", runner.last_completed_step(),
               to_seconds(control_.final_time_ns()));
  return kExitOk;
}

}  // namespace cosim
