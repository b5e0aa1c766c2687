#!/usr/bin/python3
"""Plots of a crawlbench results folder (the output of `crawlbench run`).

    /usr/bin/python3 scripts/plots/crawlbench_plots.py RESULTS_DIR OUT_DIR [--trials ID ...]

Writes PNG files into OUT_DIR and OUT_DIR/index.json, the list of what was drawn
({"plots": [{"file", "kind", "title", "trial_id"?}, ...]}), which `crawlbench report` reads:

- success_rate.png: success rate per scenario with its Wilson interval (summary.json);
- tilt.png: distributions of the trials' max |pitch|, max |roll| and max tilt per scenario;
- param_<key>.png: success rate (with intervals) and max tilt against each swept or randomised
  parameter (the param.* columns of trials.csv);
- frontier.png when the folder holds a `crawlbench frontier` search (frontier.json): the fitted
  success curve with its band, the trials tried and the crossing with its interval; with a
  second parameter, the crossing of every slice with its interval (the contour and its band)
  over the trials tried, coloured by outcome;
- trajectory_<scenario>__<index>.png for each trial given with --trials (or every recorded
  trajectory without --trials): z, pitch, roll and the four flipper angles over time, the
  background coloured by controller mode, like Figs. 7-11 of Kanazawa et al. 2025.

Needs Debian's python3-matplotlib and python3-numpy; exits with status 3 and a message on
stderr when they are missing. Angles are drawn in degrees.
"""

import argparse
import csv
import json
import math
import os
import re
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch
    import numpy as np
except ImportError as error:  # pragma: no cover - exercised by the report command
    sys.stderr.write(
        "crawlbench_plots: matplotlib and numpy are needed (apt-get install python3-matplotlib "
        "python3-numpy): %s\n" % error)
    sys.exit(3)

FLIPPERS = ["LF", "LB", "RF", "RB"]
FLIPPER_COLOURS = ["#d72828", "#f09614", "#28aa3c", "#b932be"]  # as in the Embree pictures
MODE_COLOURS = {"traversing": "#ffd9b0", "driving": "#dde8f5", "none": "#eeeeee"}
OUTCOME_COLOURS = {"success": "#2c8a3e", "stuck": "#d9a300", "tipped_over": "#c0392b",
                   "timeout": "#7f8c8d", "out_of_bounds": "#8e44ad", "error": "#000000"}
DPI = 100


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def wilson(successes, n, confidence=0.95):
    """Wilson score interval (the same as the harness' summary)."""
    if n == 0:
        return (0.0, 1.0)
    # Two-sided normal quantile by bisection on erf (no scipy needed).
    target = 0.5 + confidence / 2
    lo, hi = 0.0, 10.0
    for _ in range(100):
        mid = (lo + hi) / 2
        if 0.5 * (1 + math.erf(mid / math.sqrt(2))) < target:
            lo = mid
        else:
            hi = mid
    z = (lo + hi) / 2
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    return (max(0.0, centre - half), min(1.0, centre + half))


def safe_name(text):
    return re.sub(r"[^A-Za-z0-9._-]", "_", text.replace("#", "__"))


def plot_success_rate(summary, rows, out_dir):
    scenarios = summary.get("scenarios") or []
    if not scenarios:
        return None
    names = [s.get("scenario", "?") for s in scenarios]
    rates = [s.get("success_rate") or 0.0 for s in scenarios]
    lower = [s.get("success_interval", {}).get("lower", 0.0) for s in scenarios]
    upper = [s.get("success_interval", {}).get("upper", 1.0) for s in scenarios]
    confidence = (summary.get("statistics") or {}).get("confidence", 0.95)
    fig, ax = plt.subplots(figsize=(max(5.0, 0.9 * len(names) + 2.5), 3.6), dpi=DPI)
    x = np.arange(len(names))
    ax.bar(x, rates, color="#4a78c2", width=0.6, label="success rate")
    # Clipped at 0: summaries of older versions could put an interval's end a rounding error
    # inside the rate.
    yerr = [np.maximum(0.0, np.subtract(rates, lower)), np.maximum(0.0, np.subtract(upper, rates))]
    ax.errorbar(x, rates, yerr=yerr, fmt="none",
                ecolor="black", capsize=5, label="Wilson %.0f %% interval" % (100 * confidence))
    for xi, s in zip(x, scenarios):
        ax.text(xi, 1.03, "%d/%d" % (s.get("successes", 0), s.get("trials", 0)), ha="center",
                fontsize=8)
    ax.set_xticks(x)
    ax.set_xticklabels(names, rotation=30, ha="right")
    ax.set_ylim(0, 1.12)
    ax.set_ylabel("success rate")
    ax.set_title("Success rate per scenario")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "success_rate.png"))
    plt.close(fig)
    return {"file": "success_rate.png", "kind": "success_rate",
            "title": "Success rate per scenario (Wilson %.0f %% intervals)" % (100 * confidence)}


