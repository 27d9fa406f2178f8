<?xml version="1.0" encoding="UTF-8"?>
<!-- Containers on a bridge or multi-host network (docker-compose files of deploy/docker/compose.py
     with network bridge), one tasksync process per container: multicast off (Docker bridges and
     most overlay networks drop it), unicast discovery to every container's address in
     TASKSYNC_PEERS, comma-separated (Cyclone splits a peer address on commas, so one variable
     serves any number of containers; compose.py gives each container a fixed address and sets
     the list). A container not up yet gets the first announcements in vain; once up it announces
     itself to all, and they answer, so the start order does not matter. TASKSYNC_IFACE names
     the interface (default eth0, the container's side of the network). docs/deploy.md, Containers. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="${TASKSYNC_IFACE:-eth0}"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- One participant per container: each peer is probed on the ports of indices 0..9 only
           (the 80 of the host configs would mean 81 ports per peer). -->
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="${TASKSYNC_PEERS}"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
