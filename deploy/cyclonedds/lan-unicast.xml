<?xml version="1.0" encoding="UTF-8"?>
<!-- LAN or containers where multicast is dropped (container bridges and overlays, Wi-Fi, switches
     with IGMP snooping and no querier, cloud networks): no multicast at all, unicast discovery to
     listed peers on one named interface. Set TASKSYNC_IFACE to the interface that faces the other
     hosts, and TASKSYNC_PEERS to every host's address, this one included, comma-separated
     (e.g. 10.77.0.1,10.77.0.2,10.77.0.3): Cyclone splits a peer address on commas, so one
     variable serves any number of hosts. Select it by name, TASKSYNC_DDS_CONFIG=lan-unicast
     (built into tasksync), or as this file; docs/deploy.md, LAN. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${TASKSYNC_IFACE}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>80</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${TASKSYNC_PEERS}"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
