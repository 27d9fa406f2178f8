#!/usr/bin/env bash
# The container deployment end to end (ctest label `docker`). Installs docker.io, docker-compose
# and debootstrap when missing, starts dockerd when no daemon answers, builds the base image when
# missing (base-image.sh) and the project image (Dockerfile), writes each deployment's compose file
# with compose.py (the agents as `tasksync check --json` of the image reads them), then runs:
#  1. host networking: the Omni experiment (omni-experiment-delay25, 3 agents + the coordinator),
#     1 kHz real-time clock. Its summary.json must meet the convergence criteria of `tasksync run
#     --clock realtime` (tests/distributed/integration_test.cpp, RealtimeClockConverges).
#  2. bridge networking: eight arms on a ring (fault-ring8, 8 agents + the coordinator), unicast
#     discovery to the containers' fixed addresses, virtual clock. The same criteria, no step
#     recorded without its agent, and timeseries.csv byte for byte equal to `tasksync sim` of the
#     image.
# Tears down what it started (compose projects, the daemon) on exit, failure or interrupt.
#
#   deploy/docker/test-compose.sh [OUT]    as root; OUT keeps the outputs and logs (default: a
#                                          temporary directory, removed at the end)
#
# Environment: TASKSYNC_IMAGE (the image to build and run, default tasksync), JOBS (parallel
# compile jobs in the image build, default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
export TASKSYNC_IMAGE=${TASKSYNC_IMAGE:-tasksync}
image=$TASKSYNC_IMAGE
# The shipped deployment, not one a LAN setting of the caller's environment would make.
unset TASKSYNC_DDS_CONFIG TASKSYNC_IFACE TASKSYNC_PEERS

if [ "$(id -u)" -ne 0 ]; then
  echo "test-compose.sh: skipped: needs root (apt-get, dockerd, debootstrap)" >&2
  exit 77  # CTest's SKIP_RETURN_CODE
fi

