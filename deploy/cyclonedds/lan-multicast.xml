<?xml version="1.0" encoding="UTF-8"?>
<!-- LAN where multicast works (one switch or bridge, IGMP snooping with a querier, or none):
     SPDP discovery by multicast on one named interface. Set TASKSYNC_IFACE to the interface that
     faces the other hosts (e.g. eth0; `ip -br addr`). Naming it avoids the multi-homed failure:
     left to itself Cyclone picks one interface (docker0, a VPN, wlan0) and the hosts never meet.
     Select it by name, TASKSYNC_DDS_CONFIG=lan-multicast (built into tasksync), or as this
     file; docs/deploy.md, LAN. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${TASKSYNC_IFACE}"/>
      </Interfaces>
      <AllowMulticast>true</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>80</MaxAutoParticipantIndex>
    </Discovery>
  </Domain>
</CycloneDDS>
