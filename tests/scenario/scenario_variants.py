#!/usr/bin/env python3
"""Behaviour fence for reshaping the scenario loader (issue 25, docs/scenarios.md#adding-a-key).

Generates a fixed, seeded set of scenario variants (every shipped scenario, plus a few hundred
`--set` variants of them, valid and invalid), runs one tasksync binary over all of them and
writes what the user sees of each:

- `check`: exit status and stderr (the error message, its time stamp removed), `--resolved`
  (the canonical scenario) and `--json`;
- for every variant that loads: `sim`'s timeseries.csv and links.csv (SHA-256 of the bytes),
  summary.json without its timing and provenance keys, the scenario_sha256 and the run id;
- with --run K: the first K loading variants (but fleet-128's) also as `run --clock virtual`, the
  same digests.

  scenario_variants.py list                         the variants, one per line
  scenario_variants.py record TASKSYNC OUT.json [--sim] [--run K]
  scenario_variants.py compare BEFORE.json AFTER.json   differences; exit 1 if any

Record with the binary before a change and after it, then compare: behaviour is unchanged when
nothing differs but what the change means to change (an improved message, say).
"""
import hashlib, json, os, random, re, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENARIOS = os.path.join(ROOT, "deploy", "scenarios")
SEED = 25
VARIANTS = 300

