<?xml version="1.0" encoding="UTF-8"?>
<!-- LAN with working multicast: SPDP discovery by multicast on one named interface.
     Set TASKSYNC_IFACE to the interface that faces the other hosts (e.g. eth0); naming it avoids
     Cyclone picking the wrong one on multi-homed hosts. -->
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
