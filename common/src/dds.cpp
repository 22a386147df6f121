#include "cosim/dds.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <mutex>
#include <sstream>
#include <type_traits>

#include "controlPubSubTypes.h"
#include "cosim/robust_type.hpp"
#include "hex.hpp"
#include "motor_statePubSubTypes.h"
#include "signalsPubSubTypes.h"
#include "terrain_statePubSubTypes.h"
#include "vehicle_statePubSubTypes.h"

namespace cosim {
namespace {

using eprosima::fastrtps::Duration_t;

Duration_t to_duration(std::chrono::microseconds us) {
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(us);
  return Duration_t(static_cast<int32_t>(seconds.count()),
                    static_cast<uint32_t>((us - seconds).count() * 1000));
}

// Step data: nothing may be lost, and a fast producer must wait for a slow reader (the
// logger) rather than overwrite: RELIABLE + KEEP_ALL, bounded so memory stays bounded.
constexpr int32_t kStepDataMaxInstances = 1024;  // vehicles per topic
// How many samples of a vehicle a reader holds before it stops accepting (the logger takes
// in batches; the models take at once).
constexpr int32_t kStepDataMaxSamplesPerInstance = 256;
// How many a writer keeps until every reader has acknowledged them. Readers acknowledge
// when the writer's heartbeat asks (every 50 ms on one machine): 1024 lasts those 50 ms up
// to 20 000 steps/s, so a writer waits only for a reader that is really behind.
constexpr int32_t kStepWriterMaxSamplesPerInstance = 1024;
// The logger's blocks (each up to kBatchItems samples, 64 steps of a vehicle): 32 bound a
// writer's memory, and a logger that stops taking holds the run back after 2048 steps.
constexpr int32_t kRecordWriterMaxBlocks = 32;
// Status topics are keyed by participant name: Fast DDS's default of 10 instances would
// hide the eleventh participant of a domain from the orchestrator and the tools.
constexpr int32_t kStatusMaxInstances = 1024;
constexpr int32_t kStatusReaderDepth = 32;

/// A batch's bound (kBatchItems samples, ~30 kB) is far above its usual size: payloads are
/// allocated as large as each sample needs and reused, not preallocated at the bound for
/// every sample of the history. Data-sharing would preallocate them at the bound, and in
/// Fast DDS 2.9 its listener was seen spinning on both cores once the writers had left;
/// batches go through the shared-memory transport instead.
template <class Qos>
void apply_batch_memory(Qos& qos) {
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  qos.data_sharing().off();
}

/// What writers and readers (Qos: DataWriterQos or DataReaderQos) of `kind` share, with the
/// history limits of their side.
template <class Qos>
void apply_common(Qos& qos, QosKind kind) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  if (is_step(kind)) {
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    // Per vehicle, a history of each vehicle's samples; batched, one instance (the topics
    // have no key), and as a batch is one step of every vehicle, the depth counts steps too.
    const bool batches = kind == QosKind::step_batch || kind == QosKind::step_record;
    const int32_t depth = !std::is_same_v<Qos, fdds::DataWriterQos> ? kStepDataMaxSamplesPerInstance
                          : kind == QosKind::step_record            ? kRecordWriterMaxBlocks
                                                         : kStepWriterMaxSamplesPerInstance;
    const int32_t instances = batches ? 1 : kStepDataMaxInstances;
    qos.resource_limits().max_instances = instances;
    qos.resource_limits().max_samples_per_instance = depth;
    qos.resource_limits().max_samples = instances * depth;
    if (batches) apply_batch_memory(qos);
  } else {
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 1;
    qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    qos.resource_limits().max_instances = kStatusMaxInstances;
    qos.resource_limits().max_samples_per_instance = kStatusReaderDepth;
    qos.resource_limits().max_samples = kStatusMaxInstances * kStatusReaderDepth;
  }
}

/// The project's writer QoS for `kind`; the heartbeat period comes from the network
/// (apply_network), as it depends on whether packets can be lost.
fdds::DataWriterQos writer_qos(fdds::Publisher* publisher, QosKind kind,
                               const NetworkConfig& network) {
  fdds::DataWriterQos qos = publisher->get_default_datawriter_qos();
  apply_common(qos, kind);
  // Step data never waits inside Fast DDS: write_raw waits between attempts, so that the
  // same writer can also be used, without waiting, from a receive thread (try_write_raw).
  // Status writers keep the last sample per key and never wait.
  qos.reliability().max_blocking_time =
      is_step(kind) ? Duration_t(0, 0)
                    : Duration_t(static_cast<int32_t>(WriterBase::kBlockLimit.count()), 0);
  // A reader learns of a loss from the next heartbeat and NACKs at once; the writer resends
  // at once.
  qos.reliable_writer_qos().times.nackResponseDelay = Duration_t(0, 0);
  apply_network(network, qos);
  return qos;
}

fdds::DataReaderQos reader_qos(fdds::Subscriber* subscriber, QosKind kind) {
  fdds::DataReaderQos qos = subscriber->get_default_datareader_qos();
  apply_common(qos, kind);
  // A reader keeps several samples per key: two writers claiming one name must both be seen.
  if (kind == QosKind::status) qos.history().depth = kStatusReaderDepth;
  qos.reliable_reader_qos().times.heartbeatResponseDelay = Duration_t(0, 0);
  return qos;
}

}  // namespace