def plot_tilt(rows, scenario_order, out_dir):
    keys = [("metrics.max_abs_pitch_rad", "max |pitch|"), ("metrics.max_abs_roll_rad", "max |roll|"),
            ("metrics.max_tilt_rad", "max tilt")]
    data = {}
    for key, _ in keys:
        data[key] = []
        for name in scenario_order:
            values = [number(r.get(key)) for r in rows if r.get("scenario") == name]
            data[key].append([math.degrees(v) for v in values if v is not None])
    if not any(any(v) for v in data.values()):
        return None
    fig, axes = plt.subplots(1, 3, figsize=(max(9.0, 1.2 * len(scenario_order) + 6), 3.8),
                             dpi=DPI, sharey=True)
    for ax, (key, label) in zip(axes, keys):
        groups = data[key]
        positions = np.arange(1, len(groups) + 1)
        non_empty = [(p, g) for p, g in zip(positions, groups) if g]
        if non_empty:
            ax.boxplot([g for _, g in non_empty], positions=[p for p, _ in non_empty],
                       widths=0.5, showfliers=False)
            for p, g in non_empty:
                jitter = np.linspace(-0.12, 0.12, len(g)) if len(g) > 1 else [0.0]
                ax.scatter(p + np.asarray(jitter), g, s=10, alpha=0.7, color="#4a78c2", zorder=3)
        ax.set_xticks(positions)
        ax.set_xticklabels(scenario_order, rotation=30, ha="right", fontsize=8)
        ax.set_title(label)
        ax.grid(axis="y", alpha=0.3)
    axes[0].set_ylabel("degrees (per trial)")
    fig.suptitle("Tilt distributions")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "tilt.png"))
    plt.close(fig)
    return {"file": "tilt.png", "kind": "tilt",
            "title": "Distributions of max |pitch|, max |roll| and max tilt per trial"}


def summary_bins(summary, key):
    """The harness' bins of a parameter over all scenarios (summary.json), or None."""
    for p in (summary.get("overall") or {}).get("parameters") or []:
        if p.get("parameter") == key:
            return p.get("bins") or None
    return None


def plot_parameter(rows, column, out_dir, confidence, summary):
    key = column[len("param."):]
    points = [(number(r.get(column)), r) for r in rows if r.get(column) not in (None, "")]
    numeric = all(v is not None for v, _ in points)
    if not points:
        return None
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9.5, 3.6), dpi=DPI)
    if numeric:
        values = sorted({v for v, _ in points})
        if len(values) <= 10:
            groups = [(v, [r for x, r in points if x == v]) for v in values]
            labels = ["%g" % v for v in values]
            centres = values
        else:
            lo, hi = values[0], values[-1]
            edges = np.linspace(lo, hi, 6)
            groups = []
            for i in range(5):
                members = [r for x, r in points
                           if edges[i] <= x < edges[i + 1] or (i == 4 and x == hi)]
                groups.append(((edges[i] + edges[i + 1]) / 2, members))
            labels = ["%.3g" % c for c, _ in groups]
            centres = [c for c, _ in groups]
    else:
        names = sorted({r.get(column) for _, r in points})
        groups = [(i, [r for _, r in points if r.get(column) == n]) for i, n in enumerate(names)]
        labels = names
        centres = list(range(len(names)))
    rates, err_lo, err_hi = [], [], []
    bins = summary_bins(summary, key)
    if numeric and bins and all(isinstance(b.get("lower"), (int, float)) for b in bins):
        # The same bins and intervals as the summary table.
        centres = [(b["lower"] + (b.get("upper") if b.get("upper") is not None else b["lower"]))
                   / 2 for b in bins]
        for b in bins:
            rate = b.get("success_rate") or 0.0
            interval = b.get("success_interval") or {}
            rates.append(rate)
            err_lo.append(max(0.0, rate - interval.get("lower", rate)))
            err_hi.append(max(0.0, interval.get("upper", rate) - rate))
    else:
        for _, members in groups:
            n = len(members)
            s = sum(1 for r in members if r.get("outcome") == "success")
            rate = s / n if n else 0.0
            lo, hi = wilson(s, n, confidence)
            rates.append(rate)
            err_lo.append(max(0.0, rate - lo))
            err_hi.append(max(0.0, hi - rate))
    ax1.errorbar(centres, rates, yerr=[err_lo, err_hi], fmt="o-", capsize=4, color="#4a78c2")
    ax1.set_ylim(-0.05, 1.05)
    ax1.set_xlabel(key)
    ax1.set_ylabel("success rate")
    ax1.set_title("success rate (Wilson intervals)")
    if not numeric:
        ax1.set_xticks(centres)
        ax1.set_xticklabels(labels, rotation=30, ha="right")
    ax1.grid(alpha=0.3)
    # Every trial: max tilt against the parameter, coloured by outcome.
    for outcome in sorted({r.get("outcome") for _, r in points}):
        xs, ys = [], []
        for v, r in points:
            if r.get("outcome") != outcome:
                continue
            tilt = number(r.get("metrics.max_tilt_rad"))
            if tilt is None:
                continue
            xs.append(v if numeric else labels.index(r.get(column)))
            ys.append(math.degrees(tilt))
        if xs:
            ax2.scatter(xs, ys, s=14, label=outcome, color=OUTCOME_COLOURS.get(outcome, "#555555"))
    ax2.set_xlabel(key)
    ax2.set_ylabel("max tilt (deg)")
    ax2.set_title("max tilt per trial")
    if not numeric:
        ax2.set_xticks(centres)
        ax2.set_xticklabels(labels, rotation=30, ha="right")
    ax2.legend(fontsize=7)
    ax2.grid(alpha=0.3)
    fig.suptitle("Against %s" % key)
    fig.tight_layout()
    name = "param_%s.png" % safe_name(key)
    fig.savefig(os.path.join(out_dir, name))
    plt.close(fig)
    return {"file": name, "kind": "parameter", "parameter": key,
            "title": "Success rate and max tilt against %s" % key}


