#!/usr/bin/python3
"""Figures of a tasksync campaign and an offline index.html (docs/campaigns.md#figures).

Reads DIR/campaign.sqlite (table runs) and DIR/plan.json, never the runs themselves, and writes
into DIR/report/: per metric, the metric against one varied key (--x), one line per value of a
second (--by), one panel per value of a third (--facet), repeats as the mean with min-max bars;
and the metric against each graph's algebraic connectivity lambda2. Failed points are listed
with their errors. Called by `tasksync sweep-report DIR`.
"""

import argparse
import html
import json
import math
import sqlite3
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tasksync_report import save  # noqa: E402  (beside this script)

# Columns of every runs row that are neither varied keys nor metrics (docs/campaigns.md).
FIXED = ["run_id", "point", "repeat", "sets", "status", "error", "wall_seconds", "lambda2"]


def column(key):
    """The database column of a varied key, as agent/campaign names it."""
    return "".join(c if c.isalnum() else "_" for c in key).rstrip("_")


def load(directory):
    plan = json.loads((directory / "plan.json").read_text())
    db = sqlite3.connect(f"file:{directory / 'campaign.sqlite'}?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    rows = [dict(r) for r in db.execute("SELECT * FROM runs ORDER BY point")]
    db.close()
    return plan, rows


def number(value):
    return isinstance(value, (int, float)) and not (isinstance(value, float) and math.isnan(value))


def sort_key(value):
    return (0, value, "") if number(value) else (1, 0, str(value))


def label_of(row, keys):
    parts = [f"{k}={row[column(k)]}" for k in keys if row.get(column(k)) is not None]
    return ", ".join(parts) if parts else "all"


def groups(rows, metric, x_col, line_keys):
    """{line label: {x value: [metric of each repeat]}} over the ok rows with a number."""
    out = defaultdict(lambda: defaultdict(list))
    for r in rows:
        if r["status"] == "ok" and number(r.get(metric)) and r.get(x_col) is not None:
            out[label_of(r, line_keys)][r[x_col]].append(r[metric])
    return out


def errorbar_line(ax, xs_values, label, categorical_index=None):
    xs = sorted(xs_values, key=sort_key)
    ys = [np.mean(xs_values[x]) for x in xs]
    lo = [y - min(xs_values[x]) for x, y in zip(xs, ys)]
    hi = [max(xs_values[x]) - y for x, y in zip(xs, ys)]
    positions = [categorical_index[x] for x in xs] if categorical_index else xs
    ax.errorbar(positions, ys, yerr=[lo, hi], marker="o", capsize=3, label=label)


def metric_figures(rows, metric, x_key, by_keys, facet_key, out, written):
    x_col = column(x_key)
    facets = sorted({r.get(column(facet_key)) for r in rows}, key=sort_key) if facet_key else [None]
    categorical = not all(number(r.get(x_col)) for r in rows if r.get(x_col) is not None)
    index = None
    if categorical:
        values = sorted({r[x_col] for r in rows if r.get(x_col) is not None}, key=sort_key)
        index = {v: k for k, v in enumerate(values)}
    fig, axes = plt.subplots(1, len(facets), figsize=(6 * len(facets), 4.5), squeeze=False, sharey=True)
    for ax, facet in zip(axes[0], facets):
        subset = [r for r in rows if facet_key is None or r.get(column(facet_key)) == facet]
        for label, xs_values in sorted(groups(subset, metric, x_col, by_keys).items()):
            errorbar_line(ax, xs_values, label, index)
        ax.set_xlabel(x_key)
        if categorical:
            ax.set_xticks(range(len(index)), [str(v) for v in index], rotation=30)
        elif all(number(v) and v > 0 for v in {r.get(x_col) for r in subset if r.get(x_col) is not None}):
            ax.set_xscale("log", base=2)
        ax.set_title(f"{facet_key}={facet}" if facet_key else metric)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(f"{metric} (mean, min-max of repeats)")
    axes[0][-1].legend(fontsize=7)
    save(fig, out, f"{metric}_vs_{x_col}", written)

    # Against lambda2: each group of repeats at its mean lambda2 (random graphs differ per repeat).
    fig, ax = plt.subplots(figsize=(7, 5))
    keys = [k for k in ([facet_key] if facet_key else []) + by_keys + [x_key]]
    by_point = defaultdict(list)
    for r in rows:
        if r["status"] == "ok" and number(r.get(metric)) and number(r.get("lambda2")):
            by_point[(label_of(r, [k for k in keys if k != x_key]), r.get(x_col))].append((r["lambda2"], r[metric]))
    series = defaultdict(lambda: ([], [], [], []))
    for (label, _), values in sorted(by_point.items(), key=lambda kv: (kv[0][0], sort_key(kv[0][1]))):
        lam = np.mean([v[0] for v in values])
        ys = [v[1] for v in values]
        s = series[label]
        s[0].append(lam)
        s[1].append(np.mean(ys))
        s[2].append(np.mean(ys) - min(ys))
        s[3].append(max(ys) - np.mean(ys))
    for label, (lam, mean, lo, hi) in sorted(series.items()):
        ax.errorbar(lam, mean, yerr=[lo, hi], marker="o", linestyle="none", capsize=3, label=label)
    ax.set_xscale("log")
    ax.set_xlabel("algebraic connectivity $\\lambda_2$ (check --json)")
    ax.set_ylabel(metric)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    save(fig, out, f"{metric}_vs_lambda2", written)


def write_index(directory, out, plan, rows, metrics, written):
    varied = plan["varied_keys"]
    ok = sum(r["status"] == "ok" for r in rows)
    failed = [r for r in rows if r["status"] != "ok"]
    wall = sum(r["wall_seconds"] or 0.0 for r in rows)
    failures = defaultdict(list)
    for r in failed:
        failures[r["error"] or "?"].append(r)
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>{html.escape(plan['campaign_file'])}</title>",
        "<style>body{font-family:sans-serif;margin:2em;max-width:1200px}table{border-collapse:collapse;"
        "margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}img{max-width:100%}</style>",
        "</head><body>",
        f"<h1>Campaign {html.escape(plan['campaign_file'])}</h1>",
        f"<p>scenario {html.escape(plan['scenario'])}, mode {plan['mode']}, {len(plan['points'])} points: "
        f"{ok} ok, {len(failed)} failed, {len(plan['points']) - len(rows)} not run; "
        f"{wall:.0f} s of point wall time in all. Varied: {html.escape(', '.join(varied))}.</p>",
        "<h2>Failed points</h2><table><tr><th>count</th><th>error</th><th>e.g. point</th></tr>",
    ]
    for error, rs in sorted(failures.items(), key=lambda kv: -len(kv[1])):
        example = ", ".join(f"{k}={rs[0].get(column(k))}" for k in varied)
        parts.append(f"<tr><td>{len(rs)}</td><td>{html.escape(error)}</td><td>{html.escape(example)}</td></tr>")
    parts.append("</table>")
    for name in written:
        parts.append(f"<h2>{html.escape(name)}</h2><img src='{name}.png' alt='{name}'>"
                     f"<p><a href='{name}.svg'>SVG</a></p>")
    parts.append("<p>Data: ../results.csv, ../campaign.sqlite.</p></body></html>")
    (out / "index.html").write_text("\n".join(parts))