# Overrides drawn from, as (scenario kinds they fit, the --set strings). Kinds: "paper" (the
# paper-sim-* and fault-* planar rings with hand-written links), "omni", "urdf", "fleet"
# (generated topology), "operator". Invalid values are on purpose: their messages are fenced too.
MENU = [
    ("*", ["duration=0.5"]), ("*", ["duration=0.3"]), ("*", ["duration=0.2505"]),
    ("*", ["sync.Ks=0"]), ("*", ["sync.Ks=2.5"]), ("*", ["sync.Ks=20"]), ("*", ["sync.Ks=-1"]),
    ("*", ["sync.law=none"]), ("*", ["sync.law=eq17"]), ("*", ["sync.law=eq25"]), ("*", ["sync.law=eq26"]),
    ("*", ["sync.d=0.3"]), ("*", ["sync.d=0.9"]), ("*", ["sync.d=0"]),
    ("*", ["seed=3"]), ("*", ["seed=77"]), ("*", ["seed=-2"]),
    ("*", ["output.sample_period=0.005"]), ("*", ["output.sample_period=0.02"]),
    ("*", ["output.sample_period=0.0001"]), ("*", ["output.period=0.01"]),
    ("*", ["integrator.substeps=2"]), ("*", ["integrator.substeps=0"]),
    ("*", ["dt=0.002"]), ("*", ["dt=0.0007"]), ("*", ["dt=-1"]),
    ("*", ["controller.Kt=3.0"]), ("*", ["controller.Lambda=6.0"]), ("*", ["controller.KJ=1.5"]),
    ("*", ["controller.Kt=-1"]), ("*", ["controller.Lambda=[1, 2, 3, 4]"]),
    ("*", ["controller.theta_hat0_scale=0.5"]), ("*", ["controller.theta_hat0_scale=1.0"]),
    ("*", ["controller.gamma_inv=0.01"]), ("*", ["controller.gamma_inv={inertial: 0.002, gravity: 0.5}"]),
    ("*", ["controller.gamma_inv={inertial: 0.002}"]), ("*", ["controller.Ki=1"]),
    ("*", ["failure.deadline=0.05"]), ("*", ["failure.fade=0.1"]), ("*", ["failure.drop_after=0.3"]),
    ("*", ["failure.deadline=0.0001"]), ("*", ["failure.drop_after=0.01"]),
    ("*", ["failure.readmit_after=0.2", "failure.liveliness_lease=0.5"]),
    ("*", ["failure.rejoin_tracking_error=0.02"]), ("*", ["failure.grace=1"]),
    ("*", ["wire.max_abs_value=100"]), ("*", ["wire.max_abs_value=0"]), ("*", ["wire.limit=1"]),
    ("*", ["ros2.mirror=true"]), ("*", ["ros2.mirror=maybe"]), ("*", ["ros2.topic=x"]),
    ("*", ["trajectory.amplitude=[0.1, 0.1]"]), ("*", ["trajectory.omega=[2.0, 2.0]"]),
    ("*", ["trajectory.offset=[1, 2, 3, 4, 5, 6, 7]"]), ("*", ["trajectory.speed=1"]),
    ("*", ["name=variant"]), ("*", ["description=a variant"]), ("*", ["colour=blue"]),
    ("*", ["agents.0.subtask={type: manipulability, gain: 1.0}"]),
    ("*", ["agents.0.subtask={type: none}"]), ("*", ["agents.0.subtask={type: wobble, gain: 1}"]),
    ("*", ["agents.0.subtask={type: joint_centering, gain: 2.0, joints: [1], targets: [0.2]}"]),
    ("*", ["agents.0.subtask={type: joint_centering, gain: 2.0, joints: [9], targets: [0.2]}"]),
    ("*", ["agents.0.controller={Kt: 4.0}"]), ("*", ["agents.0.controller={theta_hat0_scale: 0.9}"]),
    ("*", ["agents.0.controller={theta_hat0: [1, 2]}"]), ("*", ["agents.0.id=0"]),
    ("*", ["agents.0.qdot0=[0.1, 0.0, 0.0]"]), ("*", ["agents.0.plant.device={viscous_friction: 0.01}"]),
    ("*", ["agents.0.plant.device={torque_limit: 0}"]), ("*", ["agents.0.plant.device={encoder_resolution: 0.001}"]),
    ("*", ["agents.0.plant.device={velocity_cutoff_hz: 50, coulomb_friction: 0.02, coulomb_velocity: 0.01}"]),
    ("*", ["agents.0.plant.colour=red"]),
    ("paper", ["links.0.jitter={kind: uniform, scale: 0.01, bound: 0.02}"]),
    ("paper", ["links.0.jitter={kind: normal, scale: 0.005, bound: 0.015, correlation: 0.5}"]),
    ("paper", ["links.0.jitter={kind: pareto, scale: 0.002, shape: 1.5, bound: 0.03}"]),
    ("paper", ["links.0.jitter={kind: normal, scale: 0.005, bound: 0.015, correlation: 1.5}"]),
    ("paper", ["links.0.jitter={kind: lognormal, scale: 0.005, bound: 0.015}"]),
    ("paper", ["links.0.jitter={kind: uniform, scale: 0, bound: 0.02}"]),
    ("paper", ["links.0.loss={kind: bernoulli, probability: 0.1}"]),
    ("paper", ["links.0.loss={kind: bernoulli, probability: 2}"]),
    ("paper", ["links.0.loss={kind: gilbert_elliott, good_to_bad: 0.01, bad_to_good: 0.3}"]),
    ("paper", ["links.0.loss={kind: gilbert_elliott, good_to_bad: 0.01, bad_to_good: 0.3, loss_in_bad: 0.7}"]),
    ("paper", ["links.0.duplicate=0.05"]), ("paper", ["links.0.duplicate=-0.5"]),
    ("paper", ["links.0.reorder={probability: 0.1, delay: 0.02}"]),
    ("paper", ["links.0.reorder={probability: 0.1}"]),
    ("paper", ["links.0.faults=[{kind: down, start: 0.1, end: 0.2}]"]),
    ("paper", ["links.0.faults=[{kind: delay_step, start: 0.1, end: 0.2, extra_delay: 0.05}]"]),
    ("paper", ["links.0.faults=[{kind: down, start: 0.3, end: 0.2}]"]),
    ("paper", ["links.0.faults=[{kind: delay_step, start: 0.1, end: 0.2, extra_delay: -1}]"]),
    ("paper", ["links.0.faults=[{kind: flap, start: 0.1, end: 0.2}]"]),
    ("paper", ["links.0.buffer={playout_delay: 0.05}"]), ("paper", ["links.0.buffer={adaptive: true}"]),
    ("paper", ["links.0.buffer={adaptive: true, playout_delay: 0.01, interpolate: true}"]),
    ("paper", ["links.0.buffer={arrival_order: true}"]), ("paper", ["links.0.buffer={max_age: 0.5}"]),
    ("paper", ["links.0.buffer={adaptive: true, window: 0.5, max_rate: 0.3}"]),
    ("paper", ["links.0.buffer={adaptive: true, max_rate: 1.2}"]),
    ("paper", ["links.0.buffer={interpolate: true}"]),
    ("paper", ["links.0.buffer={arrival_order: true, playout_delay: 0.1}"]),
    ("paper", ["links.0.buffer={playout_delay: -0.1}"]),
    ("paper", ["links.0.seed=11"]), ("paper", ["links.0.d=0.2"]), ("paper", ["links.0.d=0.99"]),
    ("paper", ["links.0.delay={offset: 0.05}"]), ("paper", ["links.0.delay={offset: 0.2, terms: [{amplitude: 0.1, omega: 3, phase: 1}]}"]),
    ("paper", ["links.0.delay={offset: 0.2, terms: [{amplitude: 0.3, omega: 1}]}"]),
    ("paper", ["links.0.delay={offset: 0.5, terms: [{amplitude: 0.4, omega: 4}]}"]),
    ("paper", ["links.0.delay={trace: operator-trace.csv}"]), ("paper", ["links.0.delay={trace: nothing.csv}"]),
    ("paper", ["links.0.between=[1, 1]"]), ("paper", ["links.0.between=[1, 9]"]),
    ("paper", ["links.0.from=1"]), ("paper", ["links.0.latency=1"]),
    ("fleet", ["fleet.count=6"]), ("fleet", ["fleet.count=9"]), ("fleet", ["fleet.count=0"]),
    ("fleet", ["topology.type=ring"]), ("fleet", ["topology.type=complete"]), ("fleet", ["topology.type=star"]),
    ("fleet", ["topology.type=torus", "topology.rows=2", "topology.cols=4", "fleet.count=8"]),
    ("fleet", ["topology.type=torus", "topology.rows=3", "topology.cols=3", "fleet.count=8"]),
    ("fleet", ["topology.type=random_regular", "topology.degree=2"]),
    ("fleet", ["topology.type=small_world", "topology.degree=2", "topology.rewire=0.2"]),
    ("fleet", ["topology.type=hypercube"]),
    ("operator", ["operator.limits.speed=0.2"]), ("operator", ["operator.limits.rate=100"]),
    ("operator", ["operator.limits.rate=100000"]), ("operator", ["operator.smoothing=0.05"]),
    ("operator", ["operator.smoothing=0.0001"]), ("operator", ["operator.release=0.2"]),
    ("operator", ["operator.mode=force"]), ("operator", ["operator.mode=drag"]),
    ("operator", ["operator.link={delay: {offset: 0.05}}"]),
    ("operator", ["operator.link={delay: {offset: 0.05}, loss: {kind: bernoulli, probability: 0.1}, seed: 4}"]),
    ("operator", ["operator.limits.workspace.min=[0, 0]"]), ("operator", ["operator.followers={share: false}"]),
    ("operator", ["operator.agent=99"]), ("operator", ["operator.trace=missing.csv"]),
    ("operator", ["operator.force={stiffness: 10}"]),
]


