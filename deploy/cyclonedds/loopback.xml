<?xml version="1.0" encoding="UTF-8"?>
<!-- Default for `tasksync run` and every test: loopback only, no multicast, unicast discovery
     to 127.0.0.1. Left to itself Cyclone DDS picks the external interface and multicasts on it.
     MaxAutoParticipantIndex: Cyclone's default allows 9 processes per host; a run needs N + 1. -->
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
      <MaxAutoParticipantIndex>80</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
