#!/usr/bin/env python3
"""Writes the docker-compose file of one scenario: the coordinator and one service per agent, each
a container of the tasksync image running one `tasksync` process (docs/deploy.md, Containers).

  deploy/docker/compose.py SCENARIO [--set KEY=VALUE]... [--network host|bridge]
                           [--subnet CIDR] [--tasksync FILE] [-o FILE]

The agents come from `tasksync check SCENARIO --set ... --json` (its contract: agent ids in
scenario order), by default run in the image the deployment runs (TASKSYNC_IMAGE, tasksync), so
a fleet's `--set fleet.count=N` gives N agent services. --tasksync FILE runs that binary instead.

  host     every container in the host's network namespace: DDS on loopback as `tasksync run`
           (loopback.xml); one host.
  bridge   each container on an internal compose bridge network at an address of --subnet
           (default 10.213.0.0/16: the coordinator .2, the agents from .3 in scenario order),
           unicast discovery to every address (container-unicast.xml, TASKSYNC_PEERS); the
           layout of multi-host container networks.

Written with the stdlib only, as YAML that docker-compose 1.29 reads (format 2.4). The scenario's
directory is mounted (scenarios `extends:` their neighbours), as is deploy/cyclonedds/, so edits
need no image rebuild; a change of the agents needs the file written again. Exit status 2 on bad
input, naming it; a bad scenario: the message and status of `tasksync check`.
"""
import argparse
import ipaddress
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENARIOS_IN_CONTAINER = "/etc/tasksync/scenarios"
CONFIGS_IN_CONTAINER = "/etc/tasksync/cyclonedds"


def fail(message):
    print(f"compose.py: {message}", file=sys.stderr)
    sys.exit(2)


def quoted(value):
    """A YAML double-quoted scalar (JSON's string syntax is YAML's); `$` doubled where compose
    must not read a variable."""
    return json.dumps(value)


def literal(value):
    """A value from the scenario or the command line: compose interpolates `${...}`, so `$` is `$$`."""
    return quoted(value.replace("$", "$$"))


def flow(items):
    return "[" + ", ".join(items) + "]"


def check_scenario(scenario, sets, tasksync):
    """The scenario as `tasksync check --json` reads it (exits with check's status on bad input)."""
    set_args = [a for s in sets for a in ("--set", s)]
    if tasksync:
        command = [tasksync, "check", scenario, *set_args, "--json"]
    else:
        image = os.environ.get("TASKSYNC_IMAGE", "tasksync")
        inside = f"{SCENARIOS_IN_CONTAINER}/{os.path.basename(scenario)}"
        command = ["docker", "run", "--rm", "--pull", "never", "--network", "none",
                   "-v", f"{os.path.dirname(scenario)}:{SCENARIOS_IN_CONTAINER}:ro",
                   image, "check", inside, *set_args, "--json"]
    try:
        done = subprocess.run(command, stdout=subprocess.PIPE, text=True)
    except OSError as e:
        fail(f"cannot run {command[0]}: {e.strerror} (--tasksync FILE, or docker and the image)")
    if done.returncode == 125 and not tasksync:  # docker's own failure, not check's
        fail(f"docker run {image} failed (above): build the image first, or pass --tasksync FILE")
    if done.returncode != 0:
        sys.exit(done.returncode)
    try:
        checked = json.loads(done.stdout)
        ids = [int(a["id"]) for a in checked["agents"]]
    except (ValueError, KeyError, TypeError) as e:
        fail(f"{' '.join(command)}: expected the JSON of `tasksync check --json`, got {e!r}")
    if not ids:
        fail(f"{scenario}: no agents")
    return checked


def addresses(subnet, count):
    """`count` host addresses of `subnet` after the gateway Docker takes (the first)."""
    try:
        network = ipaddress.IPv4Network(subnet)
    except ValueError as e:
        fail(f"--subnet: expected an IPv4 network such as 10.213.0.0/16, got {subnet!r} ({e})")
    if network.num_addresses - 3 < count:
        fail(f"--subnet {subnet}: {network.num_addresses - 3} container addresses, {count} needed")
    hosts = network.hosts()
    next(hosts)  # the gateway
    return [str(next(hosts)) for _ in range(count)]


