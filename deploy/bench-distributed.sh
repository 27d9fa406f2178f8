#!/usr/bin/env bash
# Performance of the receive path and the distributed runtime (docs/performance.md, sections
# "Receive path" to "Exchange latency"). Called by deploy/bench.sh after its own sections, or
# alone once the build exists:
#
#   deploy/bench-distributed.sh [OUT]     raw results in OUT (default runs/bench/distributed)
#
# Environment: BUILD_DIR (default build/), RUNS (virtual-clock runs of the 4-agent scenario,
# default 5), RING_RUNS (runs per ring size and command, default 3), RING_SIZES (default
# "8 16 32"), RT_RUNS (20 s real-time runs, default 3), DDSPERF_SECONDS (ddsperf's ping beside
# each real-time run, default 22), RT_DOMAIN (DDS domain of the real-time runs, default 0; ddsperf
# uses the next one), RT_DDS_CONFIG (the Cyclone XML file of the real-time runs and their ddsperf,
# default deploy/cyclonedds/loopback.xml), SECTIONS (any of "netem virtual ring realtime",
# default all).
# Every DDS process stays on loopback: tasksync uses its built-in loopback config (the real-time
# runs: RT_DDS_CONFIG, given to ddsperf too as CYCLONEDDS_URI). Heavy parts run one at a time.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/runs/bench/distributed}
build=${BUILD_DIR:-$root/build}
tasksync=$build/agent/cli/tasksync
netem_bench=$build/tests/bench/tasksync_netem_bench
scenario=$root/deploy/scenarios/paper-sim-delay25.yaml
runs=${RUNS:-5}
ring_runs=${RING_RUNS:-3}
ring_sizes=${RING_SIZES:-8 16 32}
rt_runs=${RT_RUNS:-3}
ddsperf_seconds=${DDSPERF_SECONDS:-22}
rt_domain=${RT_DOMAIN:-0}
rt_config=$(realpath "${RT_DDS_CONFIG:-$root/deploy/cyclonedds/loopback.xml}")
sections=${SECTIONS:-netem virtual ring realtime}
mkdir -p "$out"
want() { case " $sections " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }

# Median of the numbers on stdin, one a line.
median() {
  sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) exit 1;
    if (NR % 2) print v[(NR + 1) / 2]; else printf "%.9g\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}
wall_of() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["wall_seconds"])' "$1"; }
verdict() { awk -v v="$1" -v limit="$2" 'BEGIN { print (v != "" && v <= limit) ? "met" : "NOT met" }'; }

echo "== machine"
echo "nproc: $(nproc); cpu: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1);" \
  "kernel: $(uname -r); load: $(cut -d ' ' -f 1-3 /proc/loadavg)"
echo "cyclone: $(dpkg-query -W -f '${Version}' cyclonedds-tools 2>/dev/null || echo '?')"

# ---- 1. receive path: shim + jitter buffer per sample; AgentNode ideal vs buffered ------------
if want netem; then
  echo
  echo "== receive path micro-benchmarks (median of 5 repetitions; raw: $out/netem_bench.json)"
  "$netem_bench" --benchmark_repetitions=5 --benchmark_display_aggregates_only=true \
    --benchmark_out="$out/netem_bench.json" --benchmark_out_format=json \
    | grep -E '^-|^Benchmark|_median' | tee "$out/netem_bench.txt"
  sample_ns=$(awk '$1 == "BM_ShimJitterSample_median" { print $2 }' "$out/netem_bench.txt")
  allocs=$(sed -n 's/^BM_ShimJitterSample_median.*allocs_per_sample=\([0-9.e+-]*\).*/\1/p' "$out/netem_bench.txt")
  ideal_ns=$(awk '$1 == "BM_NodeReceiveFinish/buffered:0_median" { print $2 }' "$out/netem_bench.txt")
  buffered_ns=$(awk '$1 == "BM_NodeReceiveFinish/buffered:1_median" { print $2 }' "$out/netem_bench.txt")
  echo "target: shim + jitter buffer <= 200 ns per sample: ${sample_ns:-?} ns, $(verdict "$sample_ns" 200);" \
    "allocations per sample in steady state: ${allocs:-?} ($(verdict "$allocs" 0))"
  echo "AgentNode begin + receive x2 + finish_step, agent 2: ideal links ${ideal_ns:-?} ns," \
    "buffered links ${buffered_ns:-?} ns, difference" \
    "$(awk -v a="$ideal_ns" -v b="$buffered_ns" 'BEGIN { printf "%.0f", b - a }') ns (2 links)"
