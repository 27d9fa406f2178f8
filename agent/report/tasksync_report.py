#!/usr/bin/python3
"""Figures of a tasksync run (the paper's Fig. 2-10), an offline index.html and replay.html.

Reads a run directory's summary.json and timeseries.csv (never recomputes the controller) and
writes PNG and SVG figures plus index.html into it, and, from scene.json, replay.html: the live
view's page with the run embedded (docs/live-view.md), linked from index.html. With a second directory, the error figures
overlay both runs (e.g. eq. 17 against eq. 25). Called by `tasksync report DIR [DIR2]`.
"""

import csv
import html
import json
import math
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES = "xyz"
# The live view's page, as the coordinator serves it: installed beside this script
# (share/tasksync), else the source tree's; TASKSYNC_LIVE_PAGE overrides.
HERE = Path(__file__).resolve().parent
LIVE_PAGE = Path(os.environ.get("TASKSYNC_LIVE_PAGE", next(
    (p for p in (HERE / "live.html", HERE.parent / "distributed" / "web" / "live.html") if p.exists()),
    HERE / "live.html")))
# Rows per second of scenario time the replay keeps: above the live view's 50 frames/s.
REPLAY_RATE = 50.0


class Run:
    """One run's outputs: summary.json and timeseries.csv split per agent."""

    def __init__(self, directory):
        self.dir = Path(directory)
        with open(self.dir / "summary.json") as f:
            self.summary = json.load(f)
        with open(self.dir / "timeseries.csv", newline="") as f:
            rows = list(csv.reader(f))
        header, body = rows[0], rows[1:]
        self.columns = header
        data = np.array([[float(v) if v else math.nan for v in row] for row in body])
        col = {name: k for k, name in enumerate(header)}
        self.agents = {}
        for agent_id in sorted({int(v) for v in data[:, col["agent"]]}):
            rows_of = data[data[:, col["agent"]] == agent_id]
            self.agents[agent_id] = {name: rows_of[:, k] for name, k in col.items()}
        self.task_dim = sum(1 for name in header if name.startswith("x") and name[1:].isdigit())

    @property
    def label(self):
        s = self.summary
        return f"{s['scenario']} ({s['sync_law']}, {s['mode']}, {s['clock']})"

    def series(self, agent_id, prefix):
        """Columns prefix0, prefix1, ... that hold numbers for this agent."""
        a = self.agents[agent_id]
        out = []
        k = 0
        while f"{prefix}{k}" in a:
            values = a[f"{prefix}{k}"]
            if not np.all(np.isnan(values)):
                out.append(values)
            k += 1
        return out


def save(fig, directory, name, written):
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(directory / f"{name}.{ext}", dpi=120)
    plt.close(fig)
    written.append(name)


def paths_figure(run, written):
    """Fig. 2 / 5: end-effector paths against the desired path (x-y plane)."""
    fig, ax = plt.subplots(figsize=(6, 5))
    first = next(iter(run.agents))
    ax.plot(run.agents[first]["xd0"], run.agents[first]["xd1"], "k--", lw=1.5, zorder=5, label="desired $X_d$")
    for agent_id, a in run.agents.items():
        ax.plot(a["x0"], a["x1"], lw=1, label=f"agent {agent_id}")
        ax.plot(a["x0"][0], a["x1"][0], "o", ms=4, color=ax.lines[-1].get_color())
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"End-effector paths\n{run.label}")
    ax.legend(fontsize=8)
    save(fig, run.dir, "paths", written)


def joints_figures(run, written):
    """Fig. 3: joint angles of each redundant agent, with its joint-centring targets."""
    for agent_id, a in run.agents.items():
        info = run.summary["agents"][str(agent_id)]
        if info["dof"] <= run.task_dim:
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        for k, q in enumerate(run.series(agent_id, "q")):
            ax.plot(a["t"], q, lw=1, label=f"$q_{{{agent_id}{k + 1}}}$")
        subtask = info.get("subtask", {})
        terms = subtask if isinstance(subtask, list) else [subtask]  # several terms are a list
        for term in terms:
            if term.get("type") == "joint_centering":
                for joint, target in zip(term["joints"], term["targets"]):
                    ax.axhline(target, color="k", ls="--", lw=1, label=f"target $q_{{{agent_id}{joint}}}$ = {target} rad")
        types = " + ".join(term.get("type", "none") for term in terms)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("joint angle [rad]")
        ax.set_title(f"Joint angles of agent {agent_id} (sub-task: {types})\n{run.label}")
        ax.legend(fontsize=8)
        save(fig, run.dir, f"joints_agent{agent_id}", written)


