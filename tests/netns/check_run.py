#!/usr/bin/env python3
"""Checks a deploy/netns/lan.sh run directory; exits 1 naming every criterion that fails.

  check_run.py paper DIR       the paper's eq. 25 run over 4 hosts: the criteria of
                               tests/distributed/integration_test.cpp's RealtimeClockConverges
  check_run.py partition DIR   one link cut for a while mid-run: the cut happened, the agents
                               stayed bounded and re-synchronized after it healed
  check_run.py short DIR       a short run: it completed with every step
  check_run.py fleet DIR       32 agents (fleet-ring-16) over 8 hosts in blocks, virtual clock: every step of every
                               agent recorded, each host ran its block of 4
Every real-time mode also checks the clock offsets: the namespaces share one kernel clock, so each
estimate must lie within its own error bound, round trip / 2, of zero.
"""
import csv
import json
import math
import re
import sys
from collections import defaultdict

# Bounds of tests/distributed/integration_test.cpp's real-time test.
TRACKING_FINAL = 2e-2   # [m]
SYNC_MAX_AFTER_10S = 5e-2  # [m]
failures = []


def expect(ok, what):
    if not ok:
        failures.append(what)


def load(directory):
    with open(f"{directory}/summary.json") as f:
        return json.load(f)


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def pair_errors(directory, summary):
    """Sync error |X_b - X_a| of every neighbour pair at every timeseries.csv row: {(a, b): [(t, e)]}."""
    at = defaultdict(dict)
    for r in rows(f"{directory}/timeseries.csv"):
        at[float(r["t"])][int(r["agent"])] = (float(r["x0"]), float(r["x1"]))
    errors = defaultdict(list)
    for t in sorted(at):
        for p in summary["pairs"]:
            a, b = at[t][p["a"]], at[t][p["b"]]
            errors[(p["a"], p["b"])].append((t, math.hypot(b[0] - a[0], b[1] - a[1])))
    return errors


def check_common(summary, steps):
    expect(summary["status"] == "ok", f"status {summary['status']}: {summary.get('error')}")
    expect(summary["clock"] == "realtime", f"clock {summary['clock']}")
    expect(summary["steps"] == steps, f"steps {summary['steps']}, expected {steps}")
    expect(summary["warnings"] == [], f"warnings {summary['warnings']}")
    for id, agent in summary["agents"].items():
        offset, rtt = agent["clock_offset_s"], agent["clock_offset_rtt_s"]
        expect(agent["clock_offset_exchanges"] >= 1, f"agent {id}: no clock exchange")
        expect(offset is not None and rtt is not None and abs(offset) <= rtt / 2 + 1e-9,
               f"agent {id}: clock offset {offset} s beyond its bound rtt/2 = {rtt} / 2 s on one kernel clock")
    for loop in summary["loop"].values():
        expect(loop["steps"] == steps, f"loop steps {loop['steps']}, expected {steps}")


def check_tracking(summary):
    for id, agent in summary["agents"].items():
        error = agent["tracking_error_final"]
        expect(error < TRACKING_FINAL, f"agent {id}: tracking_error_final {error}")