# Values refused on purpose; a variant takes at most one of them.
BAD = {
    'sync.Ks=-1',
    'sync.law=eq26',
    'sync.d=0',
    'seed=-2',
    'output.sample_period=0.0001',
    'output.period=0.01',
    'integrator.substeps=0',
    'dt=0.0007',
    'dt=-1',
    'controller.Kt=-1',
    'controller.Lambda=[1, 2, 3, 4]',
    'controller.gamma_inv={inertial: 0.002}',
    'controller.Ki=1',
    'failure.deadline=0.0001',
    'failure.drop_after=0.01',
    'failure.grace=1',
    'wire.max_abs_value=0',
    'wire.limit=1',
    'ros2.mirror=maybe',
    'ros2.topic=x',
    'trajectory.offset=[1, 2, 3, 4, 5, 6, 7]',
    'trajectory.speed=1',
    'colour=blue',
    'agents.0.subtask={type: wobble, gain: 1}',
    'agents.0.subtask={type: joint_centering, gain: 2.0, joints: [9], targets: [0.2]}',
    'agents.0.controller={theta_hat0: [1, 2]}',
    'agents.0.id=0',
    'agents.0.plant.device={torque_limit: 0}',
    'agents.0.plant.colour=red',
    'links.0.jitter={kind: normal, scale: 0.005, bound: 0.015, correlation: 1.5}',
    'links.0.jitter={kind: lognormal, scale: 0.005, bound: 0.015}',
    'links.0.jitter={kind: uniform, scale: 0, bound: 0.02}',
    'links.0.loss={kind: bernoulli, probability: 2}',
    'links.0.duplicate=-0.5',
    'links.0.reorder={probability: 0.1}',
    'links.0.faults=[{kind: down, start: 0.3, end: 0.2}]',
    'links.0.faults=[{kind: delay_step, start: 0.1, end: 0.2, extra_delay: -1}]',
    'links.0.faults=[{kind: flap, start: 0.1, end: 0.2}]',
    'links.0.buffer={adaptive: true, max_rate: 1.2}',
    'links.0.buffer={interpolate: true}',
    'links.0.buffer={arrival_order: true, playout_delay: 0.1}',
    'links.0.buffer={playout_delay: -0.1}',
    'links.0.delay={trace: nothing.csv}',
    'links.0.between=[1, 1]',
    'links.0.between=[1, 9]',
    'links.0.from=1',
    'links.0.latency=1',
    'fleet.count=0',
    'operator.limits.rate=100000',
    'operator.smoothing=0.0001',
    'operator.mode=drag',
    'operator.limits.workspace.min=[0, 0]',
    'operator.agent=99',
    'operator.trace=missing.csv',
    'operator.force={stiffness: 10}',
}


