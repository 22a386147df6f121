#pragma once
// Watching a DDS domain from the outside: a passive participant (no readers, no writers)
// that records what Fast DDS's built-in discovery announces — the participants, under the
// names they gave themselves, and every user reader and writer with its topic and type.
// Part of the DDS wrapper: no Fast DDS type appears here.
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "cosim/network.hpp"
#include "cosim/security.hpp"

namespace cosim {

/// A remote participant, as announced by participant discovery.
struct ParticipantSeen {
  std::string guid_prefix;  ///< 24 hex digits (what SampleOrigin::participant gives)
  std::string name;         ///< the name in its DomainParticipantQos ("" if it set none)
};

/// A remote user endpoint (DataWriter or DataReader), as announced by endpoint discovery.
struct EndpointSeen {
  enum class Kind { writer, reader };
  Kind kind = Kind::writer;
  std::string topic;
  std::string type_name;
  std::string guid;  ///< the endpoint's GUID as 32 hex digits
  std::string participant_guid_prefix;
  std::string participant_name;  ///< "" while its participant has not been seen
  /// Its DDS partitions (a run's: its run id); none: the default partition.
  std::vector<std::string> partitions;
};

/// Makes the participants already in `domain` announce themselves again, at once, by joining
/// it with a participant of its own (no readers, no writers) for as long as it lives.
///
/// Why: an existing participant answers a newcomer's first announcement within a
/// millisecond, and Fast DDS 2.9 loses an answer that arrives while the newcomer is still
/// being created (its receivers start only after that first announcement). The newcomer then
/// learns of that peer at the peer's next periodic announcement, up to 3 s later — too late
/// for a command that watches a domain for a second or two (measured: about one peer in
/// five). Created right after the participant that watches, a nudge makes every peer
/// announce itself again (to the multicast group), and this time the watcher is ready.
class DiscoveryNudge {
 public:
  /// Throws DdsError if the participant cannot be created.
  DiscoveryNudge(int domain, const std::string& name, const NetworkConfig& network = {},
                 const JoinSecurity& security = {});
  ~DiscoveryNudge();
  DiscoveryNudge(const DiscoveryNudge&) = delete;
  DiscoveryNudge& operator=(const DiscoveryNudge&) = delete;

  /// The nudging participant's GUID prefix (24 hex digits).
  std::string guid_prefix() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Joins `domain` as a passive participant and keeps what discovery reports, until it is
/// destroyed. Endpoints and participants that leave are forgotten. The observer's own
/// participants (it nudges the domain: see DiscoveryNudge) are never reported. Every member
/// is safe to call from any thread.
class DomainObserver {
 public:
  /// Throws DdsError if the participant cannot be created.
  explicit DomainObserver(int domain, const std::string& name = "cosim-observer",
                          const NetworkConfig& network = {}, const JoinSecurity& security = {});
  ~DomainObserver();
  DomainObserver(const DomainObserver&) = delete;
  DomainObserver& operator=(const DomainObserver&) = delete;

  /// The participants present now, sorted by name, then GUID prefix.
  std::vector<ParticipantSeen> participants() const;
  /// The endpoints present now, sorted by topic, kind (writers first), participant name, GUID.
  std::vector<EndpointSeen> endpoints() const;
  /// Blocks until discovery reports a change or `timeout` passes; true on a change.
  bool wait_for_change(std::chrono::milliseconds timeout) const;
  /// The GUID prefix (24 hex digits) of the observer's participant.
  std::string own_guid_prefix() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cosim
