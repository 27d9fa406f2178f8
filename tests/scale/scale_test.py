#!/usr/bin/env python3
"""N agent processes and the coordinator on this host over Cyclone DDS on loopback (ctest -L
scale): `tasksync run --clock virtual` of a shipped fleet must start (discovery, docs/transport.md),
finish, and equal `tasksync sim` byte for byte (timeseries.csv) and key for key (summary.json).

  scale_test.py TASKSYNC SCENARIO N [DURATION]   the fleet with fleet.count=N (DURATION s, default 0.5)

SCENARIO is a shipped fleet (deploy/scenarios/fleet-ring-16.yaml, fleet-128.yaml): its links
come from its topology, with the paper-shaped delays it ships with."""
import json, os, subprocess, sys, tempfile, time


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    tasksync, scenario, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    duration = sys.argv[4] if len(sys.argv) > 4 else "0.5"
    work = tempfile.mkdtemp(prefix="tasksync-scale-")
    common = ["--set", f"fleet.count={n}", "--set", f"duration={duration}"]
    check = subprocess.run([tasksync, "check", scenario, "--json"] + common, capture_output=True, text=True)
    if check.returncode != 0:
        sys.exit(f"tasksync check failed ({check.returncode}):\n{check.stderr}")
    links = len(json.loads(check.stdout)["links"])
    began = time.time()
    run = subprocess.run([tasksync, "run", scenario, "--clock", "virtual", "--timeout", "600",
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
    if len(a["agents"]) != n or len(a["links"]) != links:
        failures.append(f"summary.json has {len(a['agents'])} agents and {len(a['links'])} links, "
                        f"expected {n} and {links}")
    # What only a run over DDS has (as Distributed.VirtualClockRunEqualsSim compares).
    for key in ("mode", "wall_seconds", "run_id", "telemetry_invalid", "telemetry_dropped", "rejected", "warnings",
                "telemetry_gaps", "coordinator_gap", "telemetry_unsent", "live_graph"):
        a.pop(key, None)
        b.pop(key, None)
    for agent in a["agents"].values():
        for key in ("clock_offset_s", "clock_offset_rtt_s", "clock_offset_exchanges", "clock_offset_warning"):
            agent.pop(key, None)
    wall_keys = ("dds_deadline_missed", "dds_liveliness_lost", "dds_arrivals_overflowed", "network_latency_p50", "network_latency_p99",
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
