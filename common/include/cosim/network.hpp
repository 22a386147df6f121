#pragma once
// How the participants of a run reach each other (scenario section `network:`) and where
// each of them runs (`hosts:`, and `host:` on a role). docs/scenario.md lists the keys,
// docs/multi-host.md the ports and a deployment across machines.
//
// The loader (scenario.cpp) fills these plain structs; apply_network (network.cpp, part of
// the DDS wrapper) turns them into Fast DDS QoS. No Fast DDS type is needed to include this.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
class DataWriterQos;
class DataReaderQos;
}  // namespace eprosima::fastdds::dds

namespace cosim {

/// Which transports the participants use (`network.transport`).
enum class TransportKind {
  builtin,  ///< `default`: shared memory and UDPv4, data-sharing on one host; discovery over UDPv4
  udp,      ///< `udp`: UDPv4 only; no shared memory, no data-sharing, so every sample is a packet
};

/// How participants find each other (`network.discovery`).
enum class DiscoveryKind {
  multicast,  ///< simple discovery: announcements to the RTPS multicast group
  server,     ///< clients of a Fast DDS discovery server (`fast-discovery-server`)
  unicast,    ///< announcements to fixed peers only; no multicast at all
};

/// How step samples travel (`network.samples`).
enum class SampleLayout {
  per_vehicle,  ///< `per_vehicle`: one keyed sample per vehicle and step on `<topic>`
  batched,      ///< `batched`: a writer's samples of a step in one sample on `<topic>_batch`
};

constexpr std::int64_t kNetworkHeartbeatNs = 2'000'000;  ///< a lost packet costs ~1 ms
constexpr std::int64_t kLocalHeartbeatNs = 50'000'000;   ///< nothing is lost in shared memory

/// NetworkConfig::shm_segment_bytes for a batched fleet of `vehicles`: 16 KiB a vehicle, at
/// least Fast DDS's default and at most 64 MiB; 0 (the default) below 33 vehicles. With the
/// default, a recorded 1000-vehicle fleet spent most of its time repairing dropped batches.
inline std::uint32_t shared_memory_segment_for(std::size_t vehicles) {
  constexpr std::size_t kDefault = 512 * 1024;  // Fast DDS's
  constexpr std::size_t kPerVehicle = 16 * 1024;
  constexpr std::size_t kMost = 64 * 1024 * 1024;
  const std::size_t bytes = std::min(vehicles * kPerVehicle, kMost);
  return bytes > kDefault ? static_cast<std::uint32_t>(bytes) : 0;
}

/// NetworkConfig::shm_port_queue_messages for a fleet of `vehicles` sent per vehicle: room
/// for 4 messages a vehicle (a step's burst into one participant: the vehicle takes the
/// motor's and the terrain's, the logger up to four topics), rounded up to a power of two,
/// at most 65 536; 0 (Fast DDS's 512) up to 128 vehicles. With the default, a 1000-vehicle
/// fleet overflowed its readers' queues every step and ran at 1900 vehicle-steps/s.
inline std::uint32_t shared_memory_port_queue_for(std::size_t vehicles) {
  constexpr std::size_t kDefault = 512;  // Fast DDS's
  constexpr std::size_t kMost = 65536;
  const std::size_t wanted = std::min(4 * vehicles, kMost);
  std::size_t messages = kDefault;
  while (messages < wanted) messages *= 2;
  return messages > kDefault ? static_cast<std::uint32_t>(messages) : 0;
}

/// Participants announce themselves to at least this many well-known ports of each unicast
/// peer, i.e. that many participants of a run and its tools may share one host
/// (docs/multi-host.md); a run of more participants raises it (participants_per_host).
constexpr std::uint32_t kParticipantsPerPeerHost = 16;
/// Room beside a run's own participants on one host: `cosim echo`, `cosim participants`,
/// an external participant of the user's.
constexpr std::uint32_t kToolParticipantsBesideARun = 8;

/// The `network:` section. All defaults leave Fast DDS's participant QoS untouched.
struct NetworkConfig {
  TransportKind transport = TransportKind::builtin;
  DiscoveryKind discovery = DiscoveryKind::multicast;
  /// `discovery_server: "IP:PORT"` (DiscoveryKind::server).
  std::string discovery_server_address;
  std::uint16_t discovery_server_port = 11811;
  /// `discovery_server_id`: the server's `-i` (fast-discovery-server), which fixes the GUID
  /// prefix its clients must know.
  int discovery_server_id = 0;
  /// `peers:` IPv4 addresses of every host of the run, this one included (DiscoveryKind::unicast).
  std::vector<std::string> peers;
  /// `interfaces:` local IPv4 addresses UDP may use (empty: every interface).
  std::vector<std::string> interfaces;
  /// `timeouts.liveliness_s`: the participant lease. Peers drop a participant silent this
  /// long (dead, frozen, unreachable), and the orchestrator ends the run naming it.
  std::int64_t lease_ns = 600'000'000;
  /// `timeouts.liveliness_s` was given: kept as it is under DDS-Security too.
  bool lease_given = false;
  /// `heartbeat_ms`: how often a step-data writer asks its readers what they miss, i.e. how
  /// soon a lost sample is repaired. Each heartbeat costs a little on every step, so a run
  /// on one machine (shared memory, which loses nothing) uses kLocalHeartbeatNs; anything
  /// that crosses a network kNetworkHeartbeatNs (the loader decides; see scenario.cpp).
  std::int64_t heartbeat_ns = kLocalHeartbeatNs;
  /// For how long after sending a sample a writer ignores requests to resend it (Fast DDS's
  /// nack suppression). 0 repairs a loss at the first request, which is what a network
  /// needs (the loader's choice there). Where nothing is lost (shared memory on one
  /// machine) it is the heartbeat period: Fast DDS 2.9 re-arms this timer for every sample
  /// and reader, and at 0 the timer expires at once, so every sample woke the participant's
  /// event thread (32 processes on 2 cores: 2.3 against 1.6 ms per step).
  std::int64_t nack_suppression_ns = kLocalHeartbeatNs;
  /// The shared-memory segment each participant sends from (bytes; 0: Fast DDS's 512 KiB).
  /// A message stays in its writer's segment until every receiving participant has taken
  /// it in; a full segment drops what is sent next, which reliability repairs a heartbeat
  /// later. Batched fleets write about 200 bytes per vehicle and step (kinematics and
  /// state), so the loader sizes it with the fleet (shared_memory_segment_for).
  std::uint32_t shm_segment_bytes = 0;
  /// How many messages each participant's shared-memory port holds before it drops the next
  /// one (0: Fast DDS's 512), repaired again only a heartbeat later. Sent per vehicle, a step
  /// of a fleet is one message per vehicle and topic, so the loader sizes it with the fleet
  /// (shared_memory_port_queue_for).
  std::uint32_t shm_port_queue_messages = 0;
  /// `samples:` per vehicle (the default, what external participants speak unless told) or
  /// batched: a fleet then costs one DDS sample per writer and step, not one per vehicle.
  SampleLayout samples = SampleLayout::per_vehicle;
  bool batched() const { return samples == SampleLayout::batched; }
  /// Every participant of the run on the launcher's machine (no `hosts:`), with the default
  /// transport and discovery (the loader decides).
  bool one_machine = false;
  /// How many well-known ports of each unicast peer (`peers:`, or 127.0.0.1 for a secured
  /// run on one machine) a participant announces itself to: how many participants may share
  /// one host. The loader raises it for a run of more participants (scenario.cpp).
  std::uint32_t participants_per_host = kParticipantsPerPeerHost;