def kind_of(name):
    if name.startswith("omni"):
        return "omni"
    if name.startswith("urdf"):
        return "urdf"
    if name.startswith("fleet"):
        return "fleet"
    if name.startswith("operator"):
        return "operator"
    return "paper"


def variants():
    """(scenario file, overrides) of every variant, in a fixed order."""
    files = sorted(f for f in os.listdir(SCENARIOS) if f.endswith(".yaml"))
    out = []
    for f in files:  # each shipped scenario, short
        out.append((f, ["duration=0.2" if f == "fleet-128.yaml" else "duration=0.5"]))
    rng = random.Random(SEED)
    cheap = [f for f in files if f != "fleet-128.yaml"]
    while len(out) < len(files) + VARIANTS:
        f = rng.choice(cheap)
        fitting = [sets for kinds, sets in MENU if kinds in ("*", kind_of(f))]
        good = [sets for sets in fitting if sets[0] not in BAD]
        overrides = ["duration=0.5"]
        for sets in rng.sample(good, rng.randint(1, 3)):
            overrides += sets
        if rng.random() < 0.3:
            overrides += rng.choice([sets for sets in fitting if sets[0] in BAD])
        out.append((f, overrides))
    return out


def tasksync(binary, args, cwd):
    return subprocess.run([binary] + args, capture_output=True, text=True, cwd=cwd)


STAMP = re.compile(r"^\S+Z (\S+ \w+: )", re.M)  # "<ISO time> <process> <level>: " of every log line


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def comparable_summary(path):
    """summary.json without what depends on the clock, the build or the host."""
    with open(path) as f:
        s = json.load(f)
    for key in ("wall_seconds", "provenance", "build", "host", "started", "finished", "mode", "timings"):
        s.pop(key, None)
    return s