fi

# ---- 2. distributed runtime, virtual clock: the 4-agent scenario -------------------------------
# One `tasksync run` = coordinator + 4 agent processes over Cyclone DDS on loopback.
if want virtual; then
  echo
  echo "== tasksync run $(basename "$scenario") (virtual clock), $runs runs"
  : >"$out/run_wall_seconds.txt"
  : >"$out/run_process_seconds.txt"
  for i in $(seq "$runs"); do
    /usr/bin/time -f '%e %U %S' -o "$out/time.txt" \
      "$tasksync" run "$scenario" --out "$out/run-$i" >/dev/null
    cat "$out/time.txt" >>"$out/run_process_seconds.txt"
    wall_of "$out/run-$i/summary.json" >>"$out/run_wall_seconds.txt"
  done
  rm -f "$out/time.txt"
  run_wall=$(median <"$out/run_wall_seconds.txt")
  echo "summary.json wall_seconds median: $run_wall s (min $(sort -g "$out/run_wall_seconds.txt" | head -n 1)," \
    "max $(sort -g "$out/run_wall_seconds.txt" | tail -n 1))"
  echo "whole process (/usr/bin/time) median: $(cut -d ' ' -f 1 "$out/run_process_seconds.txt" | median) s wall," \
    "user $(cut -d ' ' -f 2 "$out/run_process_seconds.txt" | median) s, sys $(cut -d ' ' -f 3 "$out/run_process_seconds.txt" | median) s (all processes)"
  echo "target: 20 s scenario in tasksync run <= 1 s wall: $run_wall s, $(verdict "$run_wall" 1.0)"
fi