def main(argv):
    parser = argparse.ArgumentParser(prog="tasksync sweep-report", description=__doc__.splitlines()[0])
    parser.add_argument("dir", type=Path)
    parser.add_argument("--metric", action="append", help="metric column (repeatable; default all)")
    parser.add_argument("--x", help="varied key on the x axis (default: the first that varies)")
    parser.add_argument("--by", action="append", help="varied key with one line per value (default: the rest)")
    parser.add_argument("--facet", help="varied key with one panel per value (default none)")
    args = parser.parse_args(argv[1:])
    try:
        plan, rows = load(args.dir)
    except (OSError, ValueError, KeyError, sqlite3.Error) as e:  # ValueError: plan.json not JSON
        print(f"tasksync sweep-report: {args.dir}: not a readable campaign directory ({e}); "
              f"if campaign.sqlite is damaged, rebuild it with `tasksync sweep --collect {args.dir}`",
              file=sys.stderr)
        return 2
    varied = plan["varied_keys"]
    metrics = args.metric or [m["column"] for m in plan["metrics"]]
    known = {m["column"] for m in plan["metrics"]} | {"wall_seconds", "lambda2"}
    for m in metrics:
        if m not in known:
            print(f"tasksync sweep-report: --metric {m}: expected one of {sorted(known)}", file=sys.stderr)
            return 2
    for key in [args.x, args.facet] + (args.by or []):
        if key is not None and key not in varied:
            print(f"tasksync sweep-report: {key}: expected a varied key: {varied}", file=sys.stderr)
            return 2
    distinct = {k: {r.get(column(k)) for r in rows} for k in varied}
    moving = [k for k in varied if len(distinct[k]) > 1]
    x_key = args.x or (moving[0] if moving else None)
    if x_key is None:
        print("tasksync sweep-report: nothing varies: expected a campaign with vary", file=sys.stderr)
        return 2
    by_keys = args.by or [k for k in moving if k not in (x_key, args.facet)]
    out = args.dir / "report"
    out.mkdir(exist_ok=True)
    written = []
    for m in metrics:
        metric_figures(rows, m, x_key, by_keys, args.facet, out, written)
    write_index(args.dir, out, plan, rows, metrics, written)
    print(f"figures: {out}/index.html ({len(written)} figures, PNG and SVG)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
