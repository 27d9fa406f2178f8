# Bridge networking: the deployment of docker-compose.yml with each container in its own network
# namespace on a compose bridge network, DDS discovery by unicast to the other services' names
# (deploy/cyclonedds/container-unicast.xml, multicast off). The layout for multi-host container
# networks (an overlay network in place of the bridge, the same Cyclone config); on one host
# docker-compose.yml is simpler. Same environment variables as docker-compose.yml.
#
#   docker-compose -f deploy/docker/docker-compose.bridge.yml up
#   docker-compose -f deploy/docker/docker-compose.bridge.yml down --remove-orphans
#
# A file of its own, not an override: compose 1.29 cannot unset the other file's network_mode.
version: "2.4"

x-tasksync: &tasksync
  image: ${TASKSYNC_IMAGE:-tasksync}
  init: true
  cap_add: [SYS_NICE, IPC_LOCK]
  volumes:
    - ../scenarios:/etc/tasksync/scenarios:ro
    - ../cyclonedds:/etc/tasksync/cyclonedds:ro
  environment:
    # The Cyclone config: a file of the mounted deploy/cyclonedds/ or a shipped name
    # (docs/deploy.md). The variables some configs use pass through when set.
    TASKSYNC_DDS_CONFIG: ${TASKSYNC_DDS_CONFIG:-/etc/tasksync/cyclonedds/container-unicast.xml}
    TASKSYNC_IFACE:
    TASKSYNC_PEERS:
  # Docker's DNS answers the service names itself. A name it does not know yet (a container not
  # up) is not forwarded to the host's resolvers but to none, and the lookup gives up after 1 s
  # (Cyclone resolves each peer once, at start; the default would be 10 s per name).
  dns: 127.0.0.1
  dns_opt: ["timeout:1", "attempts:1"]

x-agent: &agent
  <<: *tasksync
  cpu_rt_runtime: ${TASKSYNC_RT_RUNTIME:-0s}
  depends_on:
    coordinator:
      condition: service_healthy

services:
  coordinator:
    <<: *tasksync
    command: [coordinator, "/etc/tasksync/scenarios/${TASKSYNC_SCENARIO:-paper-sim-delay25.yaml}",
              --out, /out, --run-id, "${TASKSYNC_RUN_ID:-compose}", --clock, "${TASKSYNC_CLOCK:-realtime}",
              --status-port, "${TASKSYNC_STATUS_PORT:-18080}"]
    volumes:
      - ../scenarios:/etc/tasksync/scenarios:ro
      - ../cyclonedds:/etc/tasksync/cyclonedds:ro
      - ${TASKSYNC_OUT:-../../runs/compose}:/out
    healthcheck:
      test: ["CMD", "bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/${TASKSYNC_STATUS_PORT:-18080}
             && printf 'GET /status HTTP/1.0\\r\\n\\r\\n' >&3 && grep -q '^HTTP/1.. 200' <&3"]
      interval: 1s
      timeout: 3s
      retries: 30

  agent1:
    <<: *agent
    command: [agent, "/etc/tasksync/scenarios/${TASKSYNC_SCENARIO:-paper-sim-delay25.yaml}", --id, "1",
              --run-id, "${TASKSYNC_RUN_ID:-compose}", --clock, "${TASKSYNC_CLOCK:-realtime}"]
  agent2:
    <<: *agent
    command: [agent, "/etc/tasksync/scenarios/${TASKSYNC_SCENARIO:-paper-sim-delay25.yaml}", --id, "2",
              --run-id, "${TASKSYNC_RUN_ID:-compose}", --clock, "${TASKSYNC_CLOCK:-realtime}"]
  agent3:
    <<: *agent
    command: [agent, "/etc/tasksync/scenarios/${TASKSYNC_SCENARIO:-paper-sim-delay25.yaml}", --id, "3",
              --run-id, "${TASKSYNC_RUN_ID:-compose}", --clock, "${TASKSYNC_CLOCK:-realtime}"]
  agent4:
    <<: *agent
    command: [agent, "/etc/tasksync/scenarios/${TASKSYNC_SCENARIO:-paper-sim-delay25.yaml}", --id, "4",
              --run-id, "${TASKSYNC_RUN_ID:-compose}", --clock, "${TASKSYNC_CLOCK:-realtime}"]

networks:
  # The compose network every service joins, where the service names resolve. Internal: no
  # gateway and no route out, so the DDS traffic stays between the containers.
  default:
    internal: true
