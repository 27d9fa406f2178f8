#!/usr/bin/env bash
# Performance check (docs/performance.md): builds, runs the micro-benchmarks (medians of 5
# repetitions) and times the 20 s four-agent scenario paper-sim-delay25 in `tasksync sim` over
# several runs (median wall time). Prints everything and keeps the raw results in OUT.
#
#   deploy/bench.sh [RUNS] [OUT]    RUNS scenario runs (default 11), OUT (default runs/bench)
#
# Then deploy/bench-distributed.sh (raw results in OUT/distributed): the receive path (shim +
# jitter buffer), `tasksync run` on the virtual clock (4 agents, rings of 8/16/32), the real-time
# clock's loop lateness and the exchange latency against ddsperf. DISTRIBUTED=0 skips it; its own
# variables (RUNS_DISTRIBUTED -> its RUNS, FLEET_SIZES, RT_RUNS, ...) are passed through.
#
# By default it builds with deploy/build.sh into build/. BUILD_DIR=DIR builds into DIR instead
# (same configuration, JOBS parallel jobs, default nproc), e.g. to leave a shared build/ alone.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=${1:-11}
out=${2:-$root/runs/bench}

if [ -n "${BUILD_DIR:-}" ]; then
  build=$BUILD_DIR
  "$root/deploy/install-deps.sh"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j"${JOBS:-$(nproc)}" --target tasksync tasksync_bench tasksync_netem_bench tasksync_wire_bench
else
  build=$root/build
  "$root/deploy/build.sh"
fi
tasksync=$build/agent/cli/tasksync
bench=$build/tests/bench/tasksync_bench
scenario=$root/deploy/scenarios/paper-sim-delay25.yaml
mkdir -p "$out"

# Median of the numbers on stdin, one a line.
median() {
  sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) exit 1;
    if (NR % 2) print v[(NR + 1) / 2]; else printf "%.9g\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

echo "== machine"
echo "nproc:    $(nproc)"
echo "cpu:      $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)"
echo "kernel:   $(uname -r)"
echo "compiler: $(c++ --version | head -n 1)"
echo "load:     $(cut -d ' ' -f 1-3 /proc/loadavg)"

# A Google Benchmark binary, 5 repetitions: prints the medians, keeps OUT/NAME.json and .txt.
micro() {
  "$1" --benchmark_repetitions=5 --benchmark_display_aggregates_only=true \
    --benchmark_out="$out/$2.json" --benchmark_out_format=json | grep -E '^-|^Benchmark|_median' \
    | tee "$out/$2.txt"
}

echo
echo "== micro-benchmarks (median of 5 repetitions; raw results in $out/bench.json)"
micro "$bench" bench
step_ns=$(awk '$1 == "BM_AgentStep/links:3_median" { print $2 }' "$out/bench.txt")

echo
echo "== the rest of a real-time period: encode, validate, telemetry, DDS ($out/wire_bench.json)"
micro "$build/tests/bench/tasksync_wire_bench" wire_bench

echo
echo "== tasksync sim $(basename "$scenario"), $runs runs"
"$tasksync" sim "$scenario" --out "$out/sim-warmup" >/dev/null  # warms the page cache
: >"$out/wall_seconds.txt"
: >"$out/process_seconds.txt"
for i in $(seq "$runs"); do
  # /usr/bin/time: the whole process (YAML load, start-up, output); summary.json: the run itself.
  /usr/bin/time -f '%e %U %S' -o "$out/time.txt" \
    "$tasksync" sim "$scenario" --out "$out/sim-$i" >/dev/null
  cat "$out/time.txt" >>"$out/process_seconds.txt"
  sed -n 's/.*"wall_seconds": \([0-9.eE+-]*\).*/\1/p' "$out/sim-$i/summary.json" \
    >>"$out/wall_seconds.txt"
done
rm -f "$out/time.txt"
echo "summary.json wall_seconds, median: $(median <"$out/wall_seconds.txt") s" \
  "(min $(sort -g "$out/wall_seconds.txt" | head -n 1), max $(sort -g "$out/wall_seconds.txt" | tail -n 1))"
echo "process wall (/usr/bin/time), median: $(cut -d ' ' -f 1 "$out/process_seconds.txt" | median) s," \
  "user $(cut -d ' ' -f 2 "$out/process_seconds.txt" | median) s, sys $(cut -d ' ' -f 3 "$out/process_seconds.txt" | median) s"
if command -v hyperfine >/dev/null; then
  hyperfine --warmup 1 --runs "$runs" --style basic --export-json "$out/hyperfine.json" \
    "'$tasksync' sim '$scenario' --out '$out/sim-hyperfine'" | grep -E 'Time|Range'
  echo "hyperfine median: $(grep -o '"median": *[0-9.eE+-]*' "$out/hyperfine.json" | head -n 1 | sed 's/.*: *//') s"
else
  echo "hyperfine not installed (apt-get install hyperfine): skipped"
fi

# The targets of docs/performance.md.
wall=$(median <"$out/wall_seconds.txt")
verdict() { awk -v v="$1" -v limit="$2" 'BEGIN { print (v != "" && v <= limit) ? "met" : "NOT met" }'; }
echo
echo "== targets"
echo "one 3-link agent step <= 3000 ns: ${step_ns:-?} ns, $(verdict "$step_ns" 3000)"
echo "20 s scenario <= 0.2 s wall (>= 100x real time): $wall s, $(verdict "$wall" 0.2)"

# ---- distributed runtime and receive path (deploy/bench-distributed.sh) ----------------------
if [ "${DISTRIBUTED:-1}" != 0 ]; then
  echo
  echo "==== deploy/bench-distributed.sh"
  BUILD_DIR=$build RUNS=${RUNS_DISTRIBUTED:-5} "$root/deploy/bench-distributed.sh" "$out/distributed"
fi
