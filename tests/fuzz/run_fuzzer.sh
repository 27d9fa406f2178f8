#!/usr/bin/env bash
# Builds the receive-path fuzz target with clang under ASan + UBSan, in a build directory of its
# own, and runs it from the committed seed corpus (docs/reliability.md, "Fuzzing"). CTest runs
# it as `fuzz.receive_path` (label fuzz); by hand:
#
#   tests/fuzz/run_fuzzer.sh [BUILD_DIR] [libFuzzer flags...]      BUILD_DIR default build-fuzz/
#
# Environment: RUNS inputs (default 100000), MAX_SECONDS bound on the run (default 2100), JOBS
# parallel compile jobs (default 2). Fails when the target crashes, or when the time bound
# stopped it before RUNS inputs. New inputs go to a scratch corpus, a crashing input to
# BUILD_DIR/crash-*; the committed seeds are never changed.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build-fuzz}
if [ $# -gt 0 ]; then shift; fi
runs=${RUNS:-100000}

cxx=$(command -v clang++-14 || command -v clang++ || true)
cc=$(command -v clang-14 || command -v clang || true)
if [ -z "$cxx" ] || [ -z "$cc" ]; then
  echo "run_fuzzer.sh: clang not found; deploy/install-deps.sh installs clang-14 and libclang-rt-14-dev" >&2
  exit 1
fi
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DTASKSYNC_FUZZ=ON \
  -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"${JOBS:-2}" --target tasksync_receive_fuzzer

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
log=$build/fuzz.log
set +e
"$build/tests/fuzz/tasksync_receive_fuzzer" -runs="$runs" -max_total_time="${MAX_SECONDS:-2100}" -max_len=4096 \
  -timeout=10 -print_final_stats=1 -artifact_prefix="$build/" "$@" "$scratch" "$root/tests/fuzz/corpus" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
[ "$status" -eq 0 ] || { echo "run_fuzzer.sh: the fuzz target failed (status $status); see $log" >&2; exit 1; }
executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
seconds=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log")
echo "run_fuzzer.sh: ${executed:-?} inputs in ${seconds:-?} s, $(sed -n 's/^stat::average_exec_per_sec: *//p' "$log") inputs/s"
if [ "${executed:-0}" -lt "$runs" ]; then
  echo "run_fuzzer.sh: only ${executed:-0} of $runs inputs ran within ${MAX_SECONDS:-2100} s" >&2
  exit 1
fi
