#include "cosim/in_process.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "cosim/component_participant.hpp"
#include "cosim/host.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/recorder.hpp"
#include "cosim/step_times.hpp"
#include "motor/motor_kind.hpp"
#include "motor/motor_participant.hpp"
#include "terrain/terrain_participant.hpp"
#include "vehicle/vehicle_kind.hpp"
#include "vehicle/vehicle_participant.hpp"

namespace cosim {
namespace {

/// A topic in memory: a write delivers to every subscribed port and to the recorder.
template <class T>
class LocalTopic final : public Sink<T> {
 public:
  /// `table`: the recorder's table of the topic.
  LocalTopic(std::string topic, Recorder* recorder)
      : topic_(std::move(topic)),
        recorder_(recorder),
        table_(recorder ? recorder->table_of(topic_) : 0) {}
  const std::string& topic() const { return topic_; }
  void subscribe(InputPort<T>& port) { ports_.push_back(&port); }
  void write(const T& sample) override {
    for (InputPort<T>* port : ports_) {
      port->deliver(sample.vehicle_id().c_str(), static_cast<Step>(sample.step()), sample);
    }
    if (recorder_ != nullptr) recorder_->record(table_, sample);
  }

 private:
  std::string topic_;
  Recorder* recorder_;
  std::size_t table_;
  std::vector<InputPort<T>*> ports_;
};

/// The in-memory topics of one type, by name.
template <class T>
class LocalTopics {
 public:
  explicit LocalTopics(Recorder* recorder) : recorder_(recorder) {}
  LocalTopic<T>& operator[](const std::string& topic) {
    auto& slot = topics_[topic];
    if (!slot) slot = std::make_unique<LocalTopic<T>>(topic, recorder_);
    return *slot;
  }
  /// Subscribes `port` to its topic, which must exist.
  void subscribe(InputPort<T>& port) { topics_.at(port.topic())->subscribe(port); }

 private:
  Recorder* recorder_;
  std::map<std::string, std::unique_ptr<LocalTopic<T>>> topics_;
};

/// Every topic of the run in memory; participants subscribe their ports here.
class LocalBus final : public InputHub {
 public:
  explicit LocalBus(Recorder* recorder)
      : kinematics(recorder),
        vehicle_states(recorder),
        motor_states(recorder),
        terrain_states(recorder),
        signals(recorder) {}
  void add(InputPort<VehicleKinematics>& port) override { kinematics.subscribe(port); }
  void add(InputPort<VehicleState>& port) override { vehicle_states.subscribe(port); }
  void add(InputPort<MotorState>& port) override { motor_states.subscribe(port); }
  void add(InputPort<TerrainState>& port) override { terrain_states.subscribe(port); }
  void add(InputPort<SignalSample>& port) override { signals.subscribe(port); }

  LocalTopics<VehicleKinematics> kinematics;
  LocalTopics<VehicleState> vehicle_states;
  LocalTopics<MotorState> motor_states;
  LocalTopics<TerrainState> terrain_states;
  LocalTopics<SignalSample> signals;
};

}  // namespace

SimTimeNs run_in_process(const Scenario& scenario, const std::string& db_path,
                         double realtime_factor,
                         const std::function<void(SimTimeNs)>& on_progress) {
  std::unique_ptr<Recorder> recorder;
  if (scenario.logger.enabled)
    recorder = std::make_unique<Recorder>(db_path, scenario, "in-process");
  // Every topic first, then who reads what.
  LocalBus bus(recorder.get());
  for (const TopicPlan& plan : scenario.structure.topics())
    if (plan.type_name.empty()) bus.signals[plan.topic];
  // The paper's participants, when the scenario has the vehicle (the motors and the
  // terrain come with it).
  std::unique_ptr<VehicleParticipant> vehicle;
  std::vector<std::unique_ptr<SteppedParticipant>> paper;
  if (scenario.first_of_kind("vehicle") != nullptr) {
    LocalTopic<VehicleKinematics>& kinematics =
        bus.kinematics[TopicTraits<VehicleKinematics>::topic];
    LocalTopic<VehicleState>& vehicle_state = bus.vehicle_states[TopicTraits<VehicleState>::topic];
    LocalTopic<TerrainState>& terrain_state = bus.terrain_states[TopicTraits<TerrainState>::topic];
    for (const MotorConfig* m : motors(scenario)) bus.motor_states[m->state_topic()];
    vehicle = std::make_unique<VehicleParticipant>(scenario, kinematics, vehicle_state);
    for (const MotorConfig* m : cosim::motors(scenario)) {
      InputPort<VehicleKinematics>* motor_kinematics = nullptr;
      const std::string supply_topic = motor_supply_topic(scenario, *m);
      paper.push_back(make_motor_participant(
          scenario, *m, bus.motor_states[m->state_topic()], motor_kinematics,
          supply_topic.empty() ? nullptr : &bus.signals[supply_topic], &bus));
      kinematics.subscribe(*motor_kinematics);
    }
    InputPort<VehicleKinematics>* terrain_kinematics = nullptr;
    paper.push_back(make_terrain_participant(scenario, terrain_state, terrain_kinematics));
    kinematics.subscribe(*terrain_kinematics);
    for (auto& port : vehicle->motors) bus.motor_states.subscribe(*port);
    terrain_state.subscribe(vehicle->terrain);
  }

  // The components of registered kinds.
  std::vector<std::unique_ptr<ComponentParticipant>> components;
  for (const ComponentConfig& c : scenario.components) {
    if (!c.setup->make_model) continue;  // a kind with a participant of its own (above)
    std::vector<Sink<SignalSample>*> sinks;
    for (const TopicSpec& topic : scenario.structure.topics_of(*scenario.structure.find(c.name)))
      sinks.push_back(&bus.signals[topic.name]);
    components.push_back(std::make_unique<ComponentParticipant>(scenario, c, sinks));
  }
  for (auto& c : components) c->attach_inputs(bus);
  // Opt-in per-step wall-clock record for the benchmark (COSIM_STEP_TIMES=FILE), of the
  // vehicle, else of the component named vehicle, else of the first (as distributed).
  SteppedParticipant* first = vehicle ? static_cast<SteppedParticipant*>(vehicle.get())
                                      : components.front().get();
  for (auto& c : components)
    if (!vehicle && c->name() == "vehicle") first = c.get();
  StepTimes timed(*first, last_step_for(scenario.end.max_time_ns, first->period_ns()));
  std::vector<SteppedParticipant*> participants{&timed.participant()};
  for (auto& p : paper) participants.push_back(p.get());
  for (auto& c : components)
    if (c.get() != first) participants.push_back(c.get());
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
  try {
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
  } catch (const std::exception& e) {
    // A model that failed ends the run; the recording keeps every step all participants
    // completed, and says why it ended.
    if (recorder) {
      SimTimeNs through = std::numeric_limits<SimTimeNs>::max();
      for (const LockstepRunner& r : runners)
        through = std::min(through, r.time_of(r.last_completed_step()));
      recorder->finish(through, std::string("failed: ") + e.what());
    }
    throw;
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
