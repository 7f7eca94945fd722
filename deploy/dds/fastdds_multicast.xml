<?xml version="1.0" encoding="UTF-8"?>
<!--
  datri Fast DDS profile: LAN with multicast discovery (the default for a switched LAN).

  Use:  deploy/dds/render.sh deploy/dds/fastdds_multicast.xml -a <this host's LAN address> -o x.xml
        DATRI_DDS=fastdds DATRI_DDS_PROFILE=$PWD/x.xml datri-agent ...
  Template variables (filled by render.sh): <ADDRESS> = the IPv4 address of this host on the LAN.

  - One UDPv4 transport bound to the LAN interface only (no shared memory, no other NICs): the
    same path whether the peer is on this host or another, and nothing leaks onto other networks.
  - Discovery: SPDP to the standard multicast group 239.255.0.1, port 7400 + 250 * domain;
    metatraffic unicast 7410 + 250 * domain + 2 * participant_id; user data unicast
    7411 + 250 * domain + 2 * participant_id; user multicast 7401 + 250 * domain.
  - Lease 10 s, announcements every 1 s (default 20 s / 3 s): a restarted process is seen quickly.
  - QoS of readers and writers are not set here: they come from idl/topics.cc.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>datri_udp</transport_id>
        <type>UDPv4</type>
        <!-- 2 MiB socket buffers: PolicyWeights (large, fragmented) and bursts of AgentState. -->
        <sendBufferSize>2097152</sendBufferSize>
        <receiveBufferSize>2097152</receiveBufferSize>
        <!-- Only this address (interface) is used for sending and receiving. -->
        <interfaceWhiteList>
          <address>@ADDRESS@</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="datri_lan_multicast" is_default_profile="true">
      <rtps>
        <name>datri</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>datri_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
