#!/usr/bin/env bash
# Soak test (docs/reliability.md), outside CI: eight agents and the coordinator in real time for
# SOAK_SECONDS (default 600) over DDS on loopback, the resident memory of every process sampled
# every 10 s. Prints the growth per process from the end of the first minute to the end and over
# the second half (a leak keeps growing there), the loop's deadline misses and lateness, and
# whether they stay within the stated bounds:
#   resident memory growth <= SOAK_RSS_BOUND_KB (default 2048) per process after the first minute;
#   deadline misses <= 1 % of periods per agent (a storm would be far more).
# Usage: deploy/soak.sh [OUT_DIR]      Environment: BUILD_DIR (default build/), SOAK_SECONDS.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
tasksync=$build/agent/cli/tasksync
seconds=${SOAK_SECONDS:-600}
bound_kb=${SOAK_RSS_BOUND_KB:-2048}
out=${1:-$(mktemp -d /tmp/tasksync-soak-XXXXXX)}
[[ -x $tasksync ]] || "$root/deploy/build.sh"
mkdir -p "$out"
run_id="soak$$"

"$tasksync" run "$root/deploy/scenarios/fault-ring8.yaml" --clock realtime --set "duration=$seconds" \
  --run-id "$run_id" --out "$out/run" > "$out/run.log" 2>&1 &
runner=$!
trap 'kill $runner 2>/dev/null || true' EXIT INT TERM

echo "t_s,pid,role,rss_kb" > "$out/rss.csv"
start=$(date +%s)
reported=0
while kill -0 $runner 2>/dev/null; do
  now=$(( $(date +%s) - start ))
  for pid in $(pgrep -f -- "--run-id $run_id" || true); do
    role=$(tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null | awk '{for (i = 1; i <= NF; i++) if ($i == "--id") { print "agent-" $(i + 1); exit } } /coordinator/ { print "coordinator"; exit }')
    rss=$(awk '/VmRSS/ { print $2 }' "/proc/$pid/status" 2>/dev/null || true)
    [[ -n $role && -n $rss ]] && echo "$now,$pid,$role,$rss" >> "$out/rss.csv"
  done
  if (( now >= reported + 60 )); then
    reported=$now
    echo "soak: ${now} s of ${seconds} s" >&2
  fi
  sleep 10
done
wait $runner || { echo "soak: the run failed, see $out/run.log" >&2; tail -20 "$out/run.log" >&2; exit 1; }
trap - EXIT INT TERM

python3 - "$out" "$bound_kb" <<'EOF'
import csv, json, sys
out, bound = sys.argv[1], int(sys.argv[2])
rows = list(csv.DictReader(open(f"{out}/rss.csv")))
summary = json.load(open(f"{out}/run/summary.json"))
ok = summary["status"] == "ok"
print(f"soak: {summary['duration']:.0f} s in real time, status {summary['status']}, output in {out}")
print("| process | RSS at 60 s [kB] | RSS at the end [kB] | growth [kB] | growth over the second half [kB] |")
print("|---|---|---|---|---|")
half = int(rows[-1]["t_s"]) / 2
for role in sorted({r["role"] for r in rows}):
    mine = [r for r in rows if r["role"] == role]
    after = [r for r in mine if int(r["t_s"]) >= 60] or mine
    second = [r for r in mine if int(r["t_s"]) >= half] or mine
    first, last = int(after[0]["rss_kb"]), int(mine[-1]["rss_kb"])
    ok &= last - first <= bound
    print(f"| {role} | {first} | {last} | {last - first} | {last - int(second[0]['rss_kb'])} |")
print("| agent | periods | deadline misses | lateness p50 [us] | p99 [us] | max [ms] |")
print("|---|---|---|---|---|---|")
for id, loop in sorted(summary["loop"].items(), key=lambda kv: int(kv[0])):
    ok &= loop["deadline_misses"] <= 0.01 * loop["steps"]
    print(f"| {id} | {loop['steps']} | {loop['deadline_misses']} | {loop['lateness_p50'] * 1e6:.0f} "
          f"| {loop['lateness_p99'] * 1e6:.0f} | {loop['lateness_max'] * 1e3:.2f} |")
worst = max(p["sync_error_max_after_10s"] for p in summary["pairs"])
print(f"worst pair sync error after 10 s: {worst * 1e3:.2f} mm; edges dropped: "
      f"{sum(l['health']['dropped'] for l in summary['links'])}")
print(f"soak: {'within' if ok else 'OUTSIDE'} the bounds (RSS growth <= {bound} kB, misses <= 1 %)")
sys.exit(0 if ok else 1)
EOF