def outputs(binary, command, scenario, overrides, work):
    out = os.path.join(work, command[0])
    sets = [a for o in overrides for a in ("--set", o)]
    p = tasksync(binary, command + [scenario, "--out", out] + sets, ROOT)
    result = {"exit": p.returncode}
    if os.path.exists(os.path.join(out, "summary.json")):
        summary = comparable_summary(os.path.join(out, "summary.json"))
        result["run_id"] = summary.pop("run_id", None)
        result["scenario_sha256"] = summary.get("scenario_sha256")
        if command[0] == "run":  # what only a run over DDS has (tests/scale/scale_test.py)
            for key in ("telemetry_invalid", "telemetry_dropped", "rejected", "telemetry_gaps", "coordinator_gap",
                        "telemetry_unsent", "live_graph", "warnings"):
                summary.pop(key, None)
            summary.pop("loop", None)
            for a in summary.get("agents", {}).values():
                for key in [k for k in a if k.startswith("clock_offset")]:
                    a.pop(key)
            for l in summary.get("links", []):
                for key in [k for k in l if k.startswith(("dds_", "network_latency"))]:
                    l.pop(key)
        result["summary"] = summary
    for name in ("timeseries.csv", "links.csv"):
        if os.path.exists(os.path.join(out, name)):
            result[name] = sha(os.path.join(out, name))
    return result


def record(binary, target, sim, runs):
    records = []
    work = tempfile.mkdtemp(prefix="tasksync-variants-")
    ran = 0
    for number, (f, overrides) in enumerate(variants()):
        scenario = os.path.join("deploy", "scenarios", f)
        sets = [a for o in overrides for a in ("--set", o)]
        check = tasksync(binary, ["check", scenario] + sets, ROOT)
        entry = {"variant": number, "scenario": f, "set": overrides, "check_exit": check.returncode,
                 "check_stdout": check.stdout, "check_stderr": STAMP.sub(r"\1", check.stderr)}
        if check.returncode == 0:
            entry["resolved"] = tasksync(binary, ["check", scenario, "--resolved"] + sets, ROOT).stdout
            entry["json"] = tasksync(binary, ["check", scenario, "--json"] + sets, ROOT).stdout
            if sim:
                entry["sim"] = outputs(binary, ["sim"], scenario, overrides, os.path.join(work, str(number)))
            if ran < runs and f != "fleet-128.yaml":  # 128 processes: tests/scale runs it
                ran += 1
                entry["run"] = outputs(binary, ["run", "--clock", "virtual", "--run-id", f"variant{number}x{os.getpid()}"],
                                       scenario, overrides, os.path.join(work, str(number)))
        records.append(entry)
        print(f"\r{number + 1} variants", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    with open(target, "w") as f:
        json.dump(records, f, indent=1, sort_keys=True)
    loaded = sum(1 for r in records if r["check_exit"] == 0)
    print(f"{len(records)} variants, {loaded} load, {len(records) - loaded} refused; {ran} run over DDS")


def compare(before_file, after_file):
    with open(before_file) as f:
        before = json.load(f)
    with open(after_file) as f:
        after = json.load(f)
    if len(before) != len(after):
        sys.exit(f"{len(before)} variants against {len(after)}")
    differ = 0
    for a, b in zip(before, after):
        keys = sorted(set(a) | set(b))
        changed = [k for k in keys if a.get(k) != b.get(k)]
        if changed:
            differ += 1
            print(f"variant {a['variant']} ({a['scenario']} {' '.join(a['set'])}): {', '.join(changed)}")
            for k in changed:
                if k in ("check_stderr", "check_stdout"):
                    print(f"  before: {a.get(k, '').strip()}\n  after:  {b.get(k, '').strip()}")
    print(f"{len(before)} variants, {differ} differ")
    return 1 if differ else 0


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "list":
        for f, overrides in variants():
            print(f, " ".join(overrides))
        return 0
    if len(sys.argv) >= 4 and sys.argv[1] == "record":
        runs = int(sys.argv[sys.argv.index("--run") + 1]) if "--run" in sys.argv else 0
        record(os.path.abspath(sys.argv[2]), sys.argv[3], "--sim" in sys.argv, runs)
        return 0
    if len(sys.argv) == 4 and sys.argv[1] == "compare":
        return compare(sys.argv[2], sys.argv[3])
    sys.exit(__doc__)


if __name__ == "__main__":
    sys.exit(main())
