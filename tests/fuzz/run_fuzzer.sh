#!/usr/bin/env bash
# Builds every libFuzzer target with clang under ASan + UBSan, in a build directory of its own,
# in one go, and runs one of them from its seeds (docs/reliability.md, "Fuzzing" and "Hostile
# input"). CTest runs each target as `fuzz.<target>` (label fuzz), all on one build; by hand:
#
#   [TARGET=receive] tests/fuzz/run_fuzzer.sh [BUILD_DIR] [libFuzzer flags...]   BUILD_DIR default build-fuzz/
#
# TARGET: receive (the receive path), scenario, set, urdf, campaign or operator. Environment:
# RUNS inputs (default: the target's CI count below), MAX_SECONDS bound on the run (default
# 2100), JOBS parallel compile jobs (default 2). Fails when the target crashes, exceeds its
# per-input time or memory limit, or when the time bound stopped it before RUNS inputs. New
# inputs go to a scratch corpus, a failing input to BUILD_DIR/<target>-crash-* (or -timeout-*,
# -oom-*); the committed seeds are never changed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build-fuzz}
if [ $# -gt 0 ]; then shift; fi
target=${TARGET:-receive}

cxx=$(command -v clang++-14 || command -v clang++ || true)
cc=$(command -v clang-14 || command -v clang || true)
if [ -z "$cxx" ] || [ -z "$cc" ]; then
  echo "run_fuzzer.sh: clang not found; deploy/install-deps.sh installs clang-14 and libclang-rt-14-dev" >&2
  exit 1
fi
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DTASKSYNC_FUZZ=ON \
  -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target tasksync_receive_fuzzer tasksync_scenario_fuzzer tasksync_set_fuzzer \
  tasksync_urdf_fuzzer tasksync_campaign_fuzzer tasksync_operator_fuzzer tasksync_scenario_dict

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
seeds=$scratch/seeds
mkdir -p "$seeds" "$scratch/corpus"
deploy=$root/deploy
regressions=$root/tests/fuzz/regressions
# Per target: CI input count, longest input [bytes], per-input limits (-timeout [s],
# -rss_limit_mb, -malloc_limit_mb; docs/reliability.md#the-limits says how they map to the
# release build's 256 MB and 5 s) and seeds. The seeds are made from the shipped files here, so
# that they follow them; the regression inputs of each surface are seeds too.
limits=(-timeout=10 -rss_limit_mb=2048)
case $target in
  receive)
    runs=100000 max_len=4096 corpus=("$root/tests/fuzz/corpus") ;;
  scenario)
    runs=800 max_len=8192 limits=(-timeout=60 -rss_limit_mb=1024 -malloc_limit_mb=256)
    "$build/tests/fuzz/tasksync_scenario_dict" "$build/scenario.dict" "$deploy"/scenarios/*.yaml "$deploy"/campaigns/*.yaml
    limits+=(-dict="$build/scenario.dict")
    corpus=("$deploy/scenarios" "$deploy/campaigns" "$regressions/scenario") ;;
  set)
    runs=4000 max_len=1024 limits=(-timeout=60 -rss_limit_mb=1024 -malloc_limit_mb=256)
    "$build/tests/fuzz/tasksync_scenario_dict" "$build/scenario.dict" "$deploy"/scenarios/*.yaml "$deploy"/campaigns/*.yaml
    limits+=(-dict="$build/scenario.dict")
    # Each campaign's varied keys with their values, over each scenario the target picks.
    i=0
    for campaign in "$deploy"/campaigns/*.yaml; do
      for pick in 0 1 2 3 4 5 6 7 8 9; do
        { printf "\\x$(printf %02x $pick)"
          sed -n 's/^  \([a-z_.0-9A-Z]*\): \[\(.*\)\]$/\1=\2/p' "$campaign" | sed 's/=\([^,]*\),.*/=\1/'
        } > "$seeds/set-$i-$pick"
      done
      i=$((i + 1))
    done
    corpus=("$seeds" "$regressions/set") ;;
  urdf)
    runs=20000 max_len=8192 limits=(-timeout=20 -rss_limit_mb=1024 -malloc_limit_mb=256)
    for robot in "$deploy"/robots/*.urdf; do
      { echo "base tool"; cat "$robot"; } > "$seeds/$(basename "$robot")"
    done
    corpus=("$seeds" "$regressions/urdf") ;;
  campaign)
    runs=800 max_len=4096 limits=(-timeout=120 -rss_limit_mb=1024 -malloc_limit_mb=256)
    "$build/tests/fuzz/tasksync_scenario_dict" "$build/scenario.dict" "$deploy"/scenarios/*.yaml "$deploy"/campaigns/*.yaml
    limits+=(-dict="$build/scenario.dict")
    corpus=("$deploy/campaigns" "$regressions/campaign") ;;
  operator)
    runs=50000 max_len=2048 limits=(-timeout=10 -rss_limit_mb=1024 -malloc_limit_mb=256)
    # The shipped operator script's frames, without their times, for each task space.
    for pick in 0 1; do
      { printf "\\x$(printf %02x $pick)"; sed -n 's/^[0-9.]* \({.*}\)$/\1/p;60q' "$deploy/scenarios/operator-drag.txt"
      } > "$seeds/operator-$pick"
    done
    corpus=("$seeds" "$regressions/operator") ;;
  *)
    echo "run_fuzzer.sh: unknown TARGET '$target' (receive, scenario, set, urdf, campaign or operator)" >&2
    exit 2 ;;
esac
runs=${RUNS:-$runs}
existing=()
for dir in "${corpus[@]}"; do [ -d "$dir" ] && existing+=("$dir"); done

# urdfdom's own leak on some files it refuses (lsan_suppressions.txt). A quarantine of freed
# blocks of 64 MB, not ASan's 256: the scenario targets' heap is large (shipped fleets, URDF arms),
# and with the default their resident memory neared -rss_limit_mb and LeakSanitizer's scans of it
# took minutes.
export LSAN_OPTIONS=suppressions=$root/tests/fuzz/lsan_suppressions.txt${LSAN_OPTIONS:+:$LSAN_OPTIONS}
[ "$target" = receive ] || export ASAN_OPTIONS=quarantine_size_mb=64${ASAN_OPTIONS:+:$ASAN_OPTIONS}
log=$build/fuzz-$target.log
set +e
"$build/tests/fuzz/tasksync_${target}_fuzzer" -runs="$runs" -max_total_time="${MAX_SECONDS:-2100}" -max_len="$max_len" \
  "${limits[@]}" -print_final_stats=1 -artifact_prefix="$build/$target-" "$@" "$scratch/corpus" "${existing[@]}" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
[ "$status" -eq 0 ] || { echo "run_fuzzer.sh: the $target fuzz target failed (status $status); see $log" >&2; exit 1; }
executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
seconds=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log")
echo "run_fuzzer.sh: $target: ${executed:-?} inputs in ${seconds:-?} s, $(sed -n 's/^stat::average_exec_per_sec: *//p' "$log") inputs/s"
if [ "${executed:-0}" -lt "$runs" ]; then
  echo "run_fuzzer.sh: $target: only ${executed:-0} of $runs inputs ran within ${MAX_SECONDS:-2100} s" >&2
  exit 1
fi
