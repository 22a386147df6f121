// The scenario's `network:` section as Fast DDS QoS (docs/multi-host.md explains each choice).
#include "cosim/network.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <memory>

namespace cosim {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastrtps::rtps::IPLocator;

/// A listening address on every interface (those of `network.interfaces` when it is set).
constexpr const char* kAnyAddress = "0.0.0.0";

/// A UDPv4 locator; port 0 stands for the RTPS well-known ports of each participant.
rtps::Locator_t udp_locator(const std::string& address, std::uint16_t port) {
  rtps::Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  IPLocator::setPhysicalPort(locator, port);
  return locator;
}

/// Our own transports instead of the built-in ones: needed for UDP only, for an interface
/// whitelist, and for unicast peers (a participant must try more well-known ports per peer
/// than the built-in four, or a fifth participant on one host is never found).
bool needs_own_transports(const NetworkConfig& network) {
  return network.transport == TransportKind::udp || !network.interfaces.empty() ||
         network.discovery == DiscoveryKind::unicast ||
         (network.transport == TransportKind::builtin &&
          (network.shm_segment_bytes > 0 || network.shm_port_queue_messages > 0));
}

void set_transports(const NetworkConfig& network, fdds::DomainParticipantQos& qos) {
  auto& transport = qos.transport();
  transport.use_builtin_transports = false;
  transport.user_transports.clear();
  if (network.transport == TransportKind::builtin) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    if (network.shm_segment_bytes > 0) shm->segment_size(network.shm_segment_bytes);
    if (network.shm_port_queue_messages > 0)
      shm->port_queue_capacity(network.shm_port_queue_messages);
    transport.user_transports.push_back(shm);
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = network.interfaces;
  udp->maxInitialPeersRange = network.participants_per_host;
  transport.user_transports.push_back(udp);
}

/// A client of the discovery server: it announces itself to the server only.
void set_discovery_server(const NetworkConfig& network, fdds::DomainParticipantQos& qos) {
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  eprosima::fastdds::rtps::RemoteServerAttributes server;
  eprosima::fastdds::rtps::get_server_client_default_guidPrefix(network.discovery_server_id,
                                                                server.guidPrefix);
  server.metatrafficUnicastLocatorList.push_back(
      udp_locator(network.discovery_server_address, network.discovery_server_port));
  discovery.m_DiscoveryServers.clear();
  discovery.m_DiscoveryServers.push_back(server);
}

/// Announcements to the peers' well-known ports only; a unicast listening locator of our own
/// (any address, well-known port) replaces the default ones, so there is no multicast socket.
void set_unicast_peers(const NetworkConfig& network, fdds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  builtin.initialPeersList.clear();
  for (const std::string& peer : network.peers)
    builtin.initialPeersList.push_back(udp_locator(peer, 0));
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator(kAnyAddress, 0));
}

/// Discovery over UDPv4 only (the RTPS multicast group and a unicast port of each
/// participant, both on the well-known ports), while samples may still go through shared
/// memory. Fast DDS 2.9's shared-memory listener retries, without end, a message whose
/// sender's segment is already gone (the sender left), and then receives nothing more on
/// that port: runs sharing a domain on one host stalled at admission this way now and then.
/// Discovery is the only traffic between runs, and a UDP datagram carries its message.
void set_discovery_over_udp(fdds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.metatrafficMulticastLocatorList.push_back(udp_locator("239.255.0.1", 0));
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator(kAnyAddress, 0));
}

eprosima::fastrtps::Duration_t duration_of(std::int64_t ns) {
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                                        static_cast<std::uint32_t>(ns % 1'000'000'000));
}

template <class EndpointQos>
void apply_to_endpoint(const NetworkConfig& network, EndpointQos& qos) {
  // Data-sharing hands samples over through shared memory on one machine, past the network:
  // with `transport: udp` every sample must be a UDP packet.
  if (network.transport == TransportKind::udp) qos.data_sharing().off();
}

}  // namespace

NetworkConfig secured_network(const NetworkConfig& network) {
  NetworkConfig secured = network;
  if (!network.lease_given) secured.lease_ns = std::max(network.lease_ns, kSecuredLeaseNs);
  if (network.one_machine && network.is_default()) {
    secured.discovery = DiscoveryKind::unicast;
    secured.peers = {"127.0.0.1"};
  }
  return secured;
}

void apply_network(const NetworkConfig& network, fdds::DomainParticipantQos& qos) {
  // Peers notice a dead participant after the lease (`timeouts.liveliness_s`), not Fast
  // DDS's default 20 s; five announcements per lease make one lost or late one harmless.
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = duration_of(network.lease_ns);
  discovery.leaseDuration_announcementperiod = duration_of(network.lease_ns / 5);
  if (needs_own_transports(network)) set_transports(network, qos);
  if (network.discovery == DiscoveryKind::server) set_discovery_server(network, qos);
  if (network.discovery == DiscoveryKind::unicast) set_unicast_peers(network, qos);
  if (network.transport == TransportKind::builtin && network.discovery == DiscoveryKind::multicast)
    set_discovery_over_udp(qos);
}

void apply_network(const NetworkConfig& network, fdds::DataWriterQos& qos) {
  // Repair losses in milliseconds where packets can be lost, not the default 3 s heartbeat:
  // a lost sample stalls the whole lockstep until it is resent, and leaving waits for the
  // last acknowledgement. Heartbeats go out only while samples are unacknowledged: under
  // 10 % loss, 2 ms made a step cost about 1 ms more (50 ms: 25 ms more); 1 ms gained little
  // over 2 ms and cost a third more CPU without loss (docs/multi-host.md).
  qos.reliable_writer_qos().times.heartbeatPeriod = duration_of(network.heartbeat_ns);
  qos.reliable_writer_qos().times.nackSupressionDuration = duration_of(network.nack_suppression_ns);
  apply_to_endpoint(network, qos);
}

void apply_network(const NetworkConfig& network, fdds::DataReaderQos& qos) {
  apply_to_endpoint(network, qos);
}

}  // namespace cosim
