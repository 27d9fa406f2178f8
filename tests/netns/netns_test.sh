#!/usr/bin/env bash
# The netns tests (ctest label netns): deploy/netns/lan.sh across network namespaces, checked by
# check_run.py. Skips (exit 77) only where namespaces cannot be made: not root, or no `ip` and no
# way to install it.
#   netns_test.sh paper|partition|discovery|fleet TASKSYNC_BINARY
set -euo pipefail
case=$1 tasksync=$2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
scenario="$root/deploy/scenarios/paper-sim-delay25.yaml"

[ "$(id -u)" -eq 0 ] || { echo "SKIP: network namespaces need root"; exit 77; }
if ! command -v ip >/dev/null || ! command -v iptables >/dev/null; then
  apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends iproute2 iptables ||
    echo "could not install iproute2 iptables"
fi
command -v ip >/dev/null || { echo "SKIP: no ip (iproute2)"; exit 77; }

out=$(mktemp -d "${TMPDIR:-/tmp}/tasksync-netns-XXXXXX")
passed=0
# A failed run's outputs and logs stay for inspection.
trap '[ "$passed" -eq 0 ] && echo "outputs kept in $out" || rm -rf "$out"' EXIT
lan() { "$root/deploy/netns/lan.sh" --tasksync "$tasksync" "$@"; }
# N of fault-ring8's arms (Table I's four, in turn) on an undirected ring with its delays. It
# extends fault-ring8.yaml for the rest; lists merge entry by entry, and its eight agents and
# links are the first eight here.
ring_scenario() {
  python3 - "$1" "$2" "$root/deploy/scenarios/fault-ring8.yaml" <<'PY'
import sys
n, path, base = int(sys.argv[1]), sys.argv[2], sys.argv[3]
arms = [
    "{type: planar_arm, links: [{length: 1.2, mass: 1.1, inertia: 0.012}, {length: 0.9, mass: 0.8, inertia: 0.135},"
    " {length: 0.8, mass: 0.5, inertia: 0.025}]}, q0: [0.8, 1.2, 0.4],"
    " subtask: {type: joint_centering, gain: 20.0, joints: [1], targets: [1.0]}",
    "{type: planar_arm, links: [{length: 1.5, mass: 1.2, inertia: 0.24}, {length: 1.4, mass: 0.6, inertia: 0.12}]},"
    " q0: [0.5, 0.8]",
    "{type: planar_arm, links: [{length: 1.5, mass: 0.8, inertia: 0.035}, {length: 0.6, mass: 0.75, inertia: 0.08}]},"
    " q0: [-0.8, 1.8]",
    "{type: planar_arm, links: [{length: 0.9, mass: 1.1, inertia: 0.12}, {length: 0.8, mass: 0.9, inertia: 0.023},"
    " {length: 0.7, mass: 0.8, inertia: 0.31}]}, q0: [1.7, 1.6, 0.9], subtask: {type: manipulability, gain: 1.0}",
]
with open(path, "w") as f:
    f.write(f"extends: {base}\nname: netns-ring{n}\nagents:\n")
    for i in range(1, n + 1):
        f.write(f"  - {{id: {i}, plant: {arms[(i - 1) % 4]}}}\n")
    f.write("links:\n")
    for i in range(1, n + 1):
        f.write(f"  - {{between: [{i}, {i % n + 1}], delay: {{offset: 0.1, terms: [{{amplitude: 0.05, omega: 0.5}}]}}}}\n")
PY
}

case "$case" in
  paper)  # Section V.A's eq. 25 run, one agent per host, multicast discovery
    lan "$scenario" --hosts 4 --dds multicast --out "$out/run" -- --clock realtime
    python3 "$here/check_run.py" paper "$out/run"
    ;;
  partition)  # hosts 2 and 3 (agents 2 and 3, ring neighbours) cut for 3 s mid-run, tbf uplinks
    lan "$scenario" --dds unicast --rate 50mbit --cut 2-3@8+3 --out "$out/run" -- --clock realtime
    python3 "$here/check_run.py" partition "$out/run"
    ;;
  discovery)  # a network without multicast: lan-multicast fails, named; lan-unicast works
    status=0
    lan "$scenario" --block-multicast --dds multicast --out "$out/multicast" -- \
      --clock realtime --set duration=2 --timeout 5 || status=$?
    [ "$status" -eq 1 ] || { echo "FAILED: multicast discovery without multicast: exit $status, expected 1"; exit 1; }
    grep -h "discovery incomplete\|agents not ready" "$out"/multicast/lan/*.log ||
      { echo "FAILED: no discovery failure named in the logs"; exit 1; }
    lan "$scenario" --block-multicast --dds unicast --out "$out/unicast" -- --clock realtime --set duration=2 --timeout 20
    python3 "$here/check_run.py" short "$out/unicast"
    ;;
  fleet)  # 32 agents over 8 hosts, in blocks of 4 (5 participants on host 1), unicast discovery,
          # virtual clock: every step with every agent, and the numbers of `tasksync sim`
    ring="$out/ring32.yaml"
    ring_scenario 32 "$ring"
    lan "$ring" --hosts 8 --placement blocks --dds unicast --out "$out/run" -- --clock virtual --set duration=2
    python3 "$here/check_run.py" fleet "$out/run"
    "$tasksync" sim "$ring" --set duration=2 --out "$out/sim" >/dev/null
    cmp -s "$out/run/timeseries.csv" "$out/sim/timeseries.csv" ||
      { echo "FAILED: timeseries.csv differs from tasksync sim's"; exit 1; }
    echo "fleet: timeseries.csv equal to tasksync sim's"
    ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
passed=1
