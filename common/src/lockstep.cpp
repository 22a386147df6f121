#include "cosim/lockstep.hpp"

namespace cosim {

LockstepRunner::LockstepRunner(SteppedParticipant& participant, Step last_step)
    : participant_(participant), last_step_(last_step) {}

LockstepRunner::Progress LockstepRunner::advance(Step step_limit) {
  if (done_) return Progress::done;
  bool progressed = false;
  while (!done_) {
    if (next_step_ >= step_limit) break;
    const SimTimeNs time_ns = time_of(next_step_);
    if (!state_outputs_published_) {
      participant_.publish_state_outputs(next_step_, time_ns);
      state_outputs_published_ = true;
      progressed = true;
    }
    if (participant_.publish_ready_outputs(next_step_, time_ns)) progressed = true;
    if (!participant_.missing_inputs(time_ns).empty()) break;
    const StepResult result = participant_.step(next_step_, time_ns);
    progressed = true;
    state_outputs_published_ = false;
    ++next_step_;
    if (result == StepResult::finished || next_step_ > last_step_) {
      finished_early_ = result == StepResult::finished && next_step_ <= last_step_;
      done_ = true;
    }
  }
  if (done_) return progressed ? Progress::advanced : Progress::done;
  return progressed ? Progress::advanced : Progress::blocked;
}

std::string LockstepRunner::waiting_for() const {
  if (done_) return {};
  return participant_.missing_inputs(time_of(next_step_));
}

Wait parse_wait(const std::string& missing) {
  Wait wait;
  const auto step_at = missing.find(" step ");
  if (step_at == std::string::npos) return wait;
  wait.topic = missing.substr(0, step_at);
  wait.step = std::stoll(missing.substr(step_at + 6));
  return wait;
}

}  // namespace cosim
