<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS profiles for fastdds_profiles_test, given to it through FASTRTPS_DEFAULT_PROFILES_FILE.
  Every participant talks over loopback only (UDPv4 on 127.0.0.1, unicast discovery to
  127.0.0.1), as the bus does without a profile. Each value the test checks differs from what
  the bus would choose without this file.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>loopback_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="datri_test_default" is_default_profile="true">
      <rtps>
        <name>datri_xml_default</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>loopback_udp</transport_id></userTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="datri_test_named">
      <rtps>
        <name>datri_xml_named</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>loopback_udp</transport_id></userTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- Named after the topic. Reliability and durability contradict the topic table (reliable,
         transient-local), which must win; the lifespan is the profile's to set. -->
    <data_writer profile_name="datri/episode">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <lifespan><duration><sec>7</sec></duration></lifespan>
      </qos>
    </data_writer>

    <data_reader profile_name="datri/episode">
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <latencyBudget><duration><sec>0</sec><nanosec>250000000</nanosec></duration></latencyBudget>
      </qos>
    </data_reader>
  </profiles>
</dds>
