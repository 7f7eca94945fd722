<?xml version="1.0" encoding="UTF-8"?>
<!--
  datri Fast DDS profile: DISCOVERY SERVER (one per system). Centralised discovery instead of
  the all-to-all SPDP/SEDP mesh: every other participant (fastdds_ds_client.xml) talks
  discovery only with this server; user data still flows peer to peer by unicast. Use it on
  networks without multicast when the peer list is not known in advance, or to cut discovery
  traffic with many processes. Fast DDS only (Cyclone DDS does not speak this protocol).

  The Debian package of Fast DDS 2.9 has no `fastdds discovery` tool, so the server is a datri
  process started with this profile (e.g. datri-estimator on the estimator host); any participant
  whose discoveryProtocol is SERVER serves discovery and takes part in the data exchange as usual.
  Where the tool exists (Fast DDS built from source with its tools), the equivalent is
    fastdds discovery -i 0 -l <SERVER> -p 11811

  Use:  deploy/dds/render.sh deploy/dds/fastdds_ds_server.xml -a <this host> -s <this host> -o s.xml
  Template variables: <ADDRESS> = this host's address; <SERVER> = the server's listening address (this
  host). The GUID prefix identifies the server; clients name the same prefix. Port 11811 (UDP)
  is the Fast DDS convention; open it in the firewall of the server host.
  Only ONE process per host can hold the server port.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>datri_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>2097152</sendBufferSize>
        <receiveBufferSize>2097152</receiveBufferSize>
        <interfaceWhiteList>
          <address>@ADDRESS@</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="datri_ds_server" is_default_profile="true">
      <rtps>
        <name>datri_discovery_server</name>
        <!-- Fixed GUID prefix of the server ("DS_DATRISRV1" in hex bytes); clients refer to it. -->
        <prefix>44.53.5f.44.41.54.52.49.53.52.56.31</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>datri_udp</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>@ADDRESS@</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <!-- How often the server pings clients it has not heard from yet. -->
            <clientAnnouncementPeriod><nanosec>250000000</nanosec></clientAnnouncementPeriod>
          </discovery_config>
          <!-- The well-known address clients contact. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>@SERVER@</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