if [ $# -ge 1 ]; then
  out=$1
  keep_out=1
  rm -rf "$out/host" "$out/bridge"
  mkdir -p "$out"
else
  out=$(mktemp -d /tmp/tasksync-compose.XXXXXX)
  keep_out=0
fi
projects=()  # "compose-file|project" pairs to take down
dockerd_pid=
docker_rt=/sys/fs/cgroup/cpu/docker/cpu.rt_runtime_us  # the daemon's real-time budget, if we set it
docker_rt_before=

cleanup() {
  local status=$?
  set +e
  for p in "${projects[@]}"; do
    docker-compose -f "${p%|*}" -p "${p#*|}" down --remove-orphans --timeout 10 >/dev/null 2>&1 ||
      echo "test-compose.sh: warning: 'docker-compose -p ${p#*|} down' failed" >&2
  done
  if [ -n "$dockerd_pid" ]; then
    kill "$dockerd_pid" 2>/dev/null
    for _ in $(seq 60); do kill -0 "$dockerd_pid" 2>/dev/null || break; sleep 0.5; done
    kill -9 "$dockerd_pid" 2>/dev/null
    wait "$dockerd_pid" 2>/dev/null
    # The daemon leaves its network-namespace mounts and its cgroup's real-time budget behind.
    awk 'index($2, "/run/docker/netns/") == 1 { print $2 }' /proc/self/mounts | xargs -r umount -l
    [ -z "$docker_rt_before" ] || echo "$docker_rt_before" >"$docker_rt" 2>/dev/null
  fi
  [ "$keep_out" = 1 ] || rm -rf "$out"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

fail() {
  echo "test-compose.sh: FAILED: $*" >&2
  exit 1
}

# ---- packages, as deploy/install-deps.sh: only what is missing -----------------------------------
missing=()
for p in docker.io docker-compose debootstrap; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  apt-get update -q >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null
fi

# ---- the daemon ------------------------------------------------------------------------------------
rt_budget_us=0  # the real-time CPU per second the daemon hands its containers
if ! docker info >/dev/null 2>&1; then
  daemon_args=(
    # Nothing on the host's network changes: no docker0 bridge, no iptables rules, IP forwarding
    # as it was. Builds and the one-host deployment use host networking, the bridge variant an
    # internal network.
    --bridge=none --iptables=false --ip-forward=false
  )
  # Where the kernel budgets real-time CPU per cgroup, containers get none unless the daemon
  # hands some down: 0.95 s/s for all containers, shared by the agents of a real-time run.
  if [ -e /sys/fs/cgroup/cpu/cpu.rt_runtime_us ]; then
    daemon_args+=(--cpu-rt-runtime=950000)
    rt_budget_us=950000
    docker_rt_before=$(cat "$docker_rt" 2>/dev/null || echo 0)
  fi
  echo "starting dockerd ${daemon_args[*]} (log: $out/dockerd.log)"
  # A session of its own: a Ctrl-C reaches the clients, and the daemon is still there to take
  # the deployments down before it is stopped.
  setsid dockerd "${daemon_args[@]}" >"$out/dockerd.log" 2>&1 &
  dockerd_pid=$!
  for _ in $(seq 60); do
    docker info >/dev/null 2>&1 && break
    kill -0 "$dockerd_pid" 2>/dev/null || { tail -n 20 "$out/dockerd.log" >&2; fail "dockerd exited"; }
    sleep 0.5
  done
  docker info >/dev/null 2>&1 || { tail -n 20 "$out/dockerd.log" >&2; fail "dockerd did not answer within 30 s"; }
fi

# ---- images ----------------------------------------------------------------------------------------
"$here/base-image.sh"
start=$SECONDS
build=(docker build --network host --force-rm --build-arg "JOBS=${JOBS:-2}" -f "$here/Dockerfile")
# The build stage gets a tag too, so its cache survives the pruning of earlier builds' images.
if ! { "${build[@]}" --target build -t "$image-build" "$root" && "${build[@]}" -t "$image" "$root"; } \
  >"$out/build.log" 2>&1; then
  tail -n 40 "$out/build.log" >&2
  fail "docker build (log: $out/build.log)"
fi
docker image prune -f --filter label=org.tasksync.stage >/dev/null
size_mb() { docker image inspect -f '{{.Size}}' "$1" | awk '{ printf "%.0f MB", $1 / 1e6 }'; }
echo "image $image: built in $((SECONDS - start)) s, $(size_mb "$image") (build stage $(size_mb "$image-build"))"

# ---- the deployments -------------------------------------------------------------------------------
# Criteria of RealtimeClockConverges (tests/distributed/integration_test.cpp), for both clocks.
check_summary() {
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys
path, clock = sys.argv[1], sys.argv[2]
s = json.load(open(path))
steps = round(s["duration"] / s["dt"]) + 1
errors = []
def expect(ok, what):
    if not ok:
        errors.append(what)
expect(s["status"] == "ok", f"status {s['status']!r}: {s.get('error', '')}")
expect(s["mode"] == "run" and s["clock"] == clock, f"mode {s['mode']}, clock {s['clock']}: expected run, {clock}")
expect(s["steps"] == steps, f"steps {s['steps']}, expected {steps}")
print(f"  status {s['status']}, clock {s['clock']}, {s['steps']} steps, wall {s['wall_seconds']:.1f} s,"
      f" sync settle time {s['sync_settle_time']} s")
for a, agent in sorted(s["agents"].items()):
    e = agent["tracking_error_final"]
    expect(e < 2e-2, f"agent {a}: tracking_error_final {e:.3g} >= 2e-2")
    print(f"  agent {a}: tracking error final {e:.3e} m, max after 10 s {agent['tracking_error_max_after_10s']:.3e} m")
for p in s["pairs"]:
    e = p["sync_error_max_after_10s"]
    expect(e < 5e-2, f"pair {p['a']}-{p['b']}: sync_error_max_after_10s {e:.3g} >= 5e-2")
    print(f"  pair {p['a']}-{p['b']}: sync error max after 10 s {e:.3e} m, rms {p['sync_error_rms']:.4f} m")
for l in s["links"]:
    expect(l["received"] > 0.95 * steps, f"link {l['from']}->{l['to']}: received {l['received']} of {steps}")
    expect(l["delay_measured_p50"] >= 0.1, f"link {l['from']}->{l['to']}: delay p50 {l['delay_measured_p50']} < 0.1 s")
latency = [l["network_latency_p50"] for l in s["links"] if l.get("network_latency_p50") is not None]
if latency:
    print(f"  network latency p50 over links: {min(latency) * 1e6:.0f}..{max(latency) * 1e6:.0f} us")
if clock == "virtual":
    # Every step with every agent's telemetry: the virtual clock loses nothing, so a step recorded
    # without its agent is the coordinator's doing (docs/deploy.md, Containers: Measured).
    expect(not s["telemetry_gaps"] and s["telemetry_dropped"] == 0,
           f"telemetry gaps {s['telemetry_gaps']}, {s['telemetry_dropped']} steps taken after they were"
           " recorded without their agent")
if clock == "realtime":
    expect(len(s.get("loop", {})) == len(s["agents"]), "loop statistics missing")
    for a, l in sorted(s.get("loop", {}).items()):
        expect(l["steps"] == steps, f"agent {a}: {l['steps']} loop steps, expected {steps}")
        print(f"  agent {a} loop: lateness p50 {l['lateness_p50'] * 1e6:.0f} us, p99 {l['lateness_p99'] * 1e6:.0f} us,"
              f" {l['deadline_misses']} deadline misses, SCHED_FIFO {l['sched_fifo']}")
for e in errors:
    print(f"  NOT MET: {e}")
sys.exit(1 if errors else 0)
PY
}

# Writes the compose file of scenario $2 on network $3 and runs it to its end on clock $4;
# outputs and logs in $out/$1.
run_compose() {
  local name=$1 scenario=$root/deploy/scenarios/$2 network=$3 project=tasksync-test-$1-$$
  local dir=$out/$1 start=$SECONDS
  local file=$dir/docker-compose.yml
  mkdir -p "$dir"
  "$here/compose.py" "$scenario" --network "$network" -o "$file" || fail "$name: compose.py $2"
  export TASKSYNC_CLOCK=$4 TASKSYNC_OUT=$dir TASKSYNC_RUN_ID=dockertest$name$$
  # Each agent's share of the daemon's real-time budget (the kernel refuses a container whose
  # share would overdraw it): 0.2 s/s, less when many agents share it; none under the virtual
  # clock, which runs SCHED_OTHER.
  local agents
  agents=$(grep -c '^  agent[0-9]*:' "$file")
  TASKSYNC_RT_RUNTIME=0s
  if [ "$4" = realtime ] && [ "$rt_budget_us" -gt 0 ]; then
    TASKSYNC_RT_RUNTIME=$(( rt_budget_us / agents < 200000 ? rt_budget_us / agents : 200000 ))us
  fi
  export TASKSYNC_RT_RUNTIME
  export TASKSYNC_STATUS_PORT=$((20000 + ($$ + ${#projects[@]}) % 20000))
  projects+=("$file|$project")
  local compose=(docker-compose -f "$file" -p "$project")
  echo "== $name: $2, $agents agents, $network networking, clock $TASKSYNC_CLOCK"
  if ! "${compose[@]}" up -d >"$dir/up.log" 2>&1; then
    cat "$dir/up.log" >&2
    "${compose[@]}" logs --no-color >&2
    fail "$name: docker-compose up"
  fi
  local -a ids
  mapfile -t ids < <("${compose[@]}" ps -q)
  [ ${#ids[@]} -gt 0 ] || fail "$name: docker-compose ps lists no containers"
  # --foreground: in this process group, so that a Ctrl-C ends the wait and not only this script.
  timeout --foreground 300 docker wait "${ids[@]}" >/dev/null || fail "$name: the containers did not finish within 300 s"
  "${compose[@]}" logs --no-color >"$dir/compose.log"
  local exited
  exited=$(docker inspect -f '{{.Name}} exited with status {{.State.ExitCode}}' "${ids[@]}" | sed 's|^/||')
  "${compose[@]}" down --remove-orphans --timeout 10 >/dev/null 2>&1
  echo "  compose up to down: $((SECONDS - start)) s"
  if grep -qv 'status 0$' <<<"$exited"; then
    tail -n 30 "$dir/compose.log" >&2
    fail "$name: $(grep -v 'status 0$' <<<"$exited" | paste -sd ';' -)"
  fi
  [ -f "$dir/summary.json" ] || fail "$name: no summary.json in $dir"
  check_summary "$dir/summary.json" "$TASKSYNC_CLOCK" || fail "$name: summary.json does not meet the criteria"
}

run_compose host omni-experiment-delay25.yaml host realtime
run_compose bridge fault-ring8.yaml bridge virtual
# The virtual clock gives the numbers of `tasksync sim`, whatever the network did.
docker run --rm --network none -v "$root/deploy/scenarios:/etc/tasksync/scenarios:ro" -v "$out/bridge:/out" \
  "$image" sim /etc/tasksync/scenarios/fault-ring8.yaml --out /out/sim >/dev/null
cmp -s "$out/bridge/timeseries.csv" "$out/bridge/sim/timeseries.csv" ||
  fail "bridge: timeseries.csv differs from tasksync sim's"
echo "  timeseries.csv equal to tasksync sim's"
echo "docker-compose deployment: passed"