def plot_frontier(results, rows, out_dir):
    path = os.path.join(results, "frontier.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        frontier = json.load(f)
    key = frontier["parameter"]["key"]
    target = frontier["target"]
    lines = frontier.get("lines") or []
    if not lines:
        return None
    column = "param." + key
    across = frontier.get("across")
    fig, ax = plt.subplots(figsize=(7.5, 4.2), dpi=DPI)
    if not across:
        line = lines[0]
        curve = line["curve"]
        xs = [c["x"] for c in curve]
        ax.fill_between(xs, [c["lower"] for c in curve], [c["upper"] for c in curve],
                        color="#4a78c2", alpha=0.2, label="%g %% band" %
                        (100 * frontier["confidence"]))
        ax.plot(xs, [c["mean"] for c in curve], color="#4a78c2", label="fitted P(success)")
        estimate = line["estimate"]
        ax.axvspan(estimate["lower"], estimate["upper"], color="#f0a030", alpha=0.3)
        ax.axvline(estimate["median"], color="#f08000",
                   label="P = %g at %.4g [%.4g, %.4g]" % (target, estimate["median"],
                                                          estimate["lower"], estimate["upper"]))
        ax.axhline(target, color="#888888", linestyle=":", linewidth=1)
        # Each trial at its value, success at the top, failures at the bottom.
        for outcome in sorted({r.get("outcome") for r in rows}):
            values = [number(r.get(column)) for r in rows if r.get("outcome") == outcome]
            values = [v for v in values if v is not None]
            if not values:
                continue
            y = 1.03 if outcome == "success" else -0.03
            ax.scatter(values, [y] * len(values), marker="|", s=80, alpha=0.5,
                       color=OUTCOME_COLOURS.get(outcome, "#555555"),
                       label="%s (%d)" % (outcome, len(values)))
        ax.set_ylim(-0.08, 1.08)
        ax.set_xlabel(key)
        ax.set_ylabel("P(success)")
        ax.set_title("%s: %d trials" % (frontier["scenario"], line["trials"]))
    else:
        across_column = "param." + across["key"]
        for outcome in sorted({r.get("outcome") for r in rows}):
            points = [(number(r.get(across_column)), number(r.get(column))) for r in rows
                      if r.get("outcome") == outcome]
            points = [(a, b) for a, b in points if a is not None and b is not None]
            if points:
                ax.scatter([a for a, _ in points], [b for _, b in points], s=9, alpha=0.45,
                           color=OUTCOME_COLOURS.get(outcome, "#555555"),
                           label="%s (%d)" % (outcome, len(points)))
        values = [l["across_value"] for l in lines]
        medians = [l["estimate"]["median"] for l in lines]
        ax.fill_between(values, [l["estimate"]["lower"] for l in lines],
                        [l["estimate"]["upper"] for l in lines], color="#f0a030", alpha=0.35,
                        label="%g %% band" % (100 * frontier["confidence"]))
        ax.plot(values, medians, "o-", color="#f08000",
                label="P(success) = %g" % target)
        ax.set_xlabel(across["key"])
        ax.set_ylabel(key)
        ax.set_title("%s: where P(success) = %g, %d trials" %
                     (frontier["scenario"], target, sum(l["trials"] for l in lines)))
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "frontier.png"))
    plt.close(fig)
    return {"file": "frontier.png", "kind": "frontier",
            "title": "Frontier: where %s's success probability crosses %g" %
                     (frontier["scenario"], target)}


