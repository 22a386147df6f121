#pragma once
// The lockstep host: runs one SteppedParticipant as a DDS participant. It owns the DDS
// entities, admits itself to the run (match, READY, wait for START), drives the
// LockstepRunner as inputs arrive, reports progress, and leaves on STOP with every sample
// it wrote acknowledged.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "cosim/component_participant.hpp"
#include "cosim/dds.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topology.hpp"

namespace cosim {

struct HostOptions {
  int domain_id = 0;
  std::string run_id;
  double realtime_factor = 0.0;  ///< 0: as fast as possible; 1: one sim second per second
  /// The DDS-Security folder it joins with, under its participant name (disabled: none).
  SecurityConfig security;
  /// Meet the run in DDS's default partition instead of the one named by the run id
  /// (`--default-partition`: the run keeps participants written before partitions).
  bool default_partition = false;
};

/// Exit codes shared by the services and the launcher.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,
  kExitUsage = 2,    ///< bad command line or scenario
  kExitTimeout = 3,  ///< a step or the admission timed out
  kExitAborted = 4,  ///< the orchestrator aborted the run
  kExitRefused = 5,  ///< the orchestrator did not admit this participant (role taken)
  kExitInterrupted = 130,
};

/// Set by SIGINT/SIGTERM; every wait in the host returns within a short slice to see it.
std::atomic<bool>& interrupt_requested();
void install_interrupt_handlers();

/// A participant's side of the run control: its status out, the orchestrator's commands in.
class ControlChannel {
 public:
  ControlChannel(DdsParticipant& dds, std::string run_id, std::string role, std::string name);

  void publish(ParticipantState state, Step last_step = -1, SimTimeNs last_time_ns = -1,
               const std::string& message = {}, const Wait& waiting = {},
               const std::string& matched = {});
  /// Takes the commands that arrived (of this run only, and once START is taken, from the
  /// participant that sent it only; a second START that changes who takes part is refused).
  /// An orchestrator lost after START and before STOP (it left, or its DDS lease expired)
  /// counts as an ABORT naming it.
  void poll();
  void attach(WaitSet& waitset) { waitset.attach(*commands_); }
  /// The step period reported in every status from now on.
  void set_period(SimTimeNs period_ns) { period_ns_ = period_ns; }
  /// Waits (5 s at most unless told) until the orchestrator acknowledged the last status;
  /// false if it did not (it may have gone, or missed the final state).
  bool flush(std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    return status_->wait_for_acknowledgments(timeout);
  }
  /// The run_control reader's matched participants, for ParticipantStatus.matched: the
  /// orchestrator starts the run only once START can reach this participant.
  std::pair<std::string, std::map<std::string, int>> command_matches() const {
    return {commands_->topic(), commands_->matched_participants()};
  }

  bool started() const { return started_; }
  /// Whether a sample's writer belongs to an admitted participant (all do before START).
  bool admits(const SampleOrigin& origin) const;
  /// admits(), and a writer refused on `topic` is logged once per participant.
  bool admit(const std::string& topic, const SampleOrigin& origin);
  /// Whether this participant itself was admitted by START.
  bool admitted_self(const std::string& own_guid_prefix) const;
  bool stop_requested() const { return stop_; }
  bool aborted() const { return abort_; }
  SimTimeNs final_time_ns() const { return final_time_ns_; }
  const std::string& abort_reason() const { return abort_reason_; }
  /// Whether the abort is the orchestrator's loss rather than its ABORT.
  bool orchestrator_lost() const { return orchestrator_lost_; }
  /// ABORT: the instant through which every stepped participant had reported its steps
  /// complete (-1: none, or an orchestrator that does not say): what the recording waits
  /// for before it closes.
  SimTimeNs abort_completed_ns() const { return abort_completed_ns_; }

 private:
  std::string run_id_, role_, name_;
  std::unique_ptr<DdsWriter<ParticipantStatus>> status_;
  std::unique_ptr<DdsReader<RunControl>> commands_;
  bool started_ = false;
  bool stop_ = false;
  bool abort_ = false;
  SimTimeNs final_time_ns_ = -1;
  std::string abort_reason_;
  SimTimeNs abort_completed_ns_ = -1;
  std::vector<std::string> admitted_;      ///< GUID prefixes from START
  /// The same as bytes, compared with each sample's writer without making text of it.
  std::vector<std::array<std::uint8_t, 12>> admitted_prefixes_;
  std::string orchestrator_;               ///< whose START was taken: its commands only
  int matched_commanders_ = -1;            ///< run_control writers matched at the last poll
  bool orchestrator_lost_ = false;
  std::set<std::string> ignored_;          ///< participants whose commands were ignored
  bool restart_refused_ = false;           ///< a second START with other participants came
  std::set<std::string> refused_writers_;  ///< participants already reported as not admitted
  SimTimeNs period_ns_ = 0;
};

