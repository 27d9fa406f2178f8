# The paper's delay scenario (paper-sim-delay25: eq. 25 under time-varying delays, 1 kHz real-time
# clock) as containers: the coordinator and 4 agents, one `tasksync` process each, over Cyclone DDS.
# docs/deploy.md, "Containers (docker-compose)".
#
#   docker build --network host -f deploy/docker/Dockerfile -t tasksync .
#   docker-compose -f deploy/docker/docker-compose.yml up      outputs in runs/compose/
#   docker-compose -f deploy/docker/docker-compose.yml down --remove-orphans
#
# Host networking: every container shares the host's network namespace, so DDS runs on loopback
# exactly as `tasksync run` does (deploy/cyclonedds/loopback.xml: lo only, no multicast, unicast
# peer 127.0.0.1). A Docker bridge drops multicast, so Cyclone's default discovery finds nobody,
# and each container would need the others' addresses; on one host there is nothing to gain from
# it. For bridge or multi-host networks: docker-compose.bridge.yml, in place of this file.
#
# Environment (all optional): TASKSYNC_IMAGE (tasksync), TASKSYNC_SCENARIO (a file of
# deploy/scenarios, paper-sim-delay25.yaml), TASKSYNC_CLOCK (realtime | virtual),
# TASKSYNC_RUN_ID (topic prefix, compose; give concurrent runs different ones), TASKSYNC_OUT
# (output directory on the host, runs/compose), TASKSYNC_DDS_CONFIG (Cyclone config as seen in
# the container, /etc/tasksync/cyclonedds/loopback.xml), TASKSYNC_STATUS_PORT (coordinator's
# live view on 127.0.0.1, 18080), TASKSYNC_RT_RUNTIME (each agent's real-time CPU budget per
# second, see x-agent; 0s).
version: "2.4"

x-tasksync: &tasksync
  image: ${TASKSYNC_IMAGE:-tasksync}
  network_mode: host
  # tini as PID 1 passes the SIGTERM of `down` to tasksync, which then writes what it has.
  init: true
  # SCHED_FIFO and locked memory for the 1 kHz loop; without them the agents warn and run
  # SCHED_OTHER (much later wake-ups on a busy host).
  cap_add: [SYS_NICE, IPC_LOCK]
  # Mounted, not baked in: edit a scenario or a config and run again without a rebuild.
  volumes:
    - ../scenarios:/etc/tasksync/scenarios:ro
    - ../cyclonedds:/etc/tasksync/cyclonedds:ro
  environment:
    # The Cyclone config: a file of the mounted deploy/cyclonedds/ or a shipped name
    # (docs/deploy.md). The variables some configs use pass through when set.
    TASKSYNC_DDS_CONFIG: ${TASKSYNC_DDS_CONFIG:-/etc/tasksync/cyclonedds/loopback.xml}
    TASKSYNC_IFACE:
    TASKSYNC_PEERS:

x-agent: &agent
  <<: *tasksync
  # Where the kernel gives real-time tasks a CPU budget per cgroup (CONFIG_RT_GROUP_SCHED, cgroup
  # v1: /sys/fs/cgroup/cpu/cpu.rt_runtime_us exists), a container gets none unless the daemon
  # runs with --cpu-rt-runtime (e.g. 950000) and the container asks for a share: set
  # TASKSYNC_RT_RUNTIME=200ms. 0s: none asked (the default, as daemons without it refuse any).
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
    # Healthy once the coordinator serves its live view: up, on DDS, waiting for the agents'
    # READY. The agents start only then.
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
