#!/usr/bin/env bash
# The live view's targets (docs/live-view.md): the page's update rate at N = 16 and N = 128 with
# a headless chromium open on it, and the agents' deadline misses of the same real-time run with
# and without the page. Needs a build (deploy/build.sh), /usr/bin/chromium and
# tests/browser/node_modules (npm ci there). Prints one line per run; timings are the machine's
# of the moment: read them as ratios within one invocation.
#   deploy/bench-live.sh [WORK_DIR]      (default build/bench-live)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
tasksync=$root/build/agent/cli/tasksync
work=${1:-$root/build/bench-live}
scenarios=$root/deploy/scenarios
mkdir -p "$work"

load() { echo "   load average: $(cut -d' ' -f1-3 /proc/loadavg)"; }

misses() {  # deadline misses / steps over every agent of a run directory
  python3 -c "
import json, sys
loop = json.load(open(sys.argv[1] + '/summary.json'))['loop']
m, n = sum(a['deadline_misses'] for a in loop.values()), sum(a['steps'] for a in loop.values())
print(f'{m} deadline misses in {n} agent steps ({100 * m / n:.3f} %)')" "$1"
}

page() {  # page N CLOCK DURATION MEASURE_SECONDS SCENARIO [--set ...]
  local name=$1 clock=$2 duration=$3 measure=$4 scenario=$5
  shift 5
  rm -rf "$work/$name"
  node "$root/tests/browser/live_view_test.mjs" --tasksync "$tasksync" --scenario "$scenario" --clock "$clock" \
    --set duration="$duration" "$@" --out "$work/$name" --measure "$measure" 2>"$work/$name.log" | grep measure
}

echo "== N = 16, real time, 30 s, page open (measured over 15 s)"
page ring16-page realtime 30 15 "$scenarios/fleet-ring-16.yaml"
load
misses "$work/ring16-page"
echo "== N = 16, real time, 30 s, no page"
rm -rf "$work/ring16-nopage"
"$tasksync" run "$scenarios/fleet-ring-16.yaml" --clock realtime --set duration=30 --status-port 0 \
  --out "$work/ring16-nopage" >"$work/ring16-nopage.log" 2>&1
load
misses "$work/ring16-nopage"
# Real time at N = 128 is beyond two cores (docs/performance.md); under the virtual clock the
# coordinator records and sends steps as fast as the agents make them.
echo "== N = 128, virtual clock, 30 s, page open (measured over 10 s)"
page fleet128-page virtual 30 10 "$scenarios/fleet-128.yaml" --timeout 900
load
