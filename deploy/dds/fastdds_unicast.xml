<?xml version="1.0" encoding="UTF-8"?>
<!--
  datri Fast DDS profile: LAN WITHOUT multicast (Wi-Fi meshes, cloud VPCs, routed networks,
  switches that filter multicast). Discovery is unicast to a fixed list of hosts.

  Use:  deploy/dds/render.sh deploy/dds/fastdds_unicast.xml -a <this host> -p <host1,host2,...> -o x.xml
        DATRI_DDS=fastdds DATRI_DDS_PROFILE=$PWD/x.xml datri-agent ...
  Template variables: <ADDRESS> = this host's LAN address; a line holding <PEER> is repeated once per
  peer address (list every host that runs a datri process, this one included: processes on the
  same host find each other through it too).

  - Giving metatrafficUnicastLocatorList (and no multicast list) turns multicast SPDP off: the
    participant announces itself only to the initial peers, which answer by unicast.
  - Port 0 in a peer locator = the well-known metatraffic ports of participant ids
    0..maxInitialPeersRange-1 (7410 + 250 * domain + 2 * id): up to 32 datri processes per host.
  - User data goes to the unicast locator on <ADDRESS> (7411 + 250 * domain + 2 * id).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>datri_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>2097152</sendBufferSize>
        <receiveBufferSize>2097152</receiveBufferSize>
        <!-- Participant ids probed per peer address (default 4 is too few for a busy host). -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>@ADDRESS@</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="datri_lan_unicast" is_default_profile="true">
      <rtps>
        <name>datri</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>datri_udp</transport_id>
        </userTransports>
        <!-- User data: unicast on this host's address only. -->
        <defaultUnicastLocatorList>
          <locator><udpv4><address>@ADDRESS@</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SIMPLE</discoveryProtocol>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <!-- Discovery traffic is received by unicast on this address: no multicast locator. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>@ADDRESS@</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <!-- Where to announce this participant (every datri host). -->
          <initialPeersList>
            <locator><udpv4><address>@PEER@</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
