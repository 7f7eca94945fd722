<?xml version="1.0" encoding="UTF-8"?>
<!--
  datri Cyclone DDS configuration: LAN WITHOUT multicast; discovery and data by unicast to a
  fixed list of hosts.

  Use:  deploy/dds/render.sh deploy/dds/cyclonedds_unicast.xml -a <this host> -p <h1,h2,...> -o x.xml
  Template variables: <ADDRESS> = this host's address; a line holding <PEER> is repeated per peer
  (every datri host, this one included).

  - AllowMulticast false: no multicast socket, SPDP goes to the peers' well-known unicast
    discovery ports (7410 + 250 * domain + 2 * index, indices 0..MaxAutoParticipantIndex).
  - Interoperates with fastdds_unicast.xml (both use the standard port mapping).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="@ADDRESS@"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <SPDPInterval>1s</SPDPInterval>
      <Peers>
        <Peer address="@PEER@"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