template <>
fdds::TopicDataType* make_type_support<MotorState>() {
  return new RobustType<MotorStatePubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<SignalSample>() {
  return new RobustType<SignalSamplePubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<TerrainState>() {
  return new RobustType<TerrainStatePubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<VehicleKinematics>() {
  return new RobustType<VehicleKinematicsPubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<VehicleState>() {
  return new RobustType<VehicleStatePubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<MotorStateBatch>() {
  return new RobustType<MotorStateBatchPubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<TerrainStateBatch>() {
  return new RobustType<TerrainStateBatchPubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<VehicleKinematicsBatch>() {
  return new RobustType<VehicleKinematicsBatchPubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<VehicleStateBatch>() {
  return new RobustType<VehicleStateBatchPubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<ParticipantStatus>() {
  return new RobustType<ParticipantStatusPubSubType>();
}
template <>
fdds::TopicDataType* make_type_support<RunControl>() {
  return new RobustType<RunControlPubSubType>();
}

namespace {
using detail::hex;

/// Keeps the per-participant count of matched peers from a matched-status change.
void track_peer(std::mutex& mutex, std::map<std::string, int>& peers,
                const fdds::InstanceHandle_t& handle, int32_t change) {
  if (change == 0) return;
  const std::string prefix = hex(handle.value, 12);
  std::lock_guard<std::mutex> lock(mutex);
  if ((peers[prefix] += change) <= 0) peers.erase(prefix);
}
}  // namespace

struct DdsParticipant::TopicEntry {
  std::string name;
  fdds::Topic* topic;
};

namespace {

/// Fast DDS's own log (its errors and warnings, e.g. a DDS-Security handshake that fails)
/// in the process's log format, instead of Fast DDS's stdout/stderr lines.
class SpdlogConsumer final : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    using Log = eprosima::fastdds::dds::Log;
    const spdlog::level::level_enum level = entry.kind == Log::Kind::Error ? spdlog::level::err
                                            : entry.kind == Log::Kind::Warning
                                                ? spdlog::level::warn
                                                : spdlog::level::debug;
    const char* category = entry.context.category != nullptr ? entry.context.category : "";
    spdlog::default_logger_raw()->log(level, "Fast DDS [{}] {}", category, entry.message);
  }
};

void route_fast_dds_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    using Log = eprosima::fastdds::dds::Log;
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
    // Its warnings (SHM buffer reuse) are routine: errors only, unless the process logs
    // at debug level (--log-level debug), which also shows Fast DDS's warnings and, where
    // the library was built with them, its info lines (the DDS-Security handshake's).
    const bool debug = spdlog::default_logger_raw()->level() <= spdlog::level::debug;
    Log::SetVerbosity(debug ? Log::Kind::Info : Log::Kind::Error);
  });
}

}  // namespace

/// Counts the goodbyes of remote participants (discovery's REMOVED: a participant deleted,
/// not one whose lease ran out), for DdsParticipant::goodbyes. Statuses of the participant's entities are not routed here
/// (created with StatusMask::none(): every reader and writer has its own listener).
class DdsParticipant::Listener final : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const std::string prefix = hex(info.info.m_guid.guidPrefix.value, 12);
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::REMOVED_PARTICIPANT) ++goodbyes_[prefix];
  }
  int goodbyes(const std::string& prefix) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = goodbyes_.find(prefix);
    return it == goodbyes_.end() ? 0 : it->second;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, int> goodbyes_;
};

int DdsParticipant::goodbyes(const std::string& guid_prefix) const {
  return listener_->goodbyes(guid_prefix);
}

std::vector<std::string> run_partitions(const std::string& run_id, bool default_partition) {
  if (default_partition) return {};
  return {run_id};
}

std::vector<std::string> every_partition() { return {"*", ""}; }

std::string partition_name_problem(const std::string& run_id) {
  if (run_id.empty()) return "a run id cannot be empty";
  if (run_id.find_first_of("*?[]\\") != std::string::npos)
    return "a run id cannot hold any of * ? [ ] \\ (it names the run's DDS partition, where "
           "they are wildcards)";
  return {};
}

DdsParticipant::DdsParticipant(int domain_id, const std::string& name, const NetworkConfig& network,
                               const JoinSecurity& security,
                               const std::vector<std::string>& partitions)
    : network_(joined_network(network, security)), listener_(std::make_unique<Listener>()) {
  use_cached_thread_ids();
  route_fast_dds_log();
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(domain_id), participant_qos(name, network_, security),
      listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create a DDS participant in domain " + std::to_string(domain_id));
  }
  fdds::PublisherQos publisher_qos = participant_->get_default_publisher_qos();
  fdds::SubscriberQos subscriber_qos = participant_->get_default_subscriber_qos();
  for (const std::string& partition : partitions) {
    publisher_qos.partition().push_back(partition.c_str());
    subscriber_qos.partition().push_back(partition.c_str());
  }
  publisher_ = participant_->create_publisher(publisher_qos);
  subscriber_ = participant_->create_subscriber(subscriber_qos);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw DdsError("cannot create a DDS publisher/subscriber");
  }
}

