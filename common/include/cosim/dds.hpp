#pragma once
// The project's one wrapper around Fast DDS: RAII participant, typed writers and readers
// with the project's QoS, and a wait set. Nothing outside this header and dds.cpp names a
// Fast DDS type, so the rest of the code base stays transport-agnostic.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/network.hpp"
#include "cosim/security.hpp"
#include "cosim/topics.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class Topic;
class DataWriter;
class DataReader;
class TopicDataType;
class WaitSet;
class GuardCondition;
}  // namespace eprosima::fastdds::dds

namespace cosim {
namespace fdds = eprosima::fastdds::dds;

/// QoS families of the project (docs/participants.md; configs/qos/cosim.xml holds them
/// for external participants).
enum class QosKind {
  step_data,    ///< RELIABLE, KEEP_ALL, VOLATILE: every step sample, with back-pressure
  step_batch,   ///< step_data for the unkeyed `<topic>_batch` topics (`network.samples: batched`)
  step_record,  ///< step_batch for the logger's blocks (`<topic>_record`), a shorter writer history
  status,       ///< RELIABLE, KEEP_LAST 1 per key, TRANSIENT_LOCAL: latest state for late joiners
};
inline bool is_step(QosKind kind) { return kind != QosKind::status; }
/// The QoS family of a step-data type W: a batch type's, or a per-vehicle sample's.
template <class W>
inline constexpr QosKind step_kind = is_batch_v<W> ? QosKind::step_batch : QosKind::step_data;

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Who wrote a sample: a printable GUID prefix, for diagnostics.
struct SampleOrigin {
  std::array<std::uint8_t, 16> writer_guid{};
  std::string writer() const;       ///< the GUID as text
  std::string participant() const;  ///< the writer's participant (GUID prefix) as 24 hex digits
};

class DdsParticipant;
using TypeFactory = fdds::TopicDataType* (*)();

/// Untyped writer; typed access through DdsWriter<T>.
class WriterBase {
 public:
  WriterBase(DdsParticipant& owner, const std::string& topic, TypeFactory make_type, QosKind kind);
  virtual ~WriterBase();
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  int matched_readers() const { return matched_.load(); }
  /// How many matched readers each participant (GUID prefix, 24 hex digits) has.
  std::map<std::string, int> matched_participants() const;
  /// Waits until every matched reader has acknowledged every sample written.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);
  const std::string& topic() const { return topic_; }

  /// How long a step-data write waits for a slow reader to make room before it fails.
  static constexpr std::chrono::seconds kBlockLimit{30};

 protected:
  /// Writes, waiting up to kBlockLimit while the history is full of unacknowledged samples.
  void write_raw(const void* sample);
  /// Writes, waiting until `deadline` for room; false (nothing written) when there was none.
  bool write_before(const void* sample, std::chrono::steady_clock::time_point deadline);
  /// Writes only if that need not wait: false (nothing written) while the history is full.
  /// For Fast DDS's receive threads, which must not wait: acknowledgements arrive on them.
  bool try_write_raw(const void* sample);

 private:
  class Listener;
  DdsParticipant& owner_;
  std::string topic_;
  std::unique_ptr<Listener> listener_;
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
  mutable std::mutex peers_mutex_;
  std::map<std::string, int> peers_;
};

template <class T>
class DdsWriter final : public WriterBase, public Sink<T> {
 public:
  DdsWriter(DdsParticipant& owner, const std::string& topic, QosKind kind);
  void write(const T& sample) override { write_raw(&sample); }
  bool try_write(const T& sample) { return try_write_raw(&sample); }
  bool write_before(const T& sample, std::chrono::steady_clock::time_point deadline) {
    return WriterBase::write_before(&sample, deadline);
  }
};

/// Untyped reader; typed access through DdsReader<T>.
class ReaderBase {
 public:
  ReaderBase(DdsParticipant& owner, const std::string& topic, TypeFactory make_type, QosKind kind);
  virtual ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  int matched_writers() const { return matched_.load(); }
  /// How many matched writers each participant (GUID prefix, 24 hex digits) has.
  std::map<std::string, int> matched_participants() const;
  const std::string& topic() const { return topic_; }
  /// Calls `callback` on Fast DDS's receive thread each time data arrives, which saves the
  /// wake-up of a thread blocked in a WaitSet. The callback must not block: it may run while
  /// Fast DDS holds this reader's lock, and acknowledgements arrive on the same thread.
  /// Set it before the reader matches; `nullptr` stops the calls.
  void on_data_available(std::function<void()> callback);

