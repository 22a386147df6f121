#include "cosim/discovery.hpp"

#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <algorithm>
#include <condition_variable>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include "cosim/dds.hpp"
#include "hex.hpp"

namespace cosim {
namespace {

namespace rtps = eprosima::fastrtps::rtps;

using detail::hex;

std::string prefix_text(const rtps::GuidPrefix_t& prefix) {
  return hex(prefix.value, rtps::GuidPrefix_t::size);
}

std::string guid_text(const rtps::GUID_t& guid) {
  return prefix_text(guid.guidPrefix) + hex(guid.entityId.value, rtps::EntityId_t::size);
}

/// What discovery has reported so far, guarded by one mutex; written by Fast DDS's
/// listener thread, read by snapshots.
class DiscoveryState {
 public:
  void participant(const rtps::ParticipantDiscoveryInfo& info) {
    const std::string prefix = prefix_text(info.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mutex_);
    using Status = rtps::ParticipantDiscoveryInfo;
    if (info.status == Status::REMOVED_PARTICIPANT || info.status == Status::DROPPED_PARTICIPANT) {
      participants_.erase(prefix);
      for (auto it = endpoints_.begin(); it != endpoints_.end();) {
        it = it->second.participant_guid_prefix == prefix ? endpoints_.erase(it) : std::next(it);
      }
    } else {
      participants_[prefix] = info.info.m_participantName.to_string();
    }
    changed();
  }

  template <class ProxyData>
  void endpoint(EndpointSeen::Kind kind, const ProxyData& data, bool removed) {
    EndpointSeen seen;
    seen.kind = kind;
    seen.topic = data.topicName().to_string();
    seen.type_name = data.typeName().to_string();
    seen.guid = guid_text(data.guid());
    seen.participant_guid_prefix = prefix_text(data.guid().guidPrefix);
    seen.partitions = data.m_qos.m_partition.names();
    std::lock_guard<std::mutex> lock(mutex_);
    if (removed) {
      endpoints_.erase(seen.guid);
    } else {
      endpoints_[seen.guid] = std::move(seen);
    }
    changed();
  }

  std::vector<ParticipantSeen> participants(const std::set<std::string>& own) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<ParticipantSeen> out;
    for (const auto& [prefix, name] : participants_) {
      if (own.count(prefix) == 0) out.push_back({prefix, name});
    }
    std::sort(out.begin(), out.end(), [](const ParticipantSeen& a, const ParticipantSeen& b) {
      return std::tie(a.name, a.guid_prefix) < std::tie(b.name, b.guid_prefix);
    });
    return out;
  }

  std::vector<EndpointSeen> endpoints(const std::set<std::string>& own) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<EndpointSeen> out;
    for (const auto& entry : endpoints_) {
      if (own.count(entry.second.participant_guid_prefix) != 0) continue;
      EndpointSeen e = entry.second;
      const auto owner = participants_.find(e.participant_guid_prefix);
      if (owner != participants_.end()) e.participant_name = owner->second;
      out.push_back(std::move(e));
    }
    std::sort(out.begin(), out.end(), [](const EndpointSeen& a, const EndpointSeen& b) {
      return std::tie(a.topic, a.kind, a.participant_name, a.guid) <
             std::tie(b.topic, b.kind, b.participant_name, b.guid);
    });
    return out;
  }

  bool wait_for_change(std::chrono::milliseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    const unsigned long long seen = changes_;
    return changed_cv_.wait_for(lock, timeout, [&] { return changes_ != seen; });
  }

 private:
  void changed() {  // with mutex_ held
    ++changes_;
    changed_cv_.notify_all();
  }

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_cv_;
  unsigned long long changes_ = 0;
  std::map<std::string, std::string> participants_;  ///< GUID prefix -> name
  std::map<std::string, EndpointSeen> endpoints_;    ///< endpoint GUID -> endpoint
};

/// Forwards Fast DDS's discovery callbacks to the state.
class DiscoveryListener final : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(DiscoveryState& state) : state_(state) {}

  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    state_.participant(info);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    state_.endpoint(EndpointSeen::Kind::reader, info.info,
                    info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER);
  }
  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    state_.endpoint(EndpointSeen::Kind::writer, info.info,
                    info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }

 private:
  DiscoveryState& state_;
};

}  // namespace

namespace {

/// A participant without endpoints, with the project's default participant QoS.
fdds::DomainParticipant* create_bare_participant(int domain, const std::string& name,
                                                 const NetworkConfig& network,
                                                 const JoinSecurity& security,
                                                 fdds::DomainParticipantListener* listener) {
  fdds::DomainParticipant* participant =
      fdds::DomainParticipantFactory::get_instance()->create_participant(
          static_cast<fdds::DomainId_t>(domain),
          participant_qos(name, joined_network(network, security), security), listener,
          listener != nullptr ? fdds::StatusMask::all() : fdds::StatusMask::none());
  if (participant == nullptr) {
    throw DdsError("cannot create a DDS participant in domain " + std::to_string(domain));
  }
  return participant;
}

void delete_bare_participant(fdds::DomainParticipant* participant) {
  if (participant != nullptr) {
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
}

}  // namespace

struct DiscoveryNudge::Impl {
  fdds::DomainParticipant* participant = nullptr;
  ~Impl() { delete_bare_participant(participant); }
};

DiscoveryNudge::DiscoveryNudge(int domain, const std::string& name, const NetworkConfig& network,
                               const JoinSecurity& security)
    : impl_(std::make_unique<Impl>()) {
  impl_->participant = create_bare_participant(domain, name, network, security, nullptr);
}

DiscoveryNudge::~DiscoveryNudge() = default;

std::string DiscoveryNudge::guid_prefix() const {
  return prefix_text(impl_->participant->guid().guidPrefix);
}

struct DomainObserver::Impl {
  DiscoveryState state;
  DiscoveryListener listener{state};
  fdds::DomainParticipant* participant = nullptr;
  std::unique_ptr<DiscoveryNudge> nudge;  ///< created after `participant`, deleted before it
  std::string own_prefix, nudge_prefix;

  ~Impl() {
    nudge.reset();
    delete_bare_participant(participant);
  }
};

DomainObserver::DomainObserver(int domain, const std::string& name, const NetworkConfig& network,
                               const JoinSecurity& security)
    : impl_(std::make_unique<Impl>()) {
  impl_->participant = create_bare_participant(domain, name, network, security, &impl_->listener);
  impl_->own_prefix = prefix_text(impl_->participant->guid().guidPrefix);
  impl_->nudge = std::make_unique<DiscoveryNudge>(domain, name + "/nudge", network, security);
  impl_->nudge_prefix = impl_->nudge->guid_prefix();
}

DomainObserver::~DomainObserver() = default;

std::vector<ParticipantSeen> DomainObserver::participants() const {
  return impl_->state.participants({impl_->own_prefix, impl_->nudge_prefix});
}

std::vector<EndpointSeen> DomainObserver::endpoints() const {
  return impl_->state.endpoints({impl_->own_prefix, impl_->nudge_prefix});
}

bool DomainObserver::wait_for_change(std::chrono::milliseconds timeout) const {
  return impl_->state.wait_for_change(timeout);
}

std::string DomainObserver::own_guid_prefix() const { return impl_->own_prefix; }

}  // namespace cosim