  /// True when no `network:` key chooses transports or discovery.
  bool is_default() const {
    return transport == TransportKind::builtin && discovery == DiscoveryKind::multicast &&
           interfaces.empty();
  }
};

/// One entry of `hosts:`: where the launcher starts a role's process.
struct HostConfig {
  std::string name;
  /// Command prefix the service's command line is appended to, e.g. `ip netns exec h1` or
  /// `ssh user@machine {command}` (`{command}`: the command line as one shell-quoted word).
  /// Empty: the launcher's own machine.
  std::string launch;
};

/// Sets the lease, and the transports and discovery of a participant as `network` says
/// (Fast DDS's own when they are the defaults).
void apply_network(const NetworkConfig& network, eprosima::fastdds::dds::DomainParticipantQos& qos);

/// The network a participant under DDS-Security uses: on one machine with the default
/// discovery, unicast discovery to 127.0.0.1 instead. Fast DDS 2.9.1 receives multicast
/// discovery on two sockets, hence two threads, and a participant that discovers two others
/// at once on both races in SecurityManager::match_builtin_endpoints (shared temporaries,
/// no lock): one of them never gets its handshake answered, and the run stalls at admission
/// (docs/security.md). One unicast socket receives all discovery on one thread.
/// The lease, unless the scenario gives one, is at least kSecuredLeaseNs.
NetworkConfig secured_network(const NetworkConfig& network);
/// The default lease under DDS-Security. At start-up every pair of participants computes a
/// handshake, and on 2 vCPUs a run of 22 participants kept them busy long enough to miss
/// 0.6 s leases: peers dropped one another mid-handshake, and every attempt of the run
/// stalled at admission (none of 10 at 0.6 s; 3 of 3 at 3 s).
constexpr std::int64_t kSecuredLeaseNs = 3'000'000'000;
/// Endpoint side: the writers' heartbeat period; data-sharing is off with TransportKind::udp.
void apply_network(const NetworkConfig& network, eprosima::fastdds::dds::DataWriterQos& qos);
void apply_network(const NetworkConfig& network, eprosima::fastdds::dds::DataReaderQos& qos);

}  // namespace cosim
