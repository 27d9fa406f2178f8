#!/usr/bin/env python3
"""128 agent processes and the coordinator on this host over Cyclone DDS on loopback (ctest -L
scale): `tasksync run --clock virtual` of a 128-agent ring must start (discovery, docs/transport.md),
finish, and equal `tasksync sim` byte for byte (timeseries.csv) and key for key (summary.json).

  scale_test.py TASKSYNC [N]      N agents (default 128)

The ring: Table I's four arms repeated (deploy/bench-distributed.sh's ring_scenario), eq. 25,
a constant 5 ms delay on every link (short: the coordinator's and agents' rings of steps are
sized by the sum of all links' delays), 0.5 s of scenario time."""
import json, os, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def ring(n, path):
    """The bench's ring_scenario for n agents, with a 5 ms delay on every link."""
    generator = subprocess.run(["bash", "-c", f'source <(sed -n "/^ring_scenario() {{/,/^}}/p" '
                                f'"{ROOT}/deploy/bench-distributed.sh") && ring_scenario {n} "{path}"'],
                               capture_output=True, text=True)
    if generator.returncode != 0:
        sys.exit(f"ring_scenario failed: {generator.stderr}")
    text = open(path).read()
    paper_delay = "delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}"
    if text.count(paper_delay) != n:
        sys.exit(f"ring_scenario wrote {text.count(paper_delay)} links with the paper's delay, expected {n}")
    open(path, "w").write(text.replace(paper_delay, "delay: {offset: 0.005}"))


def main():
    tasksync, n = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 128
    work = tempfile.mkdtemp(prefix="tasksync-scale-")
    scenario = os.path.join(work, f"ring{n}.yaml")
    ring(n, scenario)
    common = ["--set", "duration=0.5"]
    began = time.time()
    run = subprocess.run([tasksync, "run", scenario, "--clock", "virtual", "--timeout", "240",
                          "--run-id", f"scale{os.getpid()}", "--out", os.path.join(work, "run")] + common,
                         capture_output=True, text=True)
    run_wall = time.time() - began
    for line in run.stderr.splitlines():
        if "READY" in line or "clock probes took" in line:
            print(line)
    if run.returncode != 0:
        sys.exit(f"tasksync run failed ({run.returncode}):\n{run.stderr[-3000:]}")
    sim = subprocess.run([tasksync, "sim", scenario, "--out", os.path.join(work, "sim")] + common,
                         capture_output=True, text=True)
    if sim.returncode != 0:
        sys.exit(f"tasksync sim failed:\n{sim.stderr[-2000:]}")
    print(f"{n} agents: run --clock virtual {run_wall:.1f} s wall (launch to exit)")

    def read(kind, name):
        with open(os.path.join(work, kind, name)) as f:
            return f.read()
    failures = []
    if read("run", "timeseries.csv") != read("sim", "timeseries.csv"):
        failures.append("timeseries.csv differs from sim's")
    a, b = json.loads(read("run", "summary.json")), json.loads(read("sim", "summary.json"))
    if a["status"] != "ok":
        failures.append(f"status {a['status']}: {a.get('error')}")
    if len(a["agents"]) != n or len(a["links"]) != 2 * n:
        failures.append(f"summary.json has {len(a['agents'])} agents and {len(a['links'])} links, "
                        f"expected {n} and {2 * n}")
    # What only a run over DDS has (as Distributed.VirtualClockRunEqualsSim compares).
    for key in ("mode", "wall_seconds", "run_id", "telemetry_invalid", "telemetry_dropped", "rejected", "warnings",
                "telemetry_gaps", "coordinator_gap", "telemetry_unsent", "live_graph"):
        a.pop(key, None)
        b.pop(key, None)
    for agent in a["agents"].values():
        for key in ("clock_offset_s", "clock_offset_rtt_s", "clock_offset_exchanges", "clock_offset_warning"):
            agent.pop(key, None)
    wall_keys = ("dds_deadline_missed", "dds_liveliness_lost", "network_latency_p50", "network_latency_p99",
                 "network_latency_max", "clock_offset_correction", "network_latency_corrected_p50",
                 "network_latency_corrected_p99", "network_latency_corrected_max")
    for link in a["links"] + b["links"]:
        for key in wall_keys:
            link.pop(key, None)
    if a != b:
        diff = [k for k in set(a) | set(b) if a.get(k) != b.get(k)]
        failures.append(f"summary.json differs from sim's in {sorted(diff)}")
    if failures:
        sys.exit("FAILED: " + "; ".join(failures))
    print("summary.json complete and equal to sim's; timeseries.csv byte-equal")


if __name__ == "__main__":
    main()
