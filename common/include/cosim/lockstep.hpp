#pragma once
// The lockstep protocol, independent of the transport.
//
// A participant steps with its own period. Its step n at time t = n * period has three
// phases, run by LockstepRunner:
//   A. publish the outputs that depend on its state alone (e.g. the vehicle's position);
//   B. wait until every input holds the sample stamped for t: for a producer with period
//      P that is its step floor(t / P) (zero-order hold), for every vehicle;
//   C. compute the step from exactly those samples, publish the results, advance the state.
// Nothing else orders the participants: a step happens as soon as its inputs exist, so
// the result does not depend on arrival order, thread timing or load, and there is no
// central barrier. The same runner drives a participant over DDS or in one process.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "cosim/sim_time.hpp"

namespace cosim {

/// Where a participant's samples of type T go (a DDS writer, or the in-process bus).
template <class T>
class Sink {
 public:
  virtual ~Sink() = default;
  virtual void write(const T& sample) = 0;
};

/// A run's vehicle ids by number, in the scenario's order. Producers write their vehicles
/// in that order, so the one after the last found is tried before the index: a sample's
/// vehicle is found without a lookup nearly always (a fleet's batch holds every vehicle).
class VehicleIndex {
 public:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  explicit VehicleIndex(const std::vector<std::string>& ids) : ids_(ids) {
    for (std::size_t i = 0; i < ids_.size(); ++i) index_.emplace(ids_[i], i);
  }
  /// The number of vehicle `id`, or npos for an id that is not one of the run's.
  std::size_t find(std::string_view id) {
    std::size_t i = next_ < ids_.size() ? next_ : 0;
    if (ids_.empty() || ids_[i] != id) {
      const auto it = index_.find(id);
      if (it == index_.end()) return npos;
      i = it->second;
    }
    next_ = i + 1;
    return i;
  }
  std::size_t size() const { return ids_.size(); }
  const std::string& id(std::size_t i) const { return ids_[i]; }
  /// The vehicles' numbers in the order of their ids.
  std::vector<std::size_t> by_id() const {
    std::vector<std::size_t> numbers;
    for (const auto& entry : index_) numbers.push_back(entry.second);
    return numbers;
  }

 private:
  std::vector<std::string> ids_;
  std::map<std::string, std::size_t, std::less<>> index_;
  std::size_t next_ = 0;  ///< the vehicle after the last one found
};

/// Samples of one input topic, held per vehicle and step until the step that needs them
/// has run. Filled by the transport, read by the participant.
template <class T>
class InputPort {
 public:
  /// `consumer_period_ns`: the reading participant's period (0: the producer's), which
  /// tells which producer steps it needs.
  InputPort(std::string topic, SimTimeNs producer_period_ns,
            const std::vector<std::string>& vehicle_ids, SimTimeNs consumer_period_ns = 0)
      : topic_(std::move(topic)),
        producer_period_ns_(producer_period_ns),
        consumer_period_ns_(consumer_period_ns > 0 ? consumer_period_ns : producer_period_ns),
        vehicles_(vehicle_ids) {
    samples_.resize(vehicle_ids.size());
  }

  const std::string& topic() const { return topic_; }
  /// A check of the sample's content beyond its stamp (e.g. how many values it carries):
  /// "" when usable, else why it is refused. None by default.
  std::function<std::string(const T&)> check;
  SimTimeNs producer_period_ns() const { return producer_period_ns_; }

  /// How far ahead of the steps still needed a sample may be (a producer leads by at most
  /// its bounded history; anything beyond is not a sample of this run's present).
  static constexpr Step kMaxLeadSteps = 1 << 20;

  /// Stores a sample; "" when accepted, else why it was refused (nothing is stored): an
  /// unknown vehicle; a step already received, or one that was needed and is done (a stamp
  /// in the past); a step far in the future. Arrival order does not matter. A step that no
  /// consumer step needs (a faster producer's intermediate steps) is accepted and dropped.
  std::string deliver(std::string_view vehicle_id, Step step, const T& sample) {
    if (check) {
      std::string problem = check(sample);
      if (!problem.empty()) return problem;
    }
    const std::size_t vehicle = vehicles_.find(vehicle_id);
    if (vehicle == VehicleIndex::npos)
      return "unknown vehicle id '" + std::string(vehicle_id) + "'";
    if (step < keep_from_) {
      if (!needed(step)) return {};
      return "step " + std::to_string(step) + " for " + std::string(vehicle_id) +
             " is in the past (steps before " + std::to_string(keep_from_) + " are done)";
    }
    if (step > keep_from_ + kMaxLeadSteps) {
      return "step " + std::to_string(step) + " is too far in the future (now at step " +
             std::to_string(keep_from_) + ")";
    }
    if (!samples_[vehicle].emplace(step, sample).second) {
      return "step " + std::to_string(step) + " for " + std::string(vehicle_id) +
             " was already received";
    }
    return {};
  }