# ---- 3. rings of N agents: sim and run ---------------------------------------------------------
# Full scenarios (not `extends:`: agents merge by id): the structure of paper-sim-base.yaml, the
# Table I arms of agents 1..4 repeated, an undirected ring with the paper's delay
# 0.6 + 0.5 sin(0.5 t) on every link, eq. 25, Ks 10, d 0.5.
ring_scenario() {
  python3 - "$1" "$2" <<'PY'
import sys
n, path = int(sys.argv[1]), sys.argv[2]
arms = [
    """    plant:
      type: planar_arm
      links:
        - {length: 1.2, mass: 1.1, inertia: 0.012}
        - {length: 0.9, mass: 0.8, inertia: 0.135}
        - {length: 0.8, mass: 0.5, inertia: 0.025}
    q0: [0.8, 1.2, 0.4]
    subtask: {type: joint_centering, gain: 20.0, joints: [1], targets: [1.0]}
""",
    """    plant:
      type: planar_arm
      links:
        - {length: 1.5, mass: 1.2, inertia: 0.24}
        - {length: 1.4, mass: 0.6, inertia: 0.12}
    q0: [0.5, 0.8]
""",
    """    plant:
      type: planar_arm
      links:
        - {length: 1.5, mass: 0.8, inertia: 0.035}
        - {length: 0.6, mass: 0.75, inertia: 0.08}
    q0: [-0.8, 1.8]
""",
    """    plant:
      type: planar_arm
      links:
        - {length: 0.9, mass: 1.1, inertia: 0.12}
        - {length: 0.8, mass: 0.9, inertia: 0.023}
        - {length: 0.7, mass: 0.8, inertia: 0.31}
    q0: [1.7, 1.6, 0.9]
    subtask: {type: manipulability, gain: 1.0}
""",
]
with open(path, "w") as f:
    f.write(f"""# Generated by deploy/bench-distributed.sh: {n} Table I arms on an undirected ring, eq. 25.
name: bench-ring{n}
description: {n} agents (Table I arms 1..4 repeated) on a ring, eq. 25 under 0.6 + 0.5 sin(t/2) s.
duration: 20.0
dt: 0.001
integrator: {{substeps: 1}}
output: {{sample_period: 0.01}}
trajectory:
  offset: [1.2, 1.0]
  amplitude: [0.5, 0.3]
  omega: [1.0, 1.0]
  phase: [0.0, 1.5707963267948966]
controller:
  Kt: 5.0
  Lambda: 10.0
  KJ: 2.0
  gamma_inv: {{inertial: 0.001, gravity: 1.0}}
  theta_hat0_scale: 0.8
sync: {{law: eq25, Ks: 10.0, d: 0.5}}
agents:
""")
    for i in range(1, n + 1):
        f.write(f"  - id: {i}\n" + arms[(i - 1) % 4])
    f.write("links:\n")
    for i in range(1, n + 1):
        j = i % n + 1
        f.write(f"  - {{between: [{i}, {j}], delay: {{offset: 0.6, terms: [{{amplitude: 0.5, omega: 0.5}}]}}}}\n")
PY
}
if want ring; then
  echo
  echo "== rings of N agents, eq. 25, paper delay on every link: wall seconds, median of $ring_runs"
  printf '%-4s %-10s %-12s %-12s %-14s %-12s\n' N command wall_seconds process_s user+sys_s per_agent_s
  : >"$out/ring.txt"
  for n in 4 $ring_sizes; do
    file=$out/ring$n.yaml
    ring_scenario "$n" "$file"
    "$tasksync" check "$file" >/dev/null
    for cmd in sim run; do
      : >"$out/ring$n-$cmd-wall.txt"
      : >"$out/ring$n-$cmd-proc.txt"
      for i in $(seq "$ring_runs"); do
        /usr/bin/time -f '%e %U %S' -o "$out/time.txt" \
          "$tasksync" "$cmd" "$file" --out "$out/ring$n-$cmd-$i" >/dev/null
        cat "$out/time.txt" >>"$out/ring$n-$cmd-proc.txt"
        wall_of "$out/ring$n-$cmd-$i/summary.json" >>"$out/ring$n-$cmd-wall.txt"
      done
      w=$(median <"$out/ring$n-$cmd-wall.txt")
      p=$(cut -d ' ' -f 1 "$out/ring$n-$cmd-proc.txt" | median)
      c=$(awk '{ print $2 + $3 }' "$out/ring$n-$cmd-proc.txt" | median)
      printf '%-4s %-10s %-12s %-12s %-14s %-12s\n' "$n" "$cmd" "$w" "$p" "$c" \
        "$(awk -v w="$w" -v n="$n" 'BEGIN { printf "%.4f", w / n }')" | tee -a "$out/ring.txt"
    done
  done
  rm -f "$out/time.txt"
fi

# ---- 4. real-time clock: loop lateness; 5. exchange latency against ddsperf ------------------
# Each real-time run has ddsperf ping/pong beside it, on the same host at the same time with the
# same loopback config (the next DDS domain, so neither discovers the other): both latencies are
# measured under the same load. ddsperf runs 2 s longer than the 20 s of stepping, to cover the
# run's start-up; its first report (discovery, warm-up) is skipped.
if want realtime; then
  echo
  echo "== tasksync run $(basename "$scenario") --clock realtime (20 s), $rt_runs runs," \
    "each beside ddsperf ping/pong (64 B at 1 kHz, domain $((rt_domain + 1)))"
  echo "DDS config of tasksync and ddsperf: $rt_config"
  ddsperf_config=file://$rt_config
  for i in $(seq "$rt_runs"); do
    CYCLONEDDS_URI=$ddsperf_config ddsperf -i $((rt_domain + 1)) -D $((ddsperf_seconds + 3)) pong >"$out/ddsperf-pong-$i.txt" 2>&1 &
    pong=$!
    CYCLONEDDS_URI=$ddsperf_config ddsperf -i $((rt_domain + 1)) -D "$ddsperf_seconds" ping 1000Hz size 64 >"$out/ddsperf-ping-$i.txt" 2>&1 &
    ping=$!
    "$tasksync" run "$scenario" --clock realtime --domain "$rt_domain" --dds-config "$rt_config" --out "$out/rt-$i" >/dev/null
    wait "$ping" || true
    wait "$pong" || true
  done
  python3 - "$out" "$rt_runs" <<'PY' | tee "$out/realtime.txt"