class ParticipantHost {
 public:
  ParticipantHost(const Scenario& scenario, HostOptions options, std::string role,
                  std::string name);
  ~ParticipantHost();

  /// A step-data writer for T, counted against the readers the topology expects; on the
  /// batched topic with `network.samples: batched`. An output only the logger reads is held
  /// until the step's other outputs are out (HeldWriter); one the logger records in blocks
  /// (recorded_in_blocks) also goes to `<topic>_record` (RecordingWriter).
  template <class T>
  Sink<T>& output() {
    return output<T>(TopicTraits<T>::topic);
  }
  /// The same on `topic` (a second motor's `<motor>_state`), batched on its batch topic.
  template <class T>
  Sink<T>& output(const std::string& topic) {
    if (scenario_.network.batched()) {
      return add_output<T>(
          std::make_unique<BatchingWriter<T>>(dds_.writer<typename TopicTraits<T>::Batch>(
              QosKind::step_batch, batch_topic_name(topic))));
    }
    if constexpr (has_batch_v<T>) {
      if (recorded_in_blocks(scenario_, topic)) {
        const std::string blocks = record_topic_name(topic);
        auto writer = std::make_unique<RecordingWriter<T>>(
            dds_.writer<T>(QosKind::step_data, topic),
            dds_.writer<typename TopicTraits<T>::Batch>(QosKind::step_record, blocks));
        expected_.push_back({&writer->block_base(), nullptr,
                             static_cast<int>(topology_readers(scenario_, blocks).size())});
        return add_output<T>(std::move(writer));
      }
    }
    return add_output<T>(
        std::make_unique<DeferringWriter<T>>(dds_.writer<T>(QosKind::step_data, topic)));
  }

  /// A step-data writer of SignalSample on `topic` (a component of a registered kind),
  /// always one sample per vehicle.
  Sink<SignalSample>& signal_output(const std::string& topic) {
    return add_output<SignalSample>(std::make_unique<DeferringWriter<SignalSample>>(
        dds_.writer<SignalSample>(QosKind::step_data, topic)));
  }

  /// Feeds `port` from a step-data reader (of batches with `network.samples: batched`,
  /// for the types that have them); samples that fail validation are rejected with one log
  /// line naming topic, writer and reason.
  template <class T>
  void input(InputPort<T>& port) {
    auto to_port = [this, &port](const T& sample, const SampleOrigin& origin,
                                 const std::string& topic) {
      deliver(port, sample, origin, topic);
    };
    if constexpr (has_batch_v<T>) {
      if (scenario_.network.batched()) {
        add_input<typename TopicTraits<T>::Batch>(batch_topic_name(port.topic()), to_port);
        return;
      }
    }
    add_input<T>(port.topic(), to_port);
  }

  /// Feeds the ports a participant hands out through InputHub (cosim/component_participant.hpp).
  class Inputs final : public InputHub {
   public:
    explicit Inputs(ParticipantHost& host) : host_(host) {}
    void add(InputPort<VehicleKinematics>& port) override { host_.input(port); }
    void add(InputPort<VehicleState>& port) override { host_.input(port); }
    void add(InputPort<MotorState>& port) override { host_.input(port); }
    void add(InputPort<TerrainState>& port) override { host_.input(port); }
    void add(InputPort<SignalSample>& port) override { host_.input(port); }

   private:
    ParticipantHost& host_;
  };

  /// Runs the participant to the end of the run; returns the process exit code.
  int run(SteppedParticipant& participant);

  /// Why a step sample is unusable ("" if it is fine).
  template <class T>
  static std::string validate_step_sample(const T& sample, SimTimeNs producer_period_ns);