DdsParticipant::~DdsParticipant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* DdsParticipant::topic(const std::string& name, TypeFactory make_type) {
  for (const auto& entry : topics_) {
    if (entry->name == name) return entry->topic;
  }
  fdds::TypeSupport type(make_type());
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type_name);
  }
  fdds::Topic* created = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) throw DdsError("cannot create topic " + name);
  topics_.push_back(std::make_unique<TopicEntry>(TopicEntry{name, created}));
  return created;
}

class WriterBase::Listener final : public fdds::DataWriterListener {
 public:
  explicit Listener(WriterBase& owner) : owner_(owner) {}
  void on_publication_matched(fdds::DataWriter*,
                              const fdds::PublicationMatchedStatus& status) override {
    track_peer(owner_.peers_mutex_, owner_.peers_, status.last_subscription_handle,
               status.current_count_change);
    owner_.matched_.store(status.current_count);
  }

 private:
  WriterBase& owner_;
};

WriterBase::WriterBase(DdsParticipant& owner, const std::string& topic, TypeFactory make_type,
                       QosKind kind)
    : owner_(owner), topic_(topic), listener_(std::make_unique<Listener>(*this)) {
  fdds::Topic* t = owner_.topic(topic, make_type);
  const fdds::DataWriterQos qos = writer_qos(owner_.publisher_, kind, owner_.network_);
  writer_ = owner_.publisher_->create_datawriter(t, qos, listener_.get(),
                                                 fdds::StatusMask::publication_matched());
  if (writer_ == nullptr) throw DdsError("cannot create a writer on " + topic);
}

WriterBase::~WriterBase() {
  if (writer_ == nullptr) return;
  const ReturnCode_t rc = owner_.publisher_->delete_datawriter(writer_);
  if (rc != ReturnCode_t::RETCODE_OK)
    spdlog::warn("deleting the writer of {} failed (Fast DDS return code {})", topic_, rc());
}

bool WriterBase::try_write_raw(const void* sample) {
  return writer_->write(const_cast<void*>(sample));
}

bool WriterBase::write_before(const void* sample, std::chrono::steady_clock::time_point deadline) {
  // While the history is full of samples a reader has not acknowledged (a slow logger),
  // wait for acknowledgements, which free room, and try again.
  while (!try_write_raw(sample)) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) return false;
    wait_for_acknowledgments(
        std::min(std::chrono::milliseconds(1), std::chrono::ceil<std::chrono::milliseconds>(left)));
  }
  return true;
}

void WriterBase::write_raw(const void* sample) {
  if (!write_before(sample, std::chrono::steady_clock::now() + kBlockLimit)) {
    throw DdsError("write on " + topic_ + " failed (no reader acknowledged in " +
                   std::to_string(kBlockLimit.count()) + " s)");
  }
}

bool WriterBase::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  return writer_->wait_for_acknowledgments(to_duration(timeout)) == ReturnCode_t::RETCODE_OK;
}

