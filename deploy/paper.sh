#!/usr/bin/env bash
# The main job: the paper's delay scenario (Section V.A, eq. 25 under time-varying delays) and its
# eq. 17 counterpart. Installs what is missing, builds, runs, prints both summaries.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/build.sh"
out=${1:-$root/runs}
for law in 17 25; do
  "$root/build/agent/cli/tasksync" sim "$root/deploy/scenarios/paper-sim-delay$law.yaml" \
    --out "$out/paper-sim-delay$law"
  echo
done
