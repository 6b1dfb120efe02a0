<?xml version="1.0" encoding="UTF-8" ?>
<!-- The transport and QoS of copo_learner / copo_actor (common/dds/dds_node.cpp) as a Fast DDS
     2.9 XML profile: for other DDS tools joining a run, and for `--dds-profile` when a site
     needs to change transports without rebuilding (tests/dds_loopback_test.cpp checks that this
     file gives the same settings as the code). Topics: copo_fragments (stream), copo_policy
     (latest value), copo_heartbeat (status); the partition is the run id. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>copo_shm</transport_id>
        <type>SHM</type>
        <!-- the default 512 KB segment makes multi-MB fragments 5-7x slower -->
        <segment_size>67108864</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>copo_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- static peers (no multicast): participant ids 0..15 of each peer are tried, since a
             process never reuses the ports a killed one left and may take a higher id -->
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <!-- no interfaceWhiteList here: copo_learner / copo_actor add the one their interface
             flag names (127.0.0.1 unless peers or a discovery server are given) to a profile
             without one -->
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="copo_participant">
      <rtps>
        <name>copo</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>copo_shm</transport_id>
          <transport_id>copo_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>

    <!-- Trajectory fragments: RELIABLE, KEEP_ALL bounded at 16, 50 ms heartbeats (the 3 s
         default stalls whenever a UDP fragment is lost). -->
    <data_writer profile_name="copo_fragments">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>16</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <!-- Policy updates: a late actor gets exactly the newest one. -->
    <data_writer profile_name="copo_policy">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <!-- Heartbeats of both roles, twice a second: a lost one is replaced by the next. -->
    <data_writer profile_name="copo_heartbeat">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
  </profiles>
</dds>
