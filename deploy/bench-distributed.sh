#!/usr/bin/env bash
# Performance of the receive path and the distributed runtime (docs/performance.md, sections
# "Receive path" to "Exchange latency"). Called by deploy/bench.sh after its own sections, or
# alone once the build exists:
#
#   deploy/bench-distributed.sh [OUT]     raw results in OUT (default runs/bench/distributed)
#
# Environment: BUILD_DIR (default build/), RUNS (virtual-clock runs of the 4-agent scenario,
# default 5), FLEET_RUNS (runs per fleet size and command, default 1), FLEET_SIZES (ring sizes,
# default "4 16 32 64 128"), RT_RUNS (20 s real-time runs, default 3), DDSPERF_SECONDS (ddsperf's ping beside
# each real-time run, default 22), RT_DOMAIN (DDS domain of the real-time runs, default 0; ddsperf
# uses the next one), RT_DDS_CONFIG (the Cyclone XML file of the real-time runs and their ddsperf,
# default deploy/cyclonedds/loopback.xml), SECTIONS (any of "netem virtual fleet realtime
# rt16", default all).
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
fleet_runs=${FLEET_RUNS:-1}
fleet_sizes=${FLEET_SIZES:-4 16 32 64 128}
rt_runs=${RT_RUNS:-3}
ddsperf_seconds=${DDSPERF_SECONDS:-22}
rt_domain=${RT_DOMAIN:-0}
rt_config=$(realpath "${RT_DDS_CONFIG:-$root/deploy/cyclonedds/loopback.xml}")
sections=${SECTIONS:-netem virtual fleet realtime rt16}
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
  echo "target: 20 s scenario in tasksync run <= 0.4 s wall, start-up apart (wall_seconds includes it): $run_wall s, $(verdict "$run_wall" 0.4)"
fi

# ---- 3. N agents: sim and run --clock virtual -------------------------------------------------
# deploy/scenarios/fleet-ring-16.yaml with fleet.count = N (an undirected ring: in-degree 2), and
# fleet-128.yaml itself (random balanced digraph of out-degree 2, perturbed arms). Every run's
# timeseries.csv is compared with sim's; start-up is launch to the coordinator's START; RSS is the
# peak of the sum over every tasksync process, sampled every 0.2 s.

# `tasksync ARGS...` under /usr/bin/time: TAG.time ("wall user sys" [s]), TAG.rss (peak summed
# resident set [kB]), TAG.err (stderr).
measured() {
  local tag=$1 pid peak=0 now
  shift
  /usr/bin/time -f '%e %U %S' -o "$tag.time" "$tasksync" "$@" >/dev/null 2>"$tag.err" &
  pid=$!
  while kill -0 "$pid" 2>/dev/null; do
    now=$(ps -C tasksync -o rss= | awk '{ s += $1 } END { print s + 0 }')
    if [ "$now" -gt "$peak" ]; then peak=$now; fi
    sleep 0.2
  done
  wait "$pid"
  echo "$peak" >"$tag.rss"
}
# One row: N, scenario, command, then medians over the runs of wall, start-up, CPU, RSS.
fleet_row() {
  local n=$1 name=$2 cmd=$3 tag=$4 w s c r
  w=$(for i in $(seq "$fleet_runs"); do cut -d ' ' -f 1 "$tag-$i.time"; done | median)
  s=$(for i in $(seq "$fleet_runs"); do
    sed -n 's/.*START \([0-9.]*\) s after this process started.*/\1/p' "$tag-$i.err"; done | median || echo -)
  c=$(for i in $(seq "$fleet_runs"); do awk '{ print $2 + $3 }' "$tag-$i.time"; done | median)
  r=$(for i in $(seq "$fleet_runs"); do cat "$tag-$i.rss"; done | median)
  printf '%-4s %-14s %-4s %-9s %-10s %-9s %-10s %-9s\n' "$n" "$name" "$cmd" "$w" "$s" "$c" \
    "$(awk -v c="$c" -v n="$n" 'BEGIN { printf "%.3f", c / n }')" "$(awk -v r="$r" 'BEGIN { printf "%.0f", r / 1024 }')"
}
if want fleet; then
  echo
  echo "== N agents, 20 s: sim against run --clock virtual, median of $fleet_runs (wall, start-up, CPU [s]; RSS [MB])"
  printf '%-4s %-14s %-4s %-9s %-10s %-9s %-10s %-9s\n' N scenario cmd wall start-up cpu cpu/agent rss_sum
  : >"$out/fleet.txt"
  for n in $fleet_sizes fleet-128; do
    if [ "$n" = fleet-128 ]; then file=$root/deploy/scenarios/fleet-128.yaml; name=fleet-128; n=128; set=()
    else file=$root/deploy/scenarios/fleet-ring-16.yaml; name=ring; set=(--set "fleet.count=$n"); fi
    for cmd in sim run; do
      for i in $(seq "$fleet_runs"); do
        measured "$out/$name$n-$cmd-$i" "$cmd" "$file" "${set[@]}" --out "$out/$name$n-$cmd-$i"
      done
      fleet_row "$n" "$name" "$cmd" "$out/$name$n-$cmd" | tee -a "$out/fleet.txt"
    done
    for i in $(seq "$fleet_runs"); do
      cmp -s "$out/$name$n-sim-$i/timeseries.csv" "$out/$name$n-run-$i/timeseries.csv" ||
        echo "NOT bit-for-bit: $name$n run $i differs from sim" | tee -a "$out/fleet.txt"
    done
  done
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

# ---- 6. real time at N = 16: deadline misses, CPU per agent step ------------------------------
# fleet-ring-16 on the 1 kHz clock. CPU per agent step: every process's user + sys (the
# coordinator and start-up included, so an upper bound) over 16 agents x 20 001 steps.
if want rt16; then
  echo
  echo "== fleet-ring-16 --clock realtime (20 s), $rt_runs runs"
  for i in $(seq "$rt_runs"); do
    measured "$out/rt16-$i" run "$root/deploy/scenarios/fleet-ring-16.yaml" --clock realtime --out "$out/rt16-$i"
  done
  python3 - "$out" "$rt_runs" <<'PY' | tee "$out/rt16.txt"
import json, statistics, sys
out, runs = sys.argv[1], int(sys.argv[2])
worst, cpu_us = [], []
for i in range(1, runs + 1):
    s = json.load(open(f"{out}/rt16-{i}/summary.json"))
    misses = {a: 100.0 * l["deadline_misses"] / l["steps"] for a, l in s["loop"].items()}
    wall, user, sys_ = (float(x) for x in open(f"{out}/rt16-{i}.time").read().split())
    steps = next(iter(s["loop"].values()))["steps"]
    cpu_us.append((user + sys_) / (len(misses) * steps) * 1e6)
    worst.append(max(misses.values()))
    print(f"run {i}: deadline misses per agent: median {statistics.median(misses.values()):.3f} %, worst "
          f"{worst[-1]:.3f} % (agent {max(misses, key=misses.get)}); CPU per agent step {cpu_us[-1]:.1f} us")
c = statistics.median(cpu_us)
print(f"target: <= 1 % deadline misses per agent: worst {max(worst):.3f} %, {'met' if max(worst) <= 1.0 else 'NOT met'}")
print(f"CPU per agent step (median over runs, incl. DDS, coordinator and start-up): {c:.1f} us -> "
      f"at most {1000.0 / c:.0f} agents per core at 1 kHz")
PY
fi