import json, re, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
worst_p99, worst_miss = 0.0, 0.0
print(f"{'run':>3} {'agent':>5} {'p50_us':>8} {'p99_us':>8} {'max_us':>8} {'misses':>7} {'miss_%':>7} fifo")
lat = {}
for i in range(1, runs + 1):
    s = json.load(open(f"{out}/rt-{i}/summary.json"))
    for a, l in sorted(s["loop"].items(), key=lambda kv: int(kv[0])):
        miss = 100.0 * l["deadline_misses"] / l["steps"]
        worst_p99, worst_miss = max(worst_p99, l["lateness_p99"]), max(worst_miss, miss)
        print(f"{i:>3} {a:>5} {l['lateness_p50'] * 1e6:8.1f} {l['lateness_p99'] * 1e6:8.1f} "
              f"{l['lateness_max'] * 1e6:8.1f} {l['deadline_misses']:7d} {miss:7.3f} {l['sched_fifo']}")
    for k in s["links"]:
        lat.setdefault(f"{k['from']}->{k['to']}", []).append(
            (k["network_latency_p50"], k["network_latency_p99"], k["network_latency_max"], k["dds_arrivals_overflowed"]))
print(f"target: loop lateness p99 <= 200 us (every agent, every run): worst {worst_p99 * 1e6:.1f} us, "
      f"{'met' if worst_p99 <= 200e-6 else 'NOT met'}")
print(f"target: deadline misses <= 0.1 %: worst {worst_miss:.3f} %, {'met' if worst_miss <= 0.1 else 'NOT met'}")
print()
print("one-way latency of r_i (summary.json network_latency_*: publish -> arrival at the receiver), per link:")
print(f"{'link':>6} {'p50_us (runs)':>28} {'p99_us (runs)':>28} {'max_us':>8} {'overflowed':>10}")
for link, v in sorted(lat.items()):
    print(f"{link:>6} {' '.join(f'{x[0] * 1e6:8.1f}' for x in v):>28} "
          f"{' '.join(f'{x[1] * 1e6:8.1f}' for x in v):>28} {max(x[2] for x in v) * 1e6:8.1f} {sum(x[3] for x in v):10d}")
# ddsperf prints round-trip percentiles once a second; one way = round trip / 2, the median of
# the per-second values after the first.
def ddsperf(i, pct):
    text = open(f"{out}/ddsperf-ping-{i}.txt").read()
    return [float(v) for v in re.findall(rf" {pct}% ([0-9.]+)us", text)][1:]
print()
print(f"{'run':>3} {'tasksync p50_us':>15} {'p99_us':>8} {'ddsperf rtt p50_us':>18} {'p99_us':>8} "
      f"{'one-way p50_us':>14} {'ratio':>6}  (tasksync: median over links; ddsperf: over its 1 s reports)")
ours50, ours99, theirs = [], [], []
for i in range(1, runs + 1):
    p50 = statistics.median(v[i - 1][0] for v in lat.values()) * 1e6
    p99 = statistics.median(v[i - 1][1] for v in lat.values()) * 1e6
    rtt50, rtt99 = ddsperf(i, 50), ddsperf(i, 99)
    one_way = statistics.median(rtt50) / 2 if rtt50 else float("nan")
    ours50.append(p50); ours99.append(p99); theirs.append(one_way)
    print(f"{i:>3} {p50:15.1f} {p99:8.1f} {statistics.median(rtt50) if rtt50 else float('nan'):18.1f} "
          f"{statistics.median(rtt99) if rtt99 else float('nan'):8.1f} {one_way:14.1f} {p50 / one_way:6.2f}")
all_p50 = statistics.median(x[0] for v in lat.values() for x in v) * 1e6
one_way = statistics.median(theirs)
print(f"median over links and runs: tasksync p50 {all_p50:.1f} us, p99 {statistics.median(x[1] for v in lat.values() for x in v) * 1e6:.1f} us; "
      f"ddsperf one-way p50 (median over runs) {one_way:.1f} us: {all_p50 / one_way:.2f} x")
print(f"target: tasksync one-way p50 <= 1.5 x ddsperf one-way p50, measured in the same run: "
      f"{'met' if all_p50 <= 1.5 * one_way else 'NOT met'}")
PY
fi
