// The XML profiles that external Fast DDS participants load say what the built-in services
// do: endpoint QoS (configs/qos/cosim.xml) and a scenario's `network:` (configs/qos/network.xml).
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <mutex>
#include <sstream>
#include <thread>

#include "cosim/dds.hpp"
#include "cosim/network.hpp"
#include "process.hpp"

namespace cosim::testing {
namespace {

TEST(Coalescer, ARequestThatFindsTheWorkBusyWakesTheHolder) {
  int runs = 0;
  int wakes = 0;
  Coalescer stepper([&] { ++runs; }, [&] { ++wakes; });
  {
    std::unique_lock<std::mutex> held(stepper.mutex());  // the main thread, about to wait
    std::thread receive([&] { stepper.request(); });
    receive.join();
    EXPECT_EQ(runs, 0);   // not run under someone else's lock
    EXPECT_EQ(wakes, 1);  // but the holder is woken instead of sitting out its wait
    EXPECT_TRUE(stepper.requested());
    stepper.run_locked();  // what the woken holder does
  }
  EXPECT_EQ(runs, 1);
  stepper.request();  // free: runs at once, no wake
  EXPECT_EQ(runs, 2);
  EXPECT_EQ(wakes, 1);
}

TEST(WaitSet, AWakeIsNeverLost) {
  WaitSet waitset;
  const auto start = std::chrono::steady_clock::now();
  waitset.wake();  // before the wait: it ends at once
  EXPECT_TRUE(waitset.wait(std::chrono::seconds(30)));
  // Consumed: the next wait times out (a short one).
  EXPECT_FALSE(waitset.wait(std::chrono::milliseconds(20)));
  // Two wakes before one wait end one wait, not two.
  waitset.wake();
  waitset.wake();
  EXPECT_TRUE(waitset.wait(std::chrono::seconds(30)));
  EXPECT_FALSE(waitset.wait(std::chrono::milliseconds(20)));
  // A wake from another thread during a long wait ends it.
  std::thread waker([&] { waitset.wake(); });
  EXPECT_TRUE(waitset.wait(std::chrono::seconds(30)));
  waker.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

TEST(DdsLog, FastDdsErrorsGoThroughTheProcesssLogFormat) {
  std::ostringstream captured;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(captured);
  auto logger = std::make_shared<spdlog::logger>("dds-log-test", sink);
  logger->set_pattern("[%l] %v");
  const auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  {
    DdsParticipant dds(112, "dds-log-test");  // routes Fast DDS's log on first use
    EPROSIMA_LOG_ERROR(SECURITY, "a handshake that failed");
    eprosima::fastdds::dds::Log::Flush();
  }
  spdlog::set_default_logger(previous);
  EXPECT_NE(captured.str().find("[error] Fast DDS [SECURITY] a handshake that failed"),
            std::string::npos)
      << captured.str();
}

TEST(DdsQos, XmlProfileMatchesTheBuiltInQos) {
  // The profile is for participants that may be anywhere: it has the heartbeat of a run
  // that crosses a network.
  NetworkConfig network;
  network.heartbeat_ns = kNetworkHeartbeatNs;
  network.nack_suppression_ns = 0;
  DdsParticipant dds(130, "qos-check", network);
  EXPECT_EQ(dds.compare_with_qos_profiles(source_path("configs/qos/cosim.xml")), "");
}

fdds::DomainParticipantQos xml_participant_qos(const std::string& profile) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  static const bool loaded =
      factory->load_XML_profiles_file(source_path("configs/qos/network.xml")) ==
      ReturnCode_t::RETCODE_OK;
  EXPECT_TRUE(loaded) << "configs/qos/network.xml cannot be loaded";
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(factory->get_participant_qos_from_profile(profile, qos), ReturnCode_t::RETCODE_OK)
      << profile;
  return qos;
}

fdds::DomainParticipantQos our_participant_qos(const NetworkConfig& network) {
  fdds::DomainParticipantQos qos =
      fdds::DomainParticipantFactory::get_instance()->get_default_participant_qos();
  apply_network(network, qos);
  return qos;
}

/// The fields apply_network sets: transports, discovery protocol and servers, peers,
/// metatraffic locators.
void expect_same_network(const std::string& profile, const NetworkConfig& network) {
  SCOPED_TRACE(profile);
  const fdds::DomainParticipantQos xml = xml_participant_qos(profile);
  const fdds::DomainParticipantQos ours = our_participant_qos(network);
  EXPECT_EQ(xml.transport().use_builtin_transports, ours.transport().use_builtin_transports);
  ASSERT_EQ(xml.transport().user_transports.size(), ours.transport().user_transports.size());
  for (std::size_t i = 0; i < ours.transport().user_transports.size(); ++i) {
    using Udp = eprosima::fastdds::rtps::UDPv4TransportDescriptor;
    const auto* a = dynamic_cast<const Udp*>(xml.transport().user_transports[i].get());
    const auto* b = dynamic_cast<const Udp*>(ours.transport().user_transports[i].get());
    ASSERT_NE(a, nullptr) << "transport " << i << " of the XML is not UDPv4";
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(a->maxInitialPeersRange, b->maxInitialPeersRange);
    EXPECT_EQ(a->interfaceWhiteList, b->interfaceWhiteList);
  }
  const auto& x = xml.wire_protocol().builtin;
  const auto& o = ours.wire_protocol().builtin;
  EXPECT_TRUE(x.discovery_config.discoveryProtocol == o.discovery_config.discoveryProtocol);
  EXPECT_TRUE(x.discovery_config.m_DiscoveryServers == o.discovery_config.m_DiscoveryServers);
  EXPECT_TRUE(x.initialPeersList == o.initialPeersList);
  EXPECT_TRUE(x.metatrafficUnicastLocatorList == o.metatrafficUnicastLocatorList);
  EXPECT_TRUE(x.metatrafficMulticastLocatorList == o.metatrafficMulticastLocatorList);
}

TEST(DdsQos, DiscoveryOnOneMachineGoesOverUdpOnly) {
  // Shared memory carries samples; discovery, the only traffic between runs of a domain,
  // stays off it (Fast DDS 2.9.1 can stall on a departed participant's message there).
  const fdds::DomainParticipantQos qos = our_participant_qos(NetworkConfig{});
  const auto& builtin = qos.wire_protocol().builtin;
  ASSERT_EQ(builtin.metatrafficUnicastLocatorList.size(), 1u);
  ASSERT_EQ(builtin.metatrafficMulticastLocatorList.size(), 1u);
  for (const auto& locator : builtin.metatrafficUnicastLocatorList)
    EXPECT_EQ(locator.kind, LOCATOR_KIND_UDPv4);
  for (const auto& locator : builtin.metatrafficMulticastLocatorList) {
    EXPECT_EQ(locator.kind, LOCATOR_KIND_UDPv4);
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(locator), "239.255.0.1");
  }
  EXPECT_TRUE(qos.transport().use_builtin_transports);
}

TEST(DdsQos, SecuredParticipantsOnOneMachineDiscoverOverOneUnicastSocket) {
  // Fast DDS 2.9.1 races when two receive threads discover participants under
  // DDS-Security (docs/security.md): a secured run on one machine discovers through
  // 127.0.0.1's well-known ports on one socket, with no multicast socket at all.
  NetworkConfig one_machine;
  one_machine.one_machine = true;
  one_machine.participants_per_host = 40;  // a run of 32 processes (scenario.cpp)
  const NetworkConfig secured = secured_network(one_machine);
  EXPECT_EQ(secured.discovery, DiscoveryKind::unicast);
  EXPECT_EQ(secured.peers, std::vector<std::string>{"127.0.0.1"});
  // Handshakes keep the participants busy at start-up: a longer lease unless one was given.
  EXPECT_EQ(secured.lease_ns, kSecuredLeaseNs);
  EXPECT_EQ(our_participant_qos(secured).wire_protocol().builtin.discovery_config.leaseDuration,
            eprosima::fastrtps::Duration_t(3, 0));
  NetworkConfig given = one_machine;
  given.lease_ns = 400'000'000;
  given.lease_given = true;
  EXPECT_EQ(secured_network(given).lease_ns, 400'000'000);
  const fdds::DomainParticipantQos qos = our_participant_qos(secured);
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(builtin.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_FALSE(builtin.initialPeersList.empty());
  // Every process of the run is among the ports tried on 127.0.0.1.
  const auto& transports = qos.transport().user_transports;
  const auto udp = std::find_if(transports.begin(), transports.end(), [](const auto& t) {
    return dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(t.get()) !=
           nullptr;
  });
  ASSERT_NE(udp, transports.end());
  EXPECT_EQ(dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(udp->get())
                ->maxInitialPeersRange,
            40u);
  // Across hosts, with interfaces chosen, or another discovery: as the scenario says.
  EXPECT_EQ(secured_network(NetworkConfig{}).discovery, DiscoveryKind::multicast);
  NetworkConfig chosen = one_machine;
  chosen.interfaces = {"10.0.0.1"};
  EXPECT_EQ(secured_network(chosen).discovery, DiscoveryKind::multicast);
  NetworkConfig server = one_machine;
  server.discovery = DiscoveryKind::server;
  EXPECT_EQ(secured_network(server).discovery, DiscoveryKind::server);
}

TEST(DdsQos, NetworkXmlProfilesMatchTheScenarioNetworkSettings) {
  NetworkConfig udp;
  udp.transport = TransportKind::udp;
  expect_same_network("cosim_udp_only", udp);

  NetworkConfig client = udp;
  client.discovery = DiscoveryKind::server;
  client.discovery_server_address = "127.0.0.1";
  client.discovery_server_port = 11811;
  expect_same_network("cosim_discovery_server_client", client);

  NetworkConfig peers = udp;
  peers.discovery = DiscoveryKind::unicast;
  peers.peers = {"10.99.0.1", "10.99.0.2", "10.99.0.3"};
  expect_same_network("cosim_unicast_peers", peers);
}

}  // namespace
}  // namespace cosim::testing