def manipulability_figure(run, written):
    """Fig. 4: det(J J^T) over time."""
    fig, ax = plt.subplots(figsize=(7, 4))
    for agent_id, a in run.agents.items():
        ax.plot(a["t"], a["det_jjt"], lw=1, label=f"agent {agent_id}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("det(J J$^T$) [m$^4$]")
    ax.set_title(f"Manipulability\n{run.label}")
    ax.legend(fontsize=8)
    save(fig, run.dir, "manipulability", written)


def neighbour_pairs(run):
    return [(p["a"], p["b"]) for p in run.summary["pairs"]]


def sync_errors_figure(runs, written):
    """Fig. 6 / 7 / 9a: per-axis sync errors X_b - X_a between neighbours, whole run (left) and
    from 5 s on (right, where the laws differ); a second run dashed."""
    base = runs[0]
    fig, axes = plt.subplots(base.task_dim, 2, figsize=(11, 2.6 * base.task_dim), sharex="col", squeeze=False)
    for style, run in zip(("-", "--"), runs):
        for axis in range(base.task_dim):
            for n, (a, b) in enumerate(neighbour_pairs(run)):
                # Over the rows both agents have: a real-time run can miss an agent's row.
                t, rows_a, rows_b = np.intersect1d(run.agents[a]["t"], run.agents[b]["t"], return_indices=True)
                error = run.agents[b][f"x{axis}"][rows_b] - run.agents[a][f"x{axis}"][rows_a]
                label = f"{b}-{a}" + (f", {run.summary['sync_law']}" if len(runs) > 1 else "")
                axes[axis][0].plot(t, error, style, lw=1, color=f"C{n}", label=label)
                late = t >= 5.0
                axes[axis][1].plot(t[late], error[late], style, lw=1, color=f"C{n}", label=label)
            axes[axis][0].set_ylabel(f"{AXES[axis]}$_b$ - {AXES[axis]}$_a$ [m]")
    for col in range(2):
        axes[-1][col].set_xlabel("t [s]")
    axes[0][1].set_title("from t = 5 s")
    axes[0][1].legend(fontsize=7, ncol=2)
    fig.suptitle("Synchronization errors\n" + " vs ".join(r.label for r in runs))
    save(fig, base.dir, "sync_errors", written)


def tracking_errors_figure(runs, written):
    """|X - X_d| per agent on a log scale; a second run dashed."""
    fig, ax = plt.subplots(figsize=(8, 4))
    for style, run in zip(("-", "--"), runs):
        for n, (agent_id, a) in enumerate(run.agents.items()):
            ax.semilogy(a["t"], np.maximum(a["tracking_error"], 1e-12), style, lw=1, color=f"C{n}",
                        label=f"agent {agent_id}" + (f", {run.summary['sync_law']}" if len(runs) > 1 else ""))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|X - X$_d$| [m]")
    ax.set_title("Tracking errors\n" + " vs ".join(r.label for r in runs))
    ax.legend(fontsize=7, ncol=2)
    save(fig, runs[0].dir, "tracking_errors", written)


def per_agent_figure(run, written, prefix, name, ylabel, title):
    """One subplot per agent of the columns prefix0.. (Fig. 9b: J^T tau; Fig. 10: Theta_hat)."""
    ids = list(run.agents)
    fig, axes = plt.subplots(len(ids), 1, figsize=(8, 2.2 * len(ids)), sharex=True, squeeze=False)
    for ax, agent_id in zip(axes[:, 0], ids):
        for k, values in enumerate(run.series(agent_id, prefix)):
            ax.plot(run.agents[agent_id]["t"], values, lw=1, label=f"{k + 1}")
        ax.set_ylabel(f"agent {agent_id}\n{ylabel}")
        ax.legend(fontsize=6, ncol=5, loc="upper right")
    axes[-1][0].set_xlabel("t [s]")
    axes[0][0].set_title(f"{title}\n{run.label}")
    save(fig, run.dir, name, written)


def delays_figure(run, written):
    """Configured T(t) per link against T^, the age of what the sync law used (links.csv)."""
    path = run.dir / "links.csv"
    if not path.exists() or not run.summary["links"]:
        return
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    links = sorted({(int(r["from"]), int(r["to"])) for r in rows})
    fig, axes = plt.subplots(len(links), 1, figsize=(8, 1.6 * len(links) + 1), sharex=True, squeeze=False)
    for ax, (a, b) in zip(axes[:, 0], links):
        mine = [r for r in rows if int(r["from"]) == a and int(r["to"]) == b]
        t = np.array([float(r["t"]) for r in mine])
        configured = np.array([float(r["delay_configured"]) for r in mine])
        effective = np.array([float(r["delay_effective"]) if r["delay_effective"] else math.nan for r in mine])
        ax.plot(t, configured, "k-", lw=1, label="configured T(t)")
        ax.plot(t, effective, "-", lw=0.8, color="C1", label="effective $\\hat T$(t)")
        ax.set_ylabel(f"{a}->{b} [s]")
    axes[0][0].legend(fontsize=7, loc="upper right")
    axes[-1][0].set_xlabel("t [s]")
    axes[0][0].set_title(f"Link delays: configured and as used by the sync law\n{run.label}")
    save(fig, run.dir, "delays", written)


def lateness_figure(run, written):
    """Real-time runs: wake-up lateness of each agent's 1 kHz loop (p50, p99, max)."""
    loops = run.summary.get("loop")
    if not loops:
        return
    ids = sorted(loops, key=int)
    stats = ("lateness_p50", "lateness_p99", "lateness_max")
    fig, ax = plt.subplots(figsize=(7, 4))
    width = 0.25
    for k, stat in enumerate(stats):
        ax.bar(np.arange(len(ids)) + (k - 1) * width, [loops[i][stat] * 1e6 for i in ids], width,
               label=stat.split("_")[1])
    ax.set_xticks(np.arange(len(ids)), [f"agent {i}\n{loops[i]['deadline_misses']} misses" for i in ids])
    ax.set_yscale("log")
    ax.set_ylabel("wake-up lateness [µs]")
    ax.set_title(f"Real-time loop lateness\n{run.label}")
    ax.legend(fontsize=8)
    save(fig, run.dir, "loop_lateness", written)


def fmt(value, digits=4):
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return html.escape(str(value))


def table(rows, columns):
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "".join("<tr>" + "".join(f"<td>{fmt(r.get(c))}</td>" for c in columns) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


PROVENANCE_KEYS = ["run_id", "tasksync_version", "git_revision", "scenario_sha256", "seed"]


def provenance_line(summary):
    """Which code and which resolved scenario made this run (summary.json's provenance keys)."""
    return ("<p class='provenance'>" + ", ".join(
        f"{key} <code>{fmt(summary.get(key))}</code>" for key in PROVENANCE_KEYS) + "</p>")


def write_replay(run):
    """replay.html: the live page with scene.json and timeseries.csv (REPLAY_RATE rows a second,
    and the last) embedded, so that it plays from the file system with no server. False without scene.json."""
    if not (run.dir / "scene.json").exists():
        return False
    scene = json.loads((run.dir / "scene.json").read_text())
    lines = (run.dir / "timeseries.csv").read_text().splitlines()
    kept, next_t = [lines[0]], -math.inf
    last_t = float(lines[-1].split(",", 1)[0])
    for line in lines[1:]:
        t = float(line.split(",", 1)[0])
        if t >= next_t - 1e-9 or t == last_t:
            next_t = t + 1.0 / REPLAY_RATE
            current = t
        if t == current:
            kept.append(line)
    data = json.dumps({"scene": scene, "timeseries": "\n".join(kept)}).replace("</", "<\\/")
    page = LIVE_PAGE.read_text().replace("<!--REPLAY-->", f"<script>window.TASKSYNC_REPLAY = {data};</script>", 1)
    (run.dir / "replay.html").write_text(page)
    return True


def write_index(run, figures, others, replay):
    s = run.summary
    agents = [dict(agent=k, **v) for k, v in s["agents"].items()]
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>{html.escape(s['scenario'])}</title>",
        "<style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse;"
        "margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}img{max-width:100%}"
        "</style></head><body>",
        f"<h1>{html.escape(run.label)}</h1>",
        "<p><a href='replay.html'>Replay the run in the live view</a></p>" if replay else "",
        f"<p>status <b>{fmt(s['status'])}</b>, duration {fmt(s['duration'])} s, dt {fmt(s['dt'])} s, "
        f"Ks {fmt(s['Ks'])}, wall {fmt(s['wall_seconds'])} s, sync settle time {fmt(s['sync_settle_time'])} s"
        + (f"; compared with {', '.join(html.escape(o.label) for o in others)}" if others else "") + "</p>",
        provenance_line(s),
        "<h2>Agents</h2>",
        table(agents, ["agent", "dof", "tracking_error_final", "tracking_error_max_after_10s",
                       "det_JJt_initial", "det_JJt_final"]),
        "<h2>Neighbour pairs</h2>",
        table(s["pairs"], ["a", "b", "sync_error_rms", "sync_error_rms_after_5s", "sync_error_max_after_10s"]),
        "<h2>Links</h2>",
        table(s["links"], ["from", "to", "delay_configured_mean", "delay_measured_p50", "delay_measured_p99",
                           "delay_measured_max", "network_latency_p50", "sent", "received", "lost",
                           "late_dropped", "duplicates", "invalid"]),
    ]
    for name in figures:
        parts.append(f"<h2>{html.escape(name)}</h2><img src='{name}.png' alt='{name}'>"
                     f"<p><a href='{name}.svg'>SVG</a></p>")
    parts.append("</body></html>")
    (run.dir / "index.html").write_text("\n".join(parts))


def main(argv):
    if len(argv) not in (2, 3):
        print("usage: tasksync_report.py RUN_DIR [OTHER_RUN_DIR]", file=sys.stderr)
        return 2
    runs = [Run(d) for d in argv[1:]]
    run = runs[0]
    replay = write_replay(run)
    written = []
    paths_figure(run, written)
    joints_figures(run, written)
    manipulability_figure(run, written)
    sync_errors_figure(runs, written)
    tracking_errors_figure(runs, written)
    per_agent_figure(run, written, "jt_tau", "sync_torque", "J$^T\\tau$ [N m]", "Synchronizing torque J^T tau")
    per_agent_figure(run, written, "theta_hat", "theta_hat", "$\\hat\\Theta$", "Parameter estimates")
    delays_figure(run, written)
    lateness_figure(run, written)
    write_index(run, written, runs[1:], replay)
    print(f"figures: {run.dir}/index.html ({len(written)} figures, PNG and SVG)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
