<?xml version="1.0" encoding="UTF-8"?>
<!--
  Participant profiles for external Fast DDS participants that join a run whose scenario has
  a `network:` section (docs/multi-host.md). Load this file beside cosim.xml (endpoint QoS)
  and create the participant with create_participant_with_profile(domain, PROFILE):

    cosim_udp_only                 network: { transport: udp }
    cosim_discovery_server_client  network: { transport: udp, discovery_server: "127.0.0.1:11811" }
    cosim_unicast_peers            network: { transport: udp, peers: [10.99.0.1, 10.99.0.2, 10.99.0.3] }

  Edit the addresses to your run's. They mirror common/src/network.cpp; the test
  DdsQos.NetworkXmlProfilesMatchTheScenarioNetworkSettings keeps the two equal.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 only (no shared memory); 16 well-known ports tried per unicast peer. -->
      <transport_descriptor>
        <transport_id>cosim_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>16</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="cosim_udp_only">
      <rtps>
        <userTransports><transport_id>cosim_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- A client of `fast-discovery-server -i 0 -l 127.0.0.1 -p 11811`: the prefix is the one
         fast-discovery-server gives server id 0 (network.discovery_server_id). -->
    <participant profile_name="cosim_discovery_server_client">
      <rtps>
        <userTransports><transport_id>cosim_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4><address>127.0.0.1</address><port>11811</port></udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Announcements to every host of the run (this one too), no multicast at all: the one
         unicast listening locator (any address, well-known port) replaces the defaults. -->
    <participant profile_name="cosim_unicast_peers">
      <rtps>
        <userTransports><transport_id>cosim_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address><port>0</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>10.99.0.1</address></udpv4></locator>
            <locator><udpv4><address>10.99.0.2</address></udpv4></locator>
            <locator><udpv4><address>10.99.0.3</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