def compose_file(checked, scenario, sets, network, subnet):
    agents = checked["agents"]
    bridge = network == "bridge"
    inside = f"{SCENARIOS_IN_CONTAINER}/{os.path.basename(scenario)}"
    # Chosen when the deployment starts (docs/deploy.md lists them): the same for every process.
    run = ['--run-id', quoted("${TASKSYNC_RUN_ID:-compose}"), '--clock', quoted("${TASKSYNC_CLOCK:-realtime}")]
    run += [a for s in sets for a in ("--set", literal(s))]
    address = dict(zip(["coordinator"] + [f"agent{a['id']}" for a in agents],
                       addresses(subnet, len(agents) + 1))) if bridge else {}
    mounts = [f"{os.path.dirname(scenario)}:{SCENARIOS_IN_CONTAINER}:ro",
              f"{os.path.join(ROOT, 'deploy', 'cyclonedds')}:{CONFIGS_IN_CONTAINER}:ro"]
    config = "container-unicast.xml" if bridge else "loopback.xml"
    ids = ", ".join(str(a["id"]) for a in agents)
    setting = "".join(f" --set {s}" for s in sets)
    lines = [
        f"# Written by deploy/docker/compose.py from {scenario}{setting}:",
        f"# scenario {checked['name']!r}, the coordinator and agents {ids}, one container each,",
        f"# {network} networking. Write it again when the scenario's agents change. docs/deploy.md, Containers.",
        "#",
        "#   docker-compose -f THIS_FILE up        then   docker-compose -f THIS_FILE down --remove-orphans",
        'version: "2.4"',
        "",
        "x-tasksync: &tasksync",
        '  image: "${TASKSYNC_IMAGE:-tasksync}"',
    ]
    if not bridge:
        lines += ["  network_mode: host"]
    lines += [
        "  # tini as PID 1 passes the SIGTERM of `down` to tasksync, which then writes what it has.",
        "  init: true",
        "  # SCHED_FIFO and locked memory for the 1 kHz loop; without them the agents warn and run",
        "  # SCHED_OTHER.",
        "  cap_add: [SYS_NICE, IPC_LOCK]",
        "  volumes:",
        *[f"    - {literal(m)}" for m in mounts],
        "  environment:",
        f'    TASKSYNC_DDS_CONFIG: "${{TASKSYNC_DDS_CONFIG:-{CONFIGS_IN_CONTAINER}/{config}}}"',
        "    TASKSYNC_IFACE:",
    ]
    if bridge:
        lines += ["    # Every container's address: Cyclone sends its discovery to each (no multicast).",
                  f"    TASKSYNC_PEERS: {quoted(','.join(address.values()))}"]
    else:
        lines += ["    TASKSYNC_PEERS:"]
    lines += [
        "",
        "x-agent: &agent",
        "  <<: *tasksync",
        "  # A real-time CPU budget per second where the kernel budgets it per cgroup (docs/deploy.md,",
        "  # Real time); 0s asks for none.",
        '  cpu_rt_runtime: "${TASKSYNC_RT_RUNTIME:-0s}"',
        "  depends_on:",
        "    coordinator:",
        "      condition: service_healthy",
        "",
        "services:",
        "  coordinator:",
        "    <<: *tasksync",
        "    # It takes every agent's telemetry: the CPU weight of as many agents, so that where the",
        "    # containers compete for the cores it keeps their pace and no backlog builds up.",
        f"    cpu_shares: {min(1024 * len(agents), 262144)}",
        "    command: " + flow(['coordinator', quoted(inside), '--out', '/out', *run,
                                '--status-port', quoted("${TASKSYNC_STATUS_PORT:-18080}")]),
        "    volumes:",
        *[f"      - {literal(m)}" for m in mounts],
        f'      - "${{TASKSYNC_OUT:-{os.path.join(ROOT, "runs", "compose").replace("$", "$$")}}}:/out"',
        "    # Healthy once the coordinator serves its live view: up, on DDS, waiting for the agents'",
        "    # READY. The agents start only then.",
        "    healthcheck:",
        '      test: ["CMD", "bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/${TASKSYNC_STATUS_PORT:-18080}'
        " && printf 'GET /status HTTP/1.0\\\\r\\\\n\\\\r\\\\n' >&3 && grep -q '^HTTP/1.. 200' <&3\"]",
        "      interval: 1s",
        "      timeout: 3s",
        "      retries: 30",
    ]
    if bridge:
        lines += ["    networks:", f"      default: {{ipv4_address: {address['coordinator']}}}"]
    for a in agents:
        name = f"agent{a['id']}"
        lines += [
            f"  {name}:  # {a['plant']}, {a['dof']} joints",
            "    <<: *agent",
            "    command: " + flow(['agent', quoted(inside), '--id', quoted(str(a['id'])), *run]),
        ]
        if bridge:
            lines += ["    networks:", f"      default: {{ipv4_address: {address[name]}}}"]
    if bridge:
        lines += [
            "",
            "networks:",
            "  # Internal: no gateway out, so the DDS traffic stays between the containers.",
            "  default:",
            "    internal: true",
            "    ipam:",
            f"      config: [{{subnet: {subnet}}}]",
        ]
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE",
                        help="passed to `tasksync check` and to every process")
    parser.add_argument("--network", choices=["host", "bridge"], default="host")
    parser.add_argument("--subnet", default="10.213.0.0/16", help="bridge: the compose network's addresses")
    parser.add_argument("--tasksync", metavar="FILE", help="read the scenario with this binary, not the image")
    parser.add_argument("-o", "--out", metavar="FILE", help="the compose file (default: standard output)")
    args = parser.parse_args()
    scenario = os.path.abspath(args.scenario)
    if not os.path.isfile(scenario):
        fail(f"{args.scenario}: no such scenario file")
    for s in args.sets:
        if "=" not in s:
            fail(f"--set {s}: expected KEY=VALUE")
    checked = check_scenario(scenario, args.sets, args.tasksync)
    text = compose_file(checked, scenario, args.sets, args.network, args.subnet)
    if args.out:
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        with open(args.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
