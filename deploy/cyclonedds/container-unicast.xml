<?xml version="1.0" encoding="UTF-8"?>
<!-- Containers on a bridge or multi-host network (deploy/docker/docker-compose.bridge.yml), one
     tasksync process per container: multicast off (Docker bridges and most overlay networks drop
     it), unicast discovery to the compose services by name, which Docker's DNS resolves on the
     compose network; TASKSYNC_IFACE names the interface (default eth0, the container's side of
     the network). A name that does not resolve yet (its container is not up) is skipped with a
     warning ("add_peer_addresses: agent3: unknown address"); that container, once up, resolves
     this one and announces itself, and this one answers, so the start order does not matter.
     One <Peer> per name: Cyclone drops the rest of a comma-separated list at its first unknown
     name. Containers with other names or known addresses: lan-unicast.xml and TASKSYNC_PEERS.
     docs/deploy.md, Containers. -->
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
        <Peer address="coordinator"/>
        <Peer address="agent1"/>
        <Peer address="agent2"/>
        <Peer address="agent3"/>
        <Peer address="agent4"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