 protected:
  /// Calls `each` with every valid sample available now, taken in batches (loaned from
  /// Fast DDS, so a sample is deserialised once and a batch costs one history access).
  void take_each(const std::function<void(const void* sample, const SampleOrigin&)>& each);

 private:
  friend class WaitSet;
  class Listener;
  DdsParticipant& owner_;
  std::string topic_;
  std::unique_ptr<Listener> listener_;
  fdds::DataReader* reader_ = nullptr;
  std::atomic<int> matched_{0};
  mutable std::mutex peers_mutex_;
  std::map<std::string, int> peers_;
};

template <class T>
class DdsReader final : public ReaderBase {
 public:
  DdsReader(DdsParticipant& owner, const std::string& topic, QosKind kind);
  /// Calls `on_sample(sample, origin)` for every sample available now.
  template <class F>
  void take_all(F&& on_sample) {
    take_each([&](const void* sample, const SampleOrigin& origin) {
      on_sample(*static_cast<const T*>(sample), origin);
    });
  }
  /// take_all with batches opened: `on_item(item, origin)` for each step sample a batch
  /// carries (for a per-vehicle type, for each sample).
  template <class F>
  void take_items(F&& on_item) {
    take_all([&](const T& sample, const SampleOrigin& origin) {
      for_each_item(sample, [&](const auto& item) { on_item(item, origin); });
    });
  }
};

/// A step-data writer that never waits in write(), for code that runs on a receive thread:
/// a sample the history has no room for yet is kept, in order, and written by flush() on a
/// thread that may wait. Not thread-safe: the caller serialises write() and flush().
class DeferringBase {
 public:
  virtual ~DeferringBase() = default;
  virtual WriterBase& base() = 0;
  /// Samples kept for flush().
  virtual std::size_t pending() const = 0;
  /// Writes the kept samples, waiting up to `limit` in all for room; true when none is left.
  virtual bool flush(std::chrono::milliseconds limit = WriterBase::kBlockLimit) = 0;
  /// Ends a group of writes (what a participant wrote in one advance): a batching writer
  /// sends what it collected. Never waits.
  virtual void seal() {}
  /// Sends what it holds back for a while (RecordingWriter's block) if that has waited
  /// long enough. Never waits.
  virtual void send_due(std::chrono::steady_clock::time_point /*now*/) {}
  /// Waits until every matched reader has acknowledged every sample written (of each of its
  /// DDS writers).
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    return base().wait_for_acknowledgments(timeout);
  }
};

template <class T>
class DeferringWriter final : public DeferringBase, public Sink<T> {
 public:
  explicit DeferringWriter(std::unique_ptr<DdsWriter<T>> writer) : writer_(std::move(writer)) {}
  void write(const T& sample) override {
    // Step data is volatile: a sample written while no reader is matched reaches nobody,
    // not even a reader that matches later. Such a sample is not serialised at all (a
    // topic only the logger records, in blocks, or one that nobody reads).
    if (pending_.empty() && writer_->matched_readers() == 0) return;
    if (pending_.empty() && writer_->try_write(sample)) return;
    pending_.push_back(sample);
  }
  WriterBase& base() override { return *writer_; }
  std::size_t pending() const override { return pending_.size(); }
  bool flush(std::chrono::milliseconds limit = WriterBase::kBlockLimit) override {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    for (; !pending_.empty(); pending_.pop_front()) {
      if (!writer_->write_before(pending_.front(), deadline)) return false;
    }
    return true;
  }