 private:
  struct Expectation {
    WriterBase* writer;
    ReaderBase* reader;
    int count;
  };
  /// Logs a rejected sample (one line: topic, writer, why) and, with faults.bad_sample:
  /// abort, keeps the first as the reason to end the run.
  void reject(const std::string& topic, const SampleOrigin& origin, const std::string& why);
  template <class T, class Writer>
  Sink<T>& add_output(std::unique_ptr<Writer> writer) {
    const std::vector<std::string> readers = topology_readers(scenario_, writer->base().topic());
    expected_.push_back({&writer->base(), nullptr, static_cast<int>(readers.size())});
    Sink<T>* sink = writer.get();
    // Read by the logger only: nobody steps on it.
    if (readers == std::vector<std::string>{scenario_.logger.name}) {
      auto held = std::make_unique<HeldWriter<T, Writer>>(std::move(writer));
      sink = held.get();
      held_.push_back(held.get());
      writers_.push_back(std::move(held));
    } else {
      prompt_.push_back(writer.get());
      writers_.push_back(std::move(writer));
    }
    return *sink;
  }
  /// A reader of W (step samples, or their batches) whose step samples go to `on_sample`;
  /// steps are taken on the receive thread that delivered their last input (step_now).
  template <class W, class OnSample>
  void add_input(const std::string& topic, OnSample on_sample) {
    auto reader = dds_.reader<W>(step_kind<W>, topic);
    DdsReader<W>* raw = reader.get();
    auto& in = *inputs_.emplace_back(std::make_unique<Input>());
    reader->on_data_available([this, &in] {
      in.ready.store(true);
      stepper_.request();
    });
    expected_.push_back({nullptr, raw, 1});
    in.drain = [raw, on_sample] {
      raw->take_items([&](const auto& sample, const SampleOrigin& origin) {
        on_sample(sample, origin, raw->topic());
      });
    };
    readers_.push_back(std::move(reader));
  }
  template <class T>
  void deliver(InputPort<T>& port, const T& sample, const SampleOrigin& origin,
               const std::string& topic) {
    if (!control_.admit(topic, origin)) return;
    std::string why = validate_step_sample(sample, port.producer_period_ns());
    if (why.empty())
      why = port.deliver(sample.vehicle_id().c_str(), static_cast<Step>(sample.step()), sample);
    if (!why.empty()) reject(topic, origin, why);
  }
  void drain_inputs();
  /// Takes the inputs and advances as far as they allow; run by stepper_. An exception of
  /// the participant's model becomes failure_.
  void step_now();
  void step_inputs();
  bool writes_pending() const;
  /// Writes what found no room, waiting for it (back-pressure from a slow reader).
  void write_pending();
  Step step_limit() const;
  std::string unmatched() const;
  std::string matched_now() const;
  bool wait_admitted();
  void flush_writers(std::chrono::milliseconds timeout = std::chrono::seconds(5));

  Scenario scenario_;
  HostOptions options_;
  std::string role_;
  std::string name_;
  DdsParticipant dds_;
  WaitSet waitset_;
  // Stepping, shared by the main thread and the receive threads (under stepper_.mutex()).
  Coalescer stepper_{[this] { step_now(); }, [this] { waitset_.wake(); }};
  LockstepRunner* runner_ = nullptr;  ///< set while the run steps
  std::chrono::steady_clock::time_point wall_start_, last_progress_;
  long waits_for_room_ = 0;  ///< how often stepping held for a slow reader
  std::vector<std::unique_ptr<DeferringBase>> writers_;
  std::vector<DeferringBase*> prompt_;  ///< writers_ read by participants: sealed per advance
  std::vector<DeferringBase*> held_;    ///< writers_ read by the logger only (HeldWriter)
  struct Input {
    std::function<void()> drain;    ///< takes what the reader holds into the port
    std::atomic<bool> ready{true};  ///< the reader may hold samples not taken yet
  };
  /// Declared before readers_, so destroyed after them: a reader's data callback, which
  /// may run until its reader is deleted, writes into its Input.
  std::vector<std::unique_ptr<Input>> inputs_;
  std::vector<std::unique_ptr<ReaderBase>> readers_;
  std::vector<Expectation> expected_;
  ControlChannel control_;
  std::string bad_sample_;  ///< the first rejected sample, when the scenario aborts on one
  std::string failure_;     ///< what the participant's model threw (under stepper_.mutex())
};

template <class T>
std::string ParticipantHost::validate_step_sample(const T& sample, SimTimeNs producer_period_ns) {
  return cosim::validate_step_sample(sample, producer_period_ns);
}

}  // namespace cosim
