#pragma once
// Replay: a recorded participant stands in for a live one. It publishes the recorded
// samples of its topic step by step, in lockstep: step n is published only once the
// inputs the live participant would have needed for step n exist, so the run's order of
// events is the live run's and the consumers see exactly the recorded values.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/recording.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"

namespace cosim {

/// One row of a topic table (columns as Recording::columns gives them) as a sample.
template <class T>
T sample_from_row(const std::vector<std::string>& columns, const std::vector<CellValue>& row) {
  auto value = [&](const char* column) -> const CellValue& {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c] == column) return row[c];
    }
    throw RecordingError(std::string(TopicTraits<T>::topic) + ": no column " + column);
  };
  T sample;
  sample.step(static_cast<std::uint64_t>(std::get<std::int64_t>(value("step"))));
  sample.sim_time_ns(std::get<std::int64_t>(value("sim_time_ns")));
  sample.vehicle_id(std::get<std::string>(value("vehicle_id")));
  TopicTraits<T>::fields(
      sample, [&](const char* column, double& field) { field = std::get<double>(value(column)); });
  return sample;
}

/// Calls `on_sample` for every recorded sample of topic T (table `table`: by default T's
/// own topic), in (step, vehicle) order.
template <class T, class F>
void for_each_recorded(const Recording& recording, F&& on_sample,
                       const std::string& table = TopicTraits<T>::topic) {
  const std::vector<std::string> columns = recording.columns(table);
  recording.for_each_row(table, [&](const std::vector<CellValue>& row) {
    on_sample(sample_from_row<T>(columns, row));
  });
}

/// Every recorded sample of topic T, by vehicle and step.
template <class T>
class RecordedTopic {
 public:
  RecordedTopic(const Recording& recording, const std::vector<std::string>& vehicle_ids,
                const std::string& table = TopicTraits<T>::topic)
      : path_(recording.path()), period_ns_(recording.topic(table).period_ns) {
    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < vehicle_ids.size(); ++i) index[vehicle_ids[i]] = i;
    samples_.resize(vehicle_ids.size());
    for_each_recorded<T>(
        recording,
        [&](const T& sample) {
          auto it = index.find(sample.vehicle_id().c_str());
          if (it != index.end()) samples_[it->second][static_cast<Step>(sample.step())] = sample;
        },
        table);
  }

  SimTimeNs period_ns() const { return period_ns_; }
  const T* find(std::size_t vehicle, Step step) const {
    auto it = samples_[vehicle].find(step);
    return it == samples_[vehicle].end() ? nullptr : &it->second;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  SimTimeNs period_ns_;
  std::vector<std::map<Step, T>> samples_;
};

/// Plays role `role` from a recording: publishes topic Output, gated by input topic Gate.
template <class Output, class Gate>
class ReplayParticipant final : public SteppedParticipant {
 public:
  /// `table`: the recorded topic it plays (by default Output's own).
  ReplayParticipant(std::string role, std::string name, const std::string& recording_path,
                    SimTimeNs period_ns, SimTimeNs gate_period_ns,
                    const std::vector<std::string>& vehicle_ids, Sink<Output>& out,
                    const std::string& table = TopicTraits<Output>::topic)
      : gate(TopicTraits<Gate>::topic, gate_period_ns, vehicle_ids, period_ns),
        role_(std::move(role)),
        name_(std::move(name)),
        table_(table),
        vehicle_ids_(vehicle_ids),
        recorded_(Recording(recording_path), vehicle_ids, table),
        out_(out) {
    if (recorded_.period_ns() != period_ns) {
      throw RecordingError(recording_path + ": " + table_ + " was recorded every " +
                           std::to_string(recorded_.period_ns()) + " ns, but the scenario's " +
                           role_ + " period is " + std::to_string(period_ns) + " ns");
    }
    period_ns_ = period_ns;
  }

  const std::string& role() const override { return role_; }
  const std::string& name() const override { return name_; }
  SimTimeNs period_ns() const override { return period_ns_; }
  std::string missing_inputs(SimTimeNs time_ns) const override {
    return gate.missing_at(time_ns, vehicle_ids_);
  }
  StepResult step(Step n, SimTimeNs time_ns) override {
    for (std::size_t i = 0; i < vehicle_ids_.size(); ++i) {
      const Output* sample = recorded_.find(i, n);
      if (sample == nullptr) {
        throw RecordingError("replay of " + table_ + " from " + recorded_.path() + ": step " +
                             std::to_string(n) + " for " + vehicle_ids_[i] +
                             " is not in the recording");
      }
      out_.write(*sample);
    }
    gate.release_before(time_ns + period_ns_);
    return StepResult::running;
  }

  InputPort<Gate> gate;

 private:
  std::string role_;
  std::string name_;
  std::string table_;
  std::vector<std::string> vehicle_ids_;
  RecordedTopic<Output> recorded_;
  SimTimeNs period_ns_ = 0;
  Sink<Output>& out_;
};

/// A role fed by vehicle_kinematics (motor, terrain), played live by `Live` or replayed
/// from its recording; `kinematics` is set to the port the host must feed.
template <class Live, class Output>
std::unique_ptr<SteppedParticipant> make_kinematics_driven(
    const Scenario& scenario, const ParticipantConfig& config, const std::string& role,
    SimTimeNs period_ns, Sink<Output>& out, InputPort<VehicleKinematics>*& kinematics) {
  if (config.implementation == Implementation::replay) {
    auto replay = std::make_unique<ReplayParticipant<Output, VehicleKinematics>>(
        role, config.name, config.replay_path, period_ns, scenario.period_of("vehicle"),
        scenario.vehicle_ids, out);
    kinematics = &replay->gate;
    return replay;
  }
  auto live = std::make_unique<Live>(scenario, out);
  kinematics = &live->kinematics;
  return live;
}

}  // namespace cosim
