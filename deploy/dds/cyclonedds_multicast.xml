<?xml version="1.0" encoding="UTF-8"?>
<!--
  datri Cyclone DDS configuration: LAN with multicast discovery (default for a switched LAN).

  Use:  deploy/dds/render.sh deploy/dds/cyclonedds_multicast.xml -a <this host> -o x.xml
        DATRI_DDS=cyclonedds DATRI_DDS_PROFILE=$PWD/x.xml datri-agent ...
  (equivalently CYCLONEDDS_URI=file://$PWD/x.xml without DATRI_DDS_PROFILE).
  Template variable: <ADDRESS> = the IPv4 address of this host's LAN interface.

  - One interface: Cyclone otherwise picks the first multicast-capable one, which on a host with
    several NICs (docker bridges, VPNs) may be the wrong one.
  - Discovery SPDP and data to the multicast group 239.255.0.1 (same group and ports as Fast DDS,
    so mixed-vendor systems discover each other): port 7400 + 250 * domain (discovery),
    7401 + 250 * domain (data); unicast 7410/7411 + 250 * domain + 2 * participant index.
  - ParticipantIndex auto (up to 32 per host) gives the well-known unicast ports above, so that
    unicast peers (cyclonedds_unicast.xml, Fast DDS initial peers) can find this participant.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="@ADDRESS@"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <!-- Announce every second (default 30 s for some participants): faster rediscovery. -->
      <SPDPInterval>1s</SPDPInterval>
    </Discovery>
  </Domain>
</CycloneDDS>