 private:
  std::unique_ptr<DdsWriter<T>> writer_;
  std::deque<T> pending_;
};

/// A step-data writer of T on the batched topic (`network.samples: batched`): the samples
/// written between two seal() calls go out as one batch (several above kBatchItems), kept,
/// like DeferringWriter's, when the history has no room. Readers see the same samples as
/// per vehicle, in fewer DDS samples: a fleet's cost then grows with its steps, not with
/// its vehicles. Not thread-safe, as DeferringWriter.
template <class T>
class BatchingWriter final : public DeferringBase, public Sink<T> {
 public:
  using Batch = typename TopicTraits<T>::Batch;
  explicit BatchingWriter(std::unique_ptr<DdsWriter<Batch>> writer) : batches_(std::move(writer)) {}
  void write(const T& sample) override {
    open_.items().push_back(sample);
    if (open_.items().size() == kBatchItems) seal();
  }
  void seal() override {
    if (open_.items().empty()) return;
    batches_.write(open_);  // not serialised when no reader is matched (DeferringWriter)
    open_.items().clear();
  }
  WriterBase& base() override { return batches_.base(); }
  std::size_t pending() const override { return batches_.pending(); }
  bool flush(std::chrono::milliseconds limit = WriterBase::kBlockLimit) override {
    seal();
    return batches_.flush(limit);
  }

 private:
  DeferringWriter<Batch> batches_;
  Batch open_;
};

/// Holds the samples written to it until seal(), then hands them to `Inner` (a
/// DeferringWriter or BatchingWriter of T). For outputs no participant steps on (read by
/// the logger only): sealed after the outputs the others wait for, they stay off the
/// critical path. It holds at most kBatchItems samples (a participant taking many steps at
/// once, or a fleet, is bound by throughput, not by this latency). Not thread-safe, as
/// DeferringWriter.
template <class T, class Inner>
class HeldWriter final : public DeferringBase, public Sink<T> {
 public:
  explicit HeldWriter(std::unique_ptr<Inner> inner) : inner_(std::move(inner)) {}
  void write(const T& sample) override {
    held_.push_back(sample);
    if (held_.size() >= kBatchItems) seal();
  }
  void seal() override {
    for (const T& sample : held_) inner_->write(sample);
    held_.clear();
    inner_->seal();
  }
  WriterBase& base() override { return inner_->base(); }
  std::size_t pending() const override { return inner_->pending(); }
  bool flush(std::chrono::milliseconds limit = WriterBase::kBlockLimit) override {
    seal();
    return inner_->flush(limit);
  }

 private:
  std::unique_ptr<Inner> inner_;
  std::vector<T> held_;
};

