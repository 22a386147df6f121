<?xml version="1.0" encoding="UTF-8"?>
<!--
  The QoS of a cosim run, for participants written with Fast DDS (load this file with
  FASTRTPS_DEFAULT_PROFILES_FILE or DomainParticipantFactory::load_XML_profiles_file, then
  create endpoints with create_datawriter_with_profile / create_datareader_with_profile).
  It mirrors common/src/dds.cpp; the test DdsQos.XmlProfileMatchesTheBuiltInQos keeps the two
  equal. Other vendors: see docs/participants.md, "QoS".
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- Every participant: peers drop one that is silent for 0.6 s (the orchestrator then
         ends the run naming it), announcing itself every 0.12 s. Matches the scenario's
         default timeouts.liveliness_s. Discovery goes over UDPv4 only (the multicast group
         and a unicast port, both on the well-known ports), samples still through shared
         memory on one machine: Fast DDS 2.9's shared-memory listener can stall for good on
         a message of a participant that has already left (docs/participants.md). -->
    <participant profile_name="cosim_participant">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>0</sec><nanosec>600000000</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>120000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>0.0.0.0</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <metatrafficMulticastLocatorList>
            <locator><udpv4><address>239.255.0.1</address></udpv4></locator>
          </metatrafficMulticastLocatorList>
        </builtin>
      </rtps>
    </participant>
    <!-- Step topics (vehicle_kinematics, motor_state, terrain_state, vehicle_state). -->
    <data_writer profile_name="cosim_step_data_writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>30</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <!-- A writer keeps a sample until every reader has acknowledged it, which readers
             do when the heartbeat asks: 1024 per vehicle lasts a 50 ms heartbeat up to
             20 000 steps/s. A reader holds 256 per vehicle before it stops accepting. -->
        <resourceLimitsQos>
          <max_samples>1048576</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="cosim_step_data_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>262144</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- Batched step topics (<topic>_batch, with the scenario's network.samples: batched):
         unkeyed, one sample per write carrying every vehicle of a step, so the limits count
         steps, as per vehicle above. -->
    <data_writer profile_name="cosim_step_batch_writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>30</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>1024</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="cosim_step_batch_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>256</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- Control topics (participant_status, run_control). -->
    <data_writer profile_name="cosim_status_writer">
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>30</sec><nanosec>0</nanosec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>32768</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>2000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="cosim_status_reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>32768</max_samples>
          <max_instances>1024</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
