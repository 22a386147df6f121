#include "cosim/in_process.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <vector>

#include "cosim/component_participant.hpp"
#include "cosim/host.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/recorder.hpp"
#include "cosim/step_times.hpp"
#include "motor/motor_participant.hpp"
#include "terrain/terrain_participant.hpp"
#include "vehicle/vehicle_participant.hpp"

namespace cosim {
namespace {

/// A topic in memory: a write delivers to every subscribed port and to the recorder.
template <class T>
class LocalTopic final : public Sink<T> {
 public:
  /// `table`: the recorder's table of the topic (for types whose topic the structure names).
  explicit LocalTopic(Recorder* recorder, std::size_t table = 0)
      : recorder_(recorder), table_(table) {}
  void subscribe(InputPort<T>& port) { ports_.push_back(&port); }
  void write(const T& sample) override {
    for (InputPort<T>* port : ports_) {
      port->deliver(sample.vehicle_id().c_str(), static_cast<Step>(sample.step()), sample);
    }
    if (recorder_ == nullptr) return;
    if constexpr (std::is_same_v<T, SignalSample>) {
      recorder_->record(table_, sample);
    } else {
      recorder_->record(sample);
    }
  }

 private:
  Recorder* recorder_;
  std::size_t table_;
  std::vector<InputPort<T>*> ports_;
};

/// The in-memory topics, where component participants subscribe their ports.
class LocalBus final : public InputHub {
 public:
  LocalBus(LocalTopic<VehicleKinematics>& kinematics, LocalTopic<VehicleState>& vehicle_state,
           LocalTopic<MotorState>& motor_state, LocalTopic<TerrainState>& terrain_state)
      : kinematics_(kinematics),
        vehicle_state_(vehicle_state),
        motor_state_(motor_state),
        terrain_state_(terrain_state) {}
  LocalTopic<SignalSample>& signal_topic(const std::string& topic, Recorder* recorder) {
    auto& slot = signals_[topic];
    if (!slot)
      slot = std::make_unique<LocalTopic<SignalSample>>(recorder,
                                                        recorder ? recorder->table_of(topic) : 0);
    return *slot;
  }
  void add(InputPort<VehicleKinematics>& port) override { kinematics_.subscribe(port); }
  void add(InputPort<VehicleState>& port) override { vehicle_state_.subscribe(port); }
  void add(InputPort<MotorState>& port) override { motor_state_.subscribe(port); }
  void add(InputPort<TerrainState>& port) override { terrain_state_.subscribe(port); }
  void add(InputPort<SignalSample>& port) override { signals_.at(port.topic())->subscribe(port); }

 private:
  LocalTopic<VehicleKinematics>& kinematics_;
  LocalTopic<VehicleState>& vehicle_state_;
  LocalTopic<MotorState>& motor_state_;
  LocalTopic<TerrainState>& terrain_state_;
  std::map<std::string, std::unique_ptr<LocalTopic<SignalSample>>> signals_;
};

}  // namespace

SimTimeNs run_in_process(const Scenario& scenario, const std::string& db_path,
                         double realtime_factor,
                         const std::function<void(SimTimeNs)>& on_progress) {
  std::unique_ptr<Recorder> recorder;
  if (scenario.logger.enabled)
    recorder = std::make_unique<Recorder>(db_path, scenario, "in-process");
  LocalTopic<VehicleKinematics> kinematics(recorder.get());
  LocalTopic<VehicleState> vehicle_state(recorder.get());
  LocalTopic<MotorState> motor_state(recorder.get());
  LocalTopic<TerrainState> terrain_state(recorder.get());

  // Every topic first (the components' in the structure's order), then who reads what.
  LocalBus bus(kinematics, vehicle_state, motor_state, terrain_state);
  for (const TopicPlan& plan : scenario.structure.topics())
    if (plan.type_name.empty()) bus.signal_topic(plan.topic, recorder.get());
  const std::string supply_topic = motor_supply_topic(scenario);

  VehicleParticipant vehicle(scenario, kinematics, vehicle_state);
  InputPort<VehicleKinematics>* motor_kinematics = nullptr;
  InputPort<VehicleKinematics>* terrain_kinematics = nullptr;
  auto motor = make_motor_participant(
      scenario, motor_state, motor_kinematics,
      supply_topic.empty() ? nullptr : &bus.signal_topic(supply_topic, recorder.get()), &bus);
  auto terrain = make_terrain_participant(scenario, terrain_state, terrain_kinematics);
  kinematics.subscribe(*motor_kinematics);
  kinematics.subscribe(*terrain_kinematics);
  motor_state.subscribe(vehicle.motor);
  terrain_state.subscribe(vehicle.terrain);

  // Opt-in per-step wall-clock record for the benchmark (COSIM_STEP_TIMES=FILE).
  StepTimes timed(vehicle, last_step_for(scenario.end.max_time_ns, scenario.vehicle.period_ns));
  std::vector<SteppedParticipant*> participants{&timed.participant(), motor.get(), terrain.get()};
  // The components of registered kinds.
  std::vector<std::unique_ptr<ComponentParticipant>> components;
  for (const ComponentConfig& c : scenario.components) {
    std::vector<Sink<SignalSample>*> sinks;
    for (const TopicSpec& topic : scenario.structure.topics_of(*scenario.structure.find(c.name)))
      sinks.push_back(&bus.signal_topic(topic.name, recorder.get()));
    components.push_back(std::make_unique<ComponentParticipant>(scenario, c, sinks));
  }
  for (auto& c : components) {
    c->attach_inputs(bus);
    participants.push_back(c.get());
  }
  std::vector<LockstepRunner> runners;
  for (SteppedParticipant* p : participants) {
    runners.emplace_back(*p, last_step_for(scenario.end.max_time_ns, p->period_ns()));
  }

  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  auto ended_early = [&] {
    return std::any_of(runners.begin(), runners.end(),
                       [](const LockstepRunner& r) { return r.finished_early(); });
  };
  while (!ended_early() && !interrupt_requested()) {
    bool progressed = false;
    bool all_done = true;
    for (LockstepRunner& runner : runners) {
      Step limit = std::numeric_limits<Step>::max();
      if (realtime_factor > 0.0) {
        const double elapsed_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
        limit = static_cast<Step>(elapsed_s * realtime_factor * 1e9 /
                                  static_cast<double>(runner.participant().period_ns())) +
                1;
      }
      progressed = runner.advance(limit) == LockstepRunner::Progress::advanced || progressed;
      all_done = all_done && runner.done();
      if (runner.finished_early()) break;
    }
    if (all_done) break;
    if (on_progress) on_progress(runners.front().time_of(runners.front().last_completed_step()));
    if (!progressed) {
      if (realtime_factor > 0.0) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));  // pacing, not syncing
        continue;
      }
      std::string waits;
      for (LockstepRunner& r : runners) {
        if (!r.done())
          waits += " " + r.participant().name() + " waits for " + r.waiting_for() + ";";
      }
      throw std::runtime_error("deadlock:" + waits);
    }
  }

  // The run ends where a model ended it, else at the end time (each participant has then
  // computed every one of its steps up to it).
  SimTimeNs final_time_ns = scenario.end.max_time_ns;
  for (const LockstepRunner& r : runners) {
    if (r.finished_early()) final_time_ns = r.time_of(r.last_completed_step());
  }
  if (recorder) {
    recorder->finish(final_time_ns, interrupt_requested() ? "interrupted" : "completed");
  }
  return final_time_ns;
}

}  // namespace cosim
