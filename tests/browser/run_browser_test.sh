#!/usr/bin/env bash
# The live view's browser test: run_browser_test.sh TASKSYNC_BINARY WORK_DIR
# Installs Debian's chromium (as root, when missing) and playwright-core from the committed
# lockfile (npm ci: playwright-core downloads no browser), then runs live_view_test.mjs against a
# real-time run of paper-sim-delay25 and keeps its screenshot in WORK_DIR; then drags the
# operator's leader in a real-time run of operator-target, and pulls it in one of operator-force.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
tasksync=$1
work=$2
mkdir -p "$work"
missing=()
[ -x /usr/bin/chromium ] || missing+=(chromium)
command -v npm >/dev/null || missing+=(nodejs npm)
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "run_browser_test: missing ${missing[*]}: apt-get install ${missing[*]} (as root)" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}" >/dev/null
fi
if [ ! -d "$here/node_modules/playwright-core" ]; then
  (cd "$here" && npm ci --no-audit --no-fund >/dev/null)
fi
rm -rf "$work/run"
node "$here/live_view_test.mjs" --tasksync "$tasksync" \
  --scenario "$root/deploy/scenarios/paper-sim-delay25.yaml" --set duration=8 \
  --out "$work/run" --screenshot "$work/live-view.png"
rm -rf "$work/operator"
node "$here/live_view_test.mjs" --tasksync "$tasksync" \
  --scenario "$root/deploy/scenarios/operator-target.yaml" --set duration=12 \
  --out "$work/operator" --drag 1.5,0.8 --screenshot "$work/operator.png"
# Force mode: the pointer held at (0.95, 1.25) m, which the leader's Xd is 0.3 m and more from
# over the second before the release that the check reads, so the spring pulls.
rm -rf "$work/operator-force"
node "$here/live_view_test.mjs" --tasksync "$tasksync" \
  --scenario "$root/deploy/scenarios/operator-force.yaml" --set duration=12 \
  --out "$work/operator-force" --drag 0.95,1.25 --screenshot "$work/operator-force.png"