class ReaderBase::Listener final : public fdds::DataReaderListener {
 public:
  explicit Listener(ReaderBase& owner) : owner_(owner) {}
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    track_peer(owner_.peers_mutex_, owner_.peers_, status.last_publication_handle,
               status.current_count_change);
    owner_.matched_.store(status.current_count);
  }
  void on_data_available(fdds::DataReader*) override {
    // Held while the callback runs, so that set_callback returns only once no call of the
    // old callback is still running.
    std::lock_guard<std::mutex> lock(mutex_);
    if (callback_) callback_();
  }
  void set_callback(std::function<void()> callback) {
    std::lock_guard<std::mutex> lock(mutex_);
    callback_ = std::move(callback);
  }

 private:
  ReaderBase& owner_;
  std::mutex mutex_;
  std::function<void()> callback_;
};

void ReaderBase::on_data_available(std::function<void()> callback) {
  const bool calls = static_cast<bool>(callback);
  listener_->set_callback(std::move(callback));
  fdds::StatusMask mask = fdds::StatusMask::subscription_matched();
  if (calls) mask << fdds::StatusMask::data_available();
  reader_->set_listener(listener_.get(), mask);
}

std::map<std::string, int> ReaderBase::matched_participants() const {
  std::lock_guard<std::mutex> lock(peers_mutex_);
  return peers_;
}

std::map<std::string, int> WriterBase::matched_participants() const {
  std::lock_guard<std::mutex> lock(peers_mutex_);
  return peers_;
}

ReaderBase::ReaderBase(DdsParticipant& owner, const std::string& topic, TypeFactory make_type,
                       QosKind kind)
    : owner_(owner), topic_(topic), listener_(std::make_unique<Listener>(*this)) {
  fdds::Topic* t = owner_.topic(topic, make_type);
  fdds::DataReaderQos qos = reader_qos(owner_.subscriber_, kind);
  apply_network(owner_.network_, qos);
  reader_ = owner_.subscriber_->create_datareader(t, qos, listener_.get(),
                                                  fdds::StatusMask::subscription_matched());
  if (reader_ == nullptr) throw DdsError("cannot create a reader on " + topic);
  reader_->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
}

ReaderBase::~ReaderBase() {
  if (reader_ == nullptr) return;
  const ReturnCode_t rc = owner_.subscriber_->delete_datareader(reader_);
  if (rc != ReturnCode_t::RETCODE_OK)
    spdlog::warn("deleting the reader of {} failed (Fast DDS return code {})", topic_, rc());
}

namespace {
/// A sequence that only borrows samples from Fast DDS (take with loans).
class LoanedSamples final : public fdds::LoanableCollection {
 protected:
  void resize(size_type) override { throw DdsError("a loaned sample sequence cannot grow"); }
};
}  // namespace

void ReaderBase::take_each(
    const std::function<void(const void* sample, const SampleOrigin&)>& each) {
  while (true) {
    LoanedSamples samples;
    fdds::SampleInfoSeq infos;
    if (reader_->take(samples, infos) != ReturnCode_t::RETCODE_OK) return;
    // Returned even when `each` throws.
    std::unique_ptr<LoanedSamples, std::function<void(LoanedSamples*)>> loan(
        &samples, [&](LoanedSamples* s) { reader_->return_loan(*s, infos); });
    for (fdds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
      if (!infos[i].valid_data) continue;  // instance state changes carry no sample
      SampleOrigin origin;
      const auto& guid = infos[i].sample_identity.writer_guid();
      std::copy(guid.guidPrefix.value, guid.guidPrefix.value + 12, origin.writer_guid.begin());
      std::copy(guid.entityId.value, guid.entityId.value + 4, origin.writer_guid.begin() + 12);
      each(samples.buffer()[i], origin);
    }
  }
}

std::string SampleOrigin::writer() const {
  std::ostringstream out;
  out << std::hex;
  for (std::size_t i = 0; i < writer_guid.size(); ++i) {
    out << (i == 12 ? "|" : (i > 0 && i % 4 == 0 ? "." : ""));
    out << static_cast<int>(writer_guid[i] >> 4) << static_cast<int>(writer_guid[i] & 0xf);
  }
  return out.str();
}

namespace {

template <class Qos>
std::string compare_qos(const std::string& profile, const Qos& ours, const Qos& xml) {
  auto differs = [&](const char* what) { return profile + ": " + what + " differs"; };
  if (ours.reliability().kind != xml.reliability().kind) return differs("reliability");
  if (ours.durability().kind != xml.durability().kind) return differs("durability");
  if (ours.history().kind != xml.history().kind) return differs("history kind");
  if (ours.history().kind == fdds::KEEP_LAST_HISTORY_QOS &&
      ours.history().depth != xml.history().depth)
    return differs("history depth");
  const auto& a = ours.resource_limits();
  const auto& b = xml.resource_limits();
  if (a.max_samples != b.max_samples || a.max_instances != b.max_instances ||
      a.max_samples_per_instance != b.max_samples_per_instance)
    return differs("resource limits");
  return {};
}

}  // namespace