  /// Whether some consumer step reads producer step `step` (zero-order hold).
  bool needed(Step step) const {
    SimTimeNs from_ns = 0;
    if (step < 0 || __builtin_mul_overflow(step, producer_period_ns_, &from_ns) ||
        from_ns > std::numeric_limits<SimTimeNs>::max() - producer_period_ns_ - consumer_period_ns_) {
      return false;  // not a step of any run
    }
    const SimTimeNs first_consumer_ns =
        (from_ns + consumer_period_ns_ - 1) / consumer_period_ns_ * consumer_period_ns_;
    return first_consumer_ns < from_ns + producer_period_ns_;
  }

  /// The sample that holds at `time_ns` for vehicle number `vehicle`, or nullptr.
  const T* at(std::size_t vehicle, SimTimeNs time_ns) const {
    const auto& by_step = samples_[vehicle];
    auto it = by_step.find(held_step(time_ns, producer_period_ns_));
    return it == by_step.end() ? nullptr : &it->second;
  }

  /// Drops what no step from `time_ns` on can need.
  void release_before(SimTimeNs time_ns) {
    keep_from_ = std::max(keep_from_, held_step(time_ns, producer_period_ns_));
    scanned_time_ns_ = -1;  // what missing_at found present may be gone
    for (auto& by_step : samples_) by_step.erase(by_step.begin(), by_step.lower_bound(keep_from_));
  }

  /// Names the first vehicle whose sample for `time_ns` is missing ("" when none is), as
  /// "TOPIC step N for VEHICLE".
  /// Asked again for the same instant, it goes on from the first vehicle that was missing
  /// (samples are only dropped for earlier steps), so waiting for N vehicles costs O(N)
  /// per step, not O(N) per arriving sample.
  std::string missing_at(SimTimeNs time_ns, const std::vector<std::string>& vehicle_ids) const {
    if (time_ns != scanned_time_ns_) {
      scanned_time_ns_ = time_ns;
      present_ = 0;
    }
    for (; present_ < samples_.size(); ++present_) {
      if (at(present_, time_ns) == nullptr) {
        return topic_ + " step " + std::to_string(held_step(time_ns, producer_period_ns_)) +
               " for " + vehicle_ids[present_];
      }
    }
    return {};
  }

 private:
  std::string topic_;
  SimTimeNs producer_period_ns_;
  std::vector<std::map<Step, T>> samples_;
  SimTimeNs consumer_period_ns_;
  VehicleIndex vehicles_;
  Step keep_from_ = 0;  ///< steps before this one can no longer be needed
  // missing_at's progress: vehicles [0, present_) hold their sample for scanned_time_ns_.
  mutable SimTimeNs scanned_time_ns_ = -1;
  mutable std::size_t present_ = 0;
};

enum class StepResult { running, finished };

/// A model hosted in lockstep. Implementations live beside each model in services/.
class SteppedParticipant {
 public:
  virtual ~SteppedParticipant() = default;
  virtual const std::string& role() const = 0;
  virtual const std::string& name() const = 0;
  virtual SimTimeNs period_ns() const = 0;
  /// Phase A of step n (default: nothing, for models whose every output needs inputs).
  virtual void publish_state_outputs(Step /*n*/, SimTimeNs /*time_ns*/) {}
  /// Between A and C: publishes the outputs of step n whose inputs are all present (those
  /// that depend on some inputs only); true if it published any. Default: nothing.
  virtual bool publish_ready_outputs(Step /*n*/, SimTimeNs /*time_ns*/) { return false; }
  /// Phase B: "" when every input for time_ns is present, else what is missing.
  virtual std::string missing_inputs(SimTimeNs time_ns) const = 0;
  /// Phase C of step n. `finished` asks to end the run at this step.
  virtual StepResult step(Step n, SimTimeNs time_ns) = 0;
};

/// Advances one participant as far as its inputs allow.
class LockstepRunner {
 public:
  /// `last_step`: the participant's final step (from the end time of the scenario).
  LockstepRunner(SteppedParticipant& participant, Step last_step);

  enum class Progress { advanced, blocked, done };
  /// Runs phases until blocked on inputs or done; says whether anything happened.
  /// Steps from `step_limit` on are not begun (used to pace against the wall clock).
  Progress advance(Step step_limit = std::numeric_limits<Step>::max());

  bool done() const { return done_; }
  bool finished_early() const { return finished_early_; }
  Step next_step() const { return next_step_; }
  /// The last completed step, or -1.
  Step last_completed_step() const { return next_step_ - 1; }
  SimTimeNs time_of(Step n) const { return n * participant_.period_ns(); }
  /// What the participant is waiting for ("" when not waiting).
  std::string waiting_for() const;
  SteppedParticipant& participant() { return participant_; }

 private:
  SteppedParticipant& participant_;
  Step last_step_;
  Step next_step_ = 0;
  bool state_outputs_published_ = false;
  bool done_ = false;
  bool finished_early_ = false;
};

/// What a participant waits for, parsed from InputPort::missing_at's text.
struct Wait {
  std::string topic;  ///< "" when not waiting
  Step step = -1;
};
Wait parse_wait(const std::string& missing);

/// The last step of a participant with `period_ns` in a run that may last `max_time_ns`.
constexpr Step last_step_for(SimTimeNs max_time_ns, SimTimeNs period_ns) {
  return max_time_ns / period_ns;
}

}  // namespace cosim
