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
  fleet)  # fleet-ring-16 at 32 agents over 8 hosts, in blocks of 4 (5 participants on host 1),
          # unicast discovery, virtual clock: every step with every agent, the numbers of `sim`
    ring="$root/deploy/scenarios/fleet-ring-16.yaml"
    sets=(--set fleet.count=32 --set duration=2)
    lan "$ring" --hosts 8 --placement blocks --dds unicast --out "$out/run" -- --clock virtual "${sets[@]}"
    python3 "$here/check_run.py" fleet "$out/run"
    "$tasksync" sim "$ring" "${sets[@]}" --out "$out/sim" >/dev/null
    cmp -s "$out/run/timeseries.csv" "$out/sim/timeseries.csv" ||
      { echo "FAILED: timeseries.csv differs from tasksync sim's"; exit 1; }
    echo "fleet: timeseries.csv equal to tasksync sim's"
    ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
passed=1