/// A step-data writer of T (per vehicle) whose samples also go to the logger, in blocks of
/// many steps, on `<topic>_record` (recorded_in_blocks, cosim/topology.hpp): the logger is
/// no reader of `<topic>`, so no step waits for a delivery to it, and it gets one DDS sample
/// per block instead of one per sample. A block holds up to kRecordSteps steps and at most
/// kBatchItems samples; it also goes out once it has waited kRecordDelay (send_due, from a
/// thread that looks in regularly), and on flush(). What a participant that crashes had
/// not sent is lost to the recording (at most a block per topic). Not thread-safe, as
/// DeferringWriter.
template <class T>
class RecordingWriter final : public DeferringBase, public Sink<T> {
 public:
  using Batch = typename TopicTraits<T>::Batch;
  static constexpr std::uint64_t kRecordSteps = 64;
  static constexpr std::chrono::milliseconds kRecordDelay{20};
  RecordingWriter(std::unique_ptr<DdsWriter<T>> samples, std::unique_ptr<DdsWriter<Batch>> blocks)
      : samples_(std::move(samples)), blocks_(std::move(blocks)) {}
  void write(const T& sample) override {
    samples_.write(sample);
    if (!block_.items().empty() && sample.step() >= first_step_ + kRecordSteps) send();
    if (block_.items().empty()) {
      opened_ = std::chrono::steady_clock::now();
      first_step_ = sample.step();
    }
    block_.items().push_back(sample);
    if (block_.items().size() == kBatchItems) send();
  }
  void seal() override { samples_.seal(); }
  void send_due(std::chrono::steady_clock::time_point now) override {
    if (!block_.items().empty() && now - opened_ >= kRecordDelay) send();
  }
  WriterBase& base() override { return samples_.base(); }
  WriterBase& block_base() { return blocks_.base(); }
  std::size_t pending() const override { return samples_.pending() + blocks_.pending(); }
  bool flush(std::chrono::milliseconds limit = WriterBase::kBlockLimit) override {
    send();
    const auto deadline = std::chrono::steady_clock::now() + limit;
    const bool sent = samples_.flush(limit);
    return blocks_.flush(left(deadline)) && sent;
  }
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    const bool samples = samples_.base().wait_for_acknowledgments(timeout);
    return blocks_.base().wait_for_acknowledgments(left(deadline)) && samples;
  }

 private:
  static std::chrono::milliseconds left(std::chrono::steady_clock::time_point deadline) {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(
                        deadline - std::chrono::steady_clock::now()));
  }
  void send() {
    if (block_.items().empty()) return;
    blocks_.write(block_);
    block_.items().clear();
  }
  DeferringWriter<T> samples_;
  DeferringWriter<Batch> blocks_;
  Batch block_;
  std::uint64_t first_step_ = 0;
  std::chrono::steady_clock::time_point opened_;
};

/// Runs a piece of work asked for from several threads, one call at a time, and never makes
/// a caller wait: a caller that finds the work running leaves it to the running thread, which
/// runs it once more when done. This is how Fast DDS's receive threads must share work with
/// a thread that may wait for acknowledgements, since those arrive on the receive threads.
class Coalescer {
 public:
  /// `on_busy`: called when a request finds the work's lock held, to wake a holder that may
  /// be about to wait (e.g. WaitSet::wake), so that the request does not sit until its
  /// wait times out.
  explicit Coalescer(std::function<void()> work, std::function<void()> on_busy = {})
      : work_(std::move(work)), on_busy_(std::move(on_busy)) {}
  /// Runs the work now, or has the thread running it run it again.
  void request() {
    requested_.store(true);
    while (requested_.load()) {
      std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
      if (!lock.owns_lock()) {
        // The holder sees requested_ when it lets go, or, if it has looked already and is
        // about to wait, is woken.
        if (on_busy_) on_busy_();
        return;
      }
      requested_.store(false);
      work_();
    }
  }
  /// Held by whoever runs the work; a thread that may wait locks it to keep the work from
  /// running, and runs it itself (run_locked) before letting go if requested() says so.
  std::mutex& mutex() { return mutex_; }
  bool requested() const { return requested_.load(); }
  /// The work, by a thread holding mutex().
  void run_locked() {
    requested_.store(false);
    work_();
  }

 private:
  std::function<void()> work_;
  std::function<void()> on_busy_;
  std::mutex mutex_;
  std::atomic<bool> requested_{false};
};

/// Blocks until data arrives on any attached reader, wake() is called, or a timeout.
class WaitSet {
 public:
  WaitSet();
  ~WaitSet();
  void attach(ReaderBase& reader);
  /// True if some reader has data or wake() was called; false on timeout.
  bool wait(std::chrono::microseconds timeout);
  /// Ends the current (or the next) wait() early; callable from any thread. A wake is
  /// never lost: one that comes while a wait() is returning ends the next wait() at once.
  void wake();

