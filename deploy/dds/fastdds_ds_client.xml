<?xml version="1.0" encoding="UTF-8"?>
<!--
  datri Fast DDS profile: CLIENT of the discovery server (see fastdds_ds_server.xml). Every datri
  process except the server uses it, including other processes on the server's host.

  Use:  deploy/dds/render.sh deploy/dds/fastdds_ds_client.xml -a <this host> -s <server> -o c.xml
  Template variables: <ADDRESS> = this host's address; <SERVER> = the discovery server's address.

  - Discovery only with the server (UDP 11811 on <SERVER>); no multicast at all.
  - clientAnnouncementPeriod: how often the client retries the server until it answers (a
    client may start before the server).
  - User data: unicast to and from this host's address (ports 7411 + 250 * domain + 2 * id).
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

    <participant profile_name="datri_ds_client" is_default_profile="true">
      <rtps>
        <name>datri</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>datri_udp</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>@ADDRESS@</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <clientAnnouncementPeriod><nanosec>250000000</nanosec></clientAnnouncementPeriod>
            <discoveryServersList>
              <!-- Same prefix as the server profile. -->
              <RemoteServer prefix="44.53.5f.44.41.54.52.49.53.52.56.31">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>@SERVER@</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>@ADDRESS@</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
