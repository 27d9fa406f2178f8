<?xml version="1.0" encoding="UTF-8"?>
<!-- LAN or containers without multicast: unicast discovery to listed peers on one named
     interface. Set TASKSYNC_IFACE, and TASKSYNC_PEER1..3 to the other hosts' addresses (add or
     remove <Peer> lines to match the number of hosts; each host may list itself too). -->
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
        <Peer address="${TASKSYNC_PEER1}"/>
        <Peer address="${TASKSYNC_PEER2}"/>
        <Peer address="${TASKSYNC_PEER3}"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