 private:
  std::unique_ptr<fdds::WaitSet> waitset_;
  std::unique_ptr<fdds::GuardCondition> wakeup_;
  std::atomic<bool> pending_{false};  ///< a wake not yet consumed by a wait()
};

/// The DDS partitions of a run's participants: the run id, so that runs sharing a domain
/// never see each other; none (DDS's default partition) with `default_partition`, for
/// participants written before runs had partitions (docs/participants.md).
std::vector<std::string> run_partitions(const std::string& run_id, bool default_partition);
/// What a reader that looks into every run of a domain subscribes to: every named
/// partition and the default one.
std::vector<std::string> every_partition();
/// Why `run_id` cannot name a run's partition (empty, or a wildcard character of DDS
/// partition names: `*?[]\`), or "".
std::string partition_name_problem(const std::string& run_id);

/// Takes in the process's own `syscall` (thread_id.cpp), which answers Fast DDS's many
/// `syscall(SYS_gettid)` from a per-thread copy; every DdsParticipant calls it.
void use_cached_thread_ids();

/// A domain participant and the topics it uses. Deleting it deletes every entity.
class DdsParticipant {
 public:
  /// `network`: transports and discovery (the scenario's `network:`; default: Fast DDS's own);
  /// `security`: the DDS-Security identity it joins as (default: none); `partitions`: the
  /// DDS partitions of all its readers and writers (a run's: its run id, run_partitions;
  /// default: DDS's default partition). Readers and writers meet only within a partition.
  DdsParticipant(int domain_id, const std::string& name, const NetworkConfig& network = {},
                 const JoinSecurity& security = {},
                 const std::vector<std::string>& partitions = {});
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  /// This participant's GUID prefix as 24 hex digits (what SampleOrigin::participant gives).
  std::string guid_prefix() const;

  /// The network it joined with (secured_network's under DDS-Security): its lease, discovery.
  const NetworkConfig& network() const { return network_; }

  /// How often a remote participant with this GUID prefix said goodbye (its DomainParticipant
  /// was deleted; a lease that ran out is not a goodbye). It may have come back: another
  /// participant that copied the prefix and left makes its real owner look gone.
  int goodbyes(const std::string& guid_prefix) const;

  /// Compares the project's QoS with the profiles of configs/qos/cosim.xml (loaded from
  /// `xml_path`): "" when they agree, else the first difference.
  std::string compare_with_qos_profiles(const std::string& xml_path);

  template <class T>
  std::unique_ptr<DdsWriter<T>> writer(QosKind kind,
                                       const std::string& topic = TopicTraits<T>::topic) {
    return std::make_unique<DdsWriter<T>>(*this, topic, kind);
  }
  template <class T>
  std::unique_ptr<DdsReader<T>> reader(QosKind kind,
                                       const std::string& topic = TopicTraits<T>::topic) {
    return std::make_unique<DdsReader<T>>(*this, topic, kind);
  }

 private:
  friend class WriterBase;
  friend class ReaderBase;
  fdds::Topic* topic(const std::string& name, TypeFactory make_type);

  NetworkConfig network_;
  class Listener;
  std::unique_ptr<Listener> listener_;  ///< goodbyes, from discovery
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  struct TopicEntry;
  std::vector<std::unique_ptr<TopicEntry>> topics_;
};

/// Creates the Fast DDS type support object for T (defined in dds.cpp for each IDL type).
template <class T>
fdds::TopicDataType* make_type_support();

template <class T>
DdsWriter<T>::DdsWriter(DdsParticipant& owner, const std::string& topic, QosKind kind)
    : WriterBase(owner, topic, &make_type_support<T>, kind) {}

template <class T>
DdsReader<T>::DdsReader(DdsParticipant& owner, const std::string& topic, QosKind kind)
    : ReaderBase(owner, topic, &make_type_support<T>, kind) {}

}  // namespace cosim
