#include "cosim/host.hpp"

#include <spdlog/spdlog.h>

#include <csignal>
#include <thread>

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
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int expected_readers(const Scenario& scenario, const std::string& topic) {
  const int logger = scenario.logger.enabled ? 1 : 0;
  if (topic == TopicTraits<VehicleKinematics>::topic) return 2 + logger;  // motor, terrain
  if (topic == TopicTraits<MotorState>::topic) return 1 + logger;         // vehicle
  if (topic == TopicTraits<TerrainState>::topic) return 1 + logger;       // vehicle
  if (topic == TopicTraits<VehicleState>::topic) return logger;
  return 0;
}

ParticipantHost::ParticipantHost(const Scenario& scenario, HostOptions options,
                                 std::string role, std::string name)
    : scenario_(scenario),
      options_(std::move(options)),
      role_(std::move(role)),
      name_(std::move(name)),
      dds_(options_.domain_id, name_) {
  status_writer_ = dds_.writer<ParticipantStatus>(QosKind::status, kParticipantStatusTopic);
  control_reader_ = dds_.reader<RunControl>(QosKind::status, kRunControlTopic);
  waitset_.attach(*control_reader_);
}

ParticipantHost::~ParticipantHost() = default;

void ParticipantHost::accept(const std::string& topic, const SampleOrigin& origin,
                             const std::string& problem, const std::function<bool()>& deliver) {
  if (!problem.empty()) {
    spdlog::warn("rejected sample on {} from writer {}: {}", topic, origin.writer(), problem);
    return;
  }
  if (!deliver()) {
    spdlog::warn("rejected sample on {} from writer {}: unknown vehicle id", topic,
                 origin.writer());
  }
}

void ParticipantHost::drain_inputs() {
  for (auto& drain : drains_) drain();
}

void ParticipantHost::poll_control() {
  control_reader_->take_all([&](const RunControl& c, const SampleOrigin&) {
    if (c.run_id() != options_.run_id) return;  // another run in this domain
    switch (static_cast<RunCommand>(c.command())) {
      case RunCommand::start:
        started_ = true;
        break;
      case RunCommand::stop:
        stop_ = true;
        final_time_ns_ = c.final_time_ns();
        break;
      case RunCommand::abort:
        abort_ = true;
        abort_reason_ = c.reason().c_str();
        break;
    }
  });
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

void ParticipantHost::publish_status(ParticipantState state, Step last_step,
                                     SimTimeNs last_time_ns, const std::string& message) {
  ParticipantStatus status;
  status.run_id(options_.run_id);
  status.name(name_);
  status.role(role_);
  status.state(static_cast<int32_t>(state));
  status.last_step(last_step);
  status.last_sim_time_ns(last_time_ns);
  status.message(message.substr(0, 255));
  status_writer_->write(status);
}

bool ParticipantHost::wait_admitted() {
  publish_status(ParticipantState::joining, -1, -1);
  const auto deadline = Clock::now() + std::chrono::nanoseconds(scenario_.join_timeout_ns);
  bool ready_sent = false;
  while (!started_) {
    if (interrupt_requested() || abort_ || stop_) return false;
    const std::string missing = unmatched();
    if (missing.empty() && !ready_sent) {
      publish_status(ParticipantState::ready, -1, -1);
      ready_sent = true;
      spdlog::debug("matched every peer; ready");
    }
    if (Clock::now() > deadline) {
      const std::string why = ready_sent ? "no START from the orchestrator" : missing;
      spdlog::error("not admitted within {} s: {}", to_seconds(scenario_.join_timeout_ns), why);
      publish_status(ParticipantState::failed, -1, -1, "not admitted: " + why);
      return false;
    }
    // Matching is reported by listeners, not by the wait set: poll it in short slices.
    waitset_.wait(ready_sent ? std::chrono::microseconds(kWaitSlice)
                             : std::chrono::microseconds(2000));
    poll_control();
  }
  return true;
}

void ParticipantHost::flush_writers() {
  for (auto& w : writers_) {
    if (!w->wait_for_acknowledgments(std::chrono::seconds(5))) {
      spdlog::warn("{}: not every sample was acknowledged before leaving", w->topic());
    }
  }
}

int ParticipantHost::run(SteppedParticipant& participant) {
  if (!wait_admitted()) {
    if (abort_) return kExitAborted;
    return interrupt_requested() ? kExitInterrupted : kExitTimeout;
  }
  const Step last_step = last_step_for(scenario_.end.max_time_ns, participant.period_ns());
  LockstepRunner runner(participant, last_step);
  publish_status(ParticipantState::running, -1, -1);
  spdlog::info("started: period {} ms, last step {}", to_seconds(participant.period_ns()) * 1e3,
               last_step);

  const auto wall_start = Clock::now();
  auto last_progress = wall_start;
  auto last_report = wall_start;
  bool reported_done = false;
  const auto step_timeout = std::chrono::nanoseconds(scenario_.step_timeout_ns);
  while (!stop_ && !abort_ && !interrupt_requested()) {
    drain_inputs();
    Step limit = std::numeric_limits<Step>::max();
    if (options_.realtime_factor > 0.0) {
      const double elapsed_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
      limit = static_cast<Step>(elapsed_s * options_.realtime_factor * 1e9 /
                                static_cast<double>(participant.period_ns())) + 1;
    }
    const auto progress = runner.advance(limit);
    const auto now = Clock::now();
    if (progress == LockstepRunner::Progress::advanced) last_progress = now;
    if (runner.done() && !reported_done) {
      const Step last = runner.last_completed_step();
      publish_status(runner.finished_early() ? ParticipantState::finished_early
                                             : ParticipantState::finished,
                     last, runner.time_of(last));
      reported_done = true;
    } else if (now - last_report > kProgressReportInterval) {
      const Step last = runner.last_completed_step();
      publish_status(ParticipantState::running, last, last >= 0 ? runner.time_of(last) : -1);
      last_report = now;
    }
    if (progress == LockstepRunner::Progress::advanced) {
      poll_control();
      continue;
    }
    const bool paced = runner.next_step() >= limit && !runner.done();
    if (!runner.done() && !paced && now - last_progress > step_timeout) {
      const std::string waiting = runner.waiting_for();
      spdlog::error("step {} (t = {} s) timed out after {} s waiting for {}", runner.next_step(),
                    to_seconds(runner.time_of(runner.next_step())), to_seconds(scenario_.step_timeout_ns),
                    waiting);
      publish_status(ParticipantState::failed, runner.last_completed_step(),
                     runner.time_of(runner.last_completed_step()),
                     "step " + std::to_string(runner.next_step()) + " waiting for " + waiting);
      flush_writers();
      return kExitTimeout;
    }
    waitset_.wait(paced ? std::chrono::microseconds(500) : std::chrono::microseconds(kWaitSlice));
    poll_control();
  }
  if (interrupt_requested()) {
    spdlog::warn("interrupted at step {}", runner.next_step());
    flush_writers();
    return kExitInterrupted;
  }
  if (abort_) {
    spdlog::error("run aborted by the orchestrator: {}", abort_reason_);
    return kExitAborted;
  }
  flush_writers();
  publish_status(ParticipantState::exited, runner.last_completed_step(),
                 runner.time_of(runner.last_completed_step()));
  spdlog::info("stopped after step {} (final time {} s)", runner.last_completed_step(),
               to_seconds(final_time_ns_));
  return kExitOk;
}

}  // namespace cosim
