#!/usr/bin/env bash
# The main job: the paper's delay scenario (Section V.A, eq. 25 under time-varying delays) as
# four agent processes and a coordinator exchanging r_i over Cyclone DDS on this host, on the
# 1 kHz real-time clock; then its eq. 17 counterpart on the virtual clock for comparison, and the
# figures of both. Installs what is missing and builds first. Outputs: runs/paper-sim-delay{25,17}/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/build.sh"
out=${1:-$root/runs}
tasksync="$root/build/agent/cli/tasksync"
"$tasksync" run "$root/deploy/scenarios/paper-sim-delay25.yaml" --clock realtime --out "$out/paper-sim-delay25"
echo
"$tasksync" run "$root/deploy/scenarios/paper-sim-delay17.yaml" --clock virtual --out "$out/paper-sim-delay17"
echo
"$tasksync" report "$out/paper-sim-delay17"
"$tasksync" report "$out/paper-sim-delay25" "$out/paper-sim-delay17"  # eq. 25 against eq. 17
