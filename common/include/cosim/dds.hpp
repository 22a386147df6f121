#pragma once
// The project's one wrapper around Fast DDS: RAII participant, typed writers and readers
// with the project's QoS, and a wait set. Nothing outside this header and dds.cpp names a
// Fast DDS type, so the rest of the code base stays transport-agnostic.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/network.hpp"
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
}  // namespace eprosima::fastdds::dds

namespace cosim {
namespace fdds = eprosima::fastdds::dds;

/// QoS families of the project (docs/participants.md; configs/qos/cosim.xml holds them
/// for external participants).
enum class QosKind {
  step_data,  ///< RELIABLE, KEEP_ALL, VOLATILE: every step sample, with back-pressure
  status,     ///< RELIABLE, KEEP_LAST 1 per key, TRANSIENT_LOCAL: latest state for late joiners
};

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

 protected:
  void write_raw(const void* sample);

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

 protected:
  /// Takes one valid sample into `sample`; false when none is left.
  bool take_raw(void* sample, SampleOrigin* origin);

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
    T sample;
    SampleOrigin origin;
    while (take_raw(&sample, &origin)) on_sample(sample, origin);
  }
};

/// Blocks until data arrives on any attached reader, or a timeout.
class WaitSet {
 public:
  WaitSet();
  ~WaitSet();
  void attach(ReaderBase& reader);
  /// True if some reader has data; false on timeout.
  bool wait(std::chrono::microseconds timeout);

 private:
  std::unique_ptr<fdds::WaitSet> waitset_;
};

/// A domain participant and the topics it uses. Deleting it deletes every entity.
class DdsParticipant {
 public:
  /// `network`: transports and discovery (the scenario's `network:`; default: Fast DDS's own).
  DdsParticipant(int domain_id, const std::string& name, const NetworkConfig& network = {});
  ~DdsParticipant();
  DdsParticipant(const DdsParticipant&) = delete;
  DdsParticipant& operator=(const DdsParticipant&) = delete;

  /// This participant's GUID prefix as 24 hex digits (what SampleOrigin::participant gives).
  std::string guid_prefix() const;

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