def check_paper(directory):
    s = load(directory)
    check_common(s, 20001)
    check_tracking(s)
    for p in s["pairs"]:
        error = p["sync_error_max_after_10s"]
        expect(error < SYNC_MAX_AFTER_10S, f"pair {p['a']}-{p['b']}: sync_error_max_after_10s {error}")
    expect(len(s["loop"]) == 4, f"{len(s['loop'])} loop reports")
    for l in s["links"]:
        link = f"link {l['from']}->{l['to']}"
        expect(l["received"] > 19000, f"{link}: received {l['received']}")
        expect(l["delay_measured_p50"] >= 0.1, f"{link}: delay_measured_p50 {l['delay_measured_p50']}")
        expect(l["network_latency_p50"] > 0, f"{link}: network_latency_p50 {l['network_latency_p50']}")
    # The delay the controller saw follows the configured T(t) within 1 ms (the 1 kHz step) plus
    # the real latency, at the 99th percentile, once t >= T(t) (before, the law uses r_j(0)).
    excess = defaultdict(list)
    for r in rows(f"{directory}/links.csv"):
        if r["delay_effective"] == "" or float(r["t"]) < float(r["delay_configured"]):
            continue
        off = abs(float(r["delay_effective"]) - float(r["delay_configured"]))
        excess[(int(r["from"]), int(r["to"]))].append(off)
    for l in s["links"]:
        e = sorted(excess[(l["from"], l["to"])])
        expect(len(e) > 1800, f"link {l['from']}->{l['to']}: {len(e)} links.csv rows")
        if e:
            p99 = e[len(e) * 99 // 100]
            expect(p99 <= 0.001 + l["network_latency_p99"],
                   f"link {l['from']}->{l['to']}: effective delay off by {p99} s at p99")
    hosts = rows(f"{directory}/lan/hosts.csv")
    expect([h["agents"] for h in hosts] == ["1", "2", "3", "4"], f"placement {[h['agents'] for h in hosts]}")


def check_partition(directory):
    s = load(directory)
    check_common(s, 20001)
    cuts = rows(f"{directory}/lan/cuts.csv")
    expect(len(cuts) == 1, f"{len(cuts)} cuts recorded")
    if len(cuts) != 1:
        return
    cut, heal = float(cuts[0]["t_cut"]), float(cuts[0]["t_heal"])
    hosts = {h["host"]: int(h["agents"]) for h in rows(f"{directory}/lan/hosts.csv")}
    a, b = hosts[cuts[0]["host_a"]], hosts[cuts[0]["host_b"]]
    expect(heal - cut >= 2.9, f"cut lasted {heal - cut} s")
    # The cut was real: the two directions between a and b lost its ~3000 samples and the law
    # used ever older ones; the other links lost far fewer.
    for l in s["links"]:
        link = f"link {l['from']}->{l['to']}"
        if {l["from"], l["to"]} == {a, b}:
            expect(l["lost"] > 2000, f"{link}: lost {l['lost']} across the cut")
            expect(l["effective_delay_max"] > 2.5, f"{link}: effective_delay_max {l['effective_delay_max']}")
        else:
            expect(l["lost"] < 500, f"{link}: lost {l['lost']} outside the cut")
    # Fresh samples flow again: once every sample sent after the heal can have played (T <= 1.1 s),
    # the cut link's effective delay is back on the configured one.
    for r in rows(f"{directory}/links.csv"):
        if {int(r["from"]), int(r["to"])} == {a, b} and float(r["t"]) >= heal + 1.2 and r["delay_effective"] != "":
            off = abs(float(r["delay_effective"]) - float(r["delay_configured"]))
            if off > 0.01:
                failures.append(f"link {r['from']}->{r['to']} at t = {r['t']}: effective delay {off} s off "
                                "after the heal")
                break
    # Bounded during the cut (twice the converged bound), synchronized again after the heal.
    check_tracking(s)
    for (pa, pb), series in pair_errors(directory, s).items():
        during = max(e for t, e in series if cut <= t <= heal)
        after = max(e for t, e in series if t >= heal + 1.0)
        expect(during < 2 * SYNC_MAX_AFTER_10S, f"pair {pa}-{pb}: sync error {during} m during the cut")
        expect(after < SYNC_MAX_AFTER_10S, f"pair {pa}-{pb}: sync error {after} m after the heal")
    # The uplinks were rate-limited by tbf, and traffic went through it.
    with open(f"{directory}/lan/network-stats.txt") as f:
        stats = f.read()
    tbf = re.findall(r"^qdisc tbf .*\n Sent (\d+) bytes", stats, re.MULTILINE)
    expect(len(tbf) == 4, f"{len(tbf)} hosts of 4 had a tbf qdisc")
    expect(all(int(sent) > 0 for sent in tbf), f"a tbf qdisc carried nothing: {tbf} bytes")


def check_short(directory):
    s = load(directory)
    check_common(s, round(s["duration"] / s["dt"]) + 1)


def check_fleet(directory):
    s = load(directory)
    steps = round(s["duration"] / s["dt"]) + 1
    expect(s["status"] == "ok", f"status {s['status']}: {s.get('error')}")
    expect(s["clock"] == "virtual", f"clock {s['clock']}")
    expect(s["steps"] == steps, f"steps {s['steps']}, expected {steps}")
    expect(sorted(map(int, s["agents"])) == list(range(1, 33)), f"agents {sorted(s['agents'])}")
    expect(not s["telemetry_gaps"], f"steps recorded without their agent: {s['telemetry_gaps']}")
    expect(s["warnings"] == [], f"warnings {s['warnings']}")
    for l in s["links"]:
        expect(l["received"] == steps, f"link {l['from']}->{l['to']}: received {l['received']} of {steps}")
    # Blocks: agents 4h-3..4h on host h.
    hosts = rows(f"{directory}/lan/hosts.csv")
    placed = [h["agents"] for h in hosts]
    expect(placed == [" ".join(str(a) for a in range(4 * h - 3, 4 * h + 1)) for h in range(1, 9)],
           f"placement {placed}")


if __name__ == "__main__":
    mode, directory = sys.argv[1], sys.argv[2]
    {"paper": check_paper, "partition": check_partition, "short": check_short, "fleet": check_fleet}[mode](directory)
    for f in failures:
        print(f"FAILED: {f}")
    if failures:
        sys.exit(1)
    print(f"{mode}: every criterion holds")
