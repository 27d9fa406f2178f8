<?xml version="1.0" encoding="UTF-8"?>
<!-- Default for `tasksync run` and every test: loopback only, no multicast, unicast discovery
     to 127.0.0.1. Left to itself Cyclone DDS picks the external interface and multicasts on it.
     MaxAutoParticipantIndex: Cyclone's default allows 9 processes per host; a run needs N + 1
     (`tasksync run` refuses an N this cannot serve): 140 serves 128 agents, the coordinator and
     11 tools. Each participant's unicast SPDP goes to every port of the range (docs/transport.md).
     HeartbeatInterval 1 s (Cyclone: 100 ms): every reliable writer, discovery's own among them,
     heartbeats each reader that has not acknowledged; with N processes that is O(N^2) packets,
     and at N = 64 discovery took 84-144 s at 100 ms, 24 s at 1 s (docs/transport.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>140</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <HeartbeatInterval min="20ms" minsched="100ms" max="8s">1s</HeartbeatInterval>
    </Internal>
  </Domain>
</CycloneDDS>