def mode_spans(times, modes):
    """[(start, end, mode)] of constant mode."""
    spans = []
    for i, (t, m) in enumerate(zip(times, modes)):
        end = times[i + 1] if i + 1 < len(times) else t
        if spans and spans[-1][2] == m:
            spans[-1][1] = end
        else:
            spans.append([t, end, m])
    return spans


def plot_trajectory(path, trial_id, outcome, out_dir):
    rows = read_csv(path)
    if not rows:
        return None
    t = np.array([float(r["time_s"]) for r in rows])
    modes = [r.get("mode", "") for r in rows]
    spans = mode_spans(list(t), modes)
    fig, axes = plt.subplots(4, 1, figsize=(8.0, 8.0), dpi=DPI, sharex=True)
    series = [
        (axes[0], [("z_m", "z", "black", 1.0)], "z (m)"),
        (axes[1], [("pitch_rad", "pitch", "#1f4e9a", 180 / math.pi)], "pitch (deg)"),
        (axes[2], [("roll_rad", "roll", "#7a3e9d", 180 / math.pi)], "roll (deg)"),
    ]
    for ax, lines, label in series:
        for column, name, colour, scale in lines:
            ax.plot(t, [float(r[column]) * scale for r in rows], color=colour, lw=1.4, label=name)
        ax.set_ylabel(label)
    ax = axes[3]
    for f, colour in zip(FLIPPERS, FLIPPER_COLOURS):
        ax.plot(t, [math.degrees(float(r["angle_%s_rad" % f])) for r in rows], color=colour, lw=1.4,
                label=f)
        ax.plot(t, [math.degrees(float(r["target_%s_rad" % f])) for r in rows], color=colour, lw=0.8,
                ls="--")
    ax.set_ylabel("flipper angle (deg)")
    ax.set_xlabel("time (s)")
    ax.legend(ncol=4, fontsize=7, loc="upper left", title="measured (solid), target (dashed)",
              title_fontsize=7)
    used = []
    for ax in axes:
        for start, end, mode in spans:
            ax.axvspan(start, end, color=MODE_COLOURS.get(mode, "#f4f4d0"), zorder=0, lw=0)
            if mode not in used:
                used.append(mode)
        ax.grid(alpha=0.3)
    handles = [Patch(color=MODE_COLOURS.get(m, "#f4f4d0"), label=m or "(none)") for m in used]
    axes[0].legend(handles=handles, fontsize=7, loc="upper left", title="mode", title_fontsize=7)
    fig.suptitle("%s (%s)" % (trial_id, outcome))
    fig.tight_layout()
    name = "trajectory_%s.png" % safe_name(trial_id)
    fig.savefig(os.path.join(out_dir, name))
    plt.close(fig)
    return {"file": name, "kind": "trajectory", "trial_id": trial_id,
            "title": "%s: z, pitch, roll and flipper angles, background by mode" % trial_id}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("results", help="results folder of crawlbench run")
    parser.add_argument("out", help="folder for the PNG files and index.json")
    parser.add_argument("--trials", nargs="*", default=None,
                        help="trial ids whose trajectories to plot (default: every recorded one)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    csv_path = os.path.join(args.results, "trials.csv")
    if not os.path.exists(csv_path):
        sys.stderr.write("crawlbench_plots: %s not found\n" % csv_path)
        return 2
    rows = read_csv(csv_path)
    summary = {}
    summary_path = os.path.join(args.results, "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
    confidence = (summary.get("statistics") or {}).get("confidence", 0.95)
    order = [s.get("scenario") for s in summary.get("scenarios") or []]
    for r in rows:
        if r.get("scenario") not in order:
            order.append(r.get("scenario"))

    plots = []
    for made in (plot_success_rate(summary, rows, args.out), plot_tilt(rows, order, args.out),
                 plot_frontier(args.results, rows, args.out)):
        if made:
            plots.append(made)
    columns = list(rows[0].keys()) if rows else []
    for column in columns:
        if column.startswith("param."):
            made = plot_parameter(rows, column, args.out, confidence, summary)
            if made:
                plots.append(made)
    outcomes = {r.get("trial_id"): r.get("outcome", "") for r in rows}
    trajectory_dir = os.path.join(args.results, "trajectories")
    if args.trials is None:
        ids = [r.get("trial_id") for r in rows]
    else:
        ids = args.trials
    for trial_id in ids:
        path = os.path.join(trajectory_dir, safe_name(trial_id) + ".csv")
        if os.path.exists(path):
            made = plot_trajectory(path, trial_id, outcomes.get(trial_id, "?"), args.out)
            if made:
                plots.append(made)
    with open(os.path.join(args.out, "index.json"), "w") as f:
        json.dump({"plots": plots}, f, indent=1)
    sys.stderr.write("crawlbench_plots: %d plots in %s\n" % (len(plots), args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