std::string DdsParticipant::compare_with_qos_profiles(const std::string& xml_path) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(xml_path) != ReturnCode_t::RETCODE_OK) {
    return xml_path + ": cannot be loaded";
  }
  fdds::DomainParticipantQos xml_participant;
  if (factory->get_participant_qos_from_profile("cosim_participant", xml_participant) !=
      ReturnCode_t::RETCODE_OK) {
    return xml_path + ": no profile cosim_participant";
  }
  const auto& our_builtin = participant_->get_qos().wire_protocol().builtin;
  const auto& xml_builtin = xml_participant.wire_protocol().builtin;
  const auto& ours = our_builtin.discovery_config;
  const auto& xml = xml_builtin.discovery_config;
  if (ours.leaseDuration != xml.leaseDuration ||
      ours.leaseDuration_announcementperiod != xml.leaseDuration_announcementperiod) {
    return "cosim_participant: lease duration/announcement period differ";
  }
  if (!(our_builtin.metatrafficUnicastLocatorList == xml_builtin.metatrafficUnicastLocatorList) ||
      !(our_builtin.metatrafficMulticastLocatorList ==
        xml_builtin.metatrafficMulticastLocatorList)) {
    return "cosim_participant: discovery (metatraffic) locators differ";
  }
  for (QosKind kind : {QosKind::step_data, QosKind::step_batch, QosKind::status}) {
    const std::string stem = kind == QosKind::step_data    ? "cosim_step_data"
                             : kind == QosKind::step_batch ? "cosim_step_batch"
                                                           : "cosim_status";
    fdds::DataWriterQos xml_writer;
    fdds::DataReaderQos xml_reader;
    if (publisher_->get_datawriter_qos_from_profile(stem + "_writer", xml_writer) !=
            ReturnCode_t::RETCODE_OK ||
        subscriber_->get_datareader_qos_from_profile(stem + "_reader", xml_reader) !=
            ReturnCode_t::RETCODE_OK) {
      return xml_path + ": no profile " + stem + "_writer/_reader";
    }
    const fdds::DataWriterQos ours_writer = writer_qos(publisher_, kind, network_);
    const fdds::DataReaderQos ours_reader = reader_qos(subscriber_, kind);
    std::string difference = compare_qos(stem + "_writer", ours_writer, xml_writer);
    if (difference.empty()) difference = compare_qos(stem + "_reader", ours_reader, xml_reader);
    if (difference.empty() &&
        !(ours_writer.reliable_writer_qos().times == xml_writer.reliable_writer_qos().times)) {
      difference = stem + "_writer: heartbeat/NACK times differ";
    }
    // Ours never waits inside Fast DDS; write_raw waits up to kBlockLimit, as the XML says.
    const Duration_t blocking =
        is_step(kind) ? Duration_t(static_cast<int32_t>(WriterBase::kBlockLimit.count()), 0)
                      : ours_writer.reliability().max_blocking_time;
    if (difference.empty() && blocking != xml_writer.reliability().max_blocking_time) {
      difference = stem + "_writer: max_blocking_time differs";
    }
    if (!difference.empty()) return difference;
  }
  return {};
}

std::string SampleOrigin::participant() const { return hex(writer_guid.data(), 12); }

std::string DdsParticipant::guid_prefix() const {
  return hex(participant_->guid().guidPrefix.value, 12);
}

WaitSet::WaitSet()
    : waitset_(std::make_unique<fdds::WaitSet>()),
      wakeup_(std::make_unique<fdds::GuardCondition>()) {
  waitset_->attach_condition(*wakeup_);
}
WaitSet::~WaitSet() { waitset_->detach_condition(*wakeup_); }

void WaitSet::wake() {
  pending_.store(true);
  wakeup_->set_trigger_value(true);
}

void WaitSet::attach(ReaderBase& reader) {
  waitset_->attach_condition(reader.reader_->get_statuscondition());
}

bool WaitSet::wait(std::chrono::microseconds timeout) {
  // The trigger is cleared only after the pending flag is consumed: a wake between the two
  // leaves the flag set, so the next wait() returns at once instead of dropping it.
  if (pending_.exchange(false)) {
    wakeup_->set_trigger_value(false);
    return true;
  }
  fdds::ConditionSeq active;
  bool woken = waitset_->wait(active, to_duration(timeout)) == ReturnCode_t::RETCODE_OK;
  woken = pending_.exchange(false) || woken;
  wakeup_->set_trigger_value(false);
  return woken;
}

}  // namespace cosim
