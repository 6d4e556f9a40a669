#!/usr/bin/python3
"""Plots of `surge study` and `surge compare` (SI units, as in the JSON files).

    /usr/bin/python3 scripts/plot_study.py study out/study          # accuracy_cost.png, convergence.png
    /usr/bin/python3 scripts/plot_study.py compare out/compare      # compare.png

`surge study` and `surge compare` call this themselves at the end; run it by hand to redraw, or with
--accuracy-cost / --convergence / --out to write the figures elsewhere (docs/figures/).
Use the system Python (/usr/bin/python3, Debian python3-matplotlib).
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SOLVER_MARKERS = {"moc": "o", "sph": "s"}
FRICTION_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink",
                    "tab:gray"]


def load(directory, name):
    path = os.path.join(directory, name)
    try:
        with open(path, encoding="utf-8") as handle:
            return json.load(handle)
    except (OSError, ValueError) as error:
        sys.exit(f"plot_study.py: cannot read {path}: {error}")


def groups(runs):
    """(solver, friction) -> runs in study order, and a colour per friction model."""
    grouped, colours = {}, {}
    for run in runs:
        grouped.setdefault((run["solver"], run["friction"]), []).append(run)
        colours.setdefault(run["friction"], FRICTION_COLOURS[len(colours) % len(FRICTION_COLOURS)])
    return grouped, colours


def plottable(run, key="l2"):
    value = run.get(key)
    return run["status"] == "ok" and value is not None and value > 0 and not run["is_reference"]


def title_of(study, what):
    reference = study["reference"]["kind"]
    return f"{study['network']}: {what} (probe '{study['probe']['name']}', reference: {reference})"


def accuracy_cost(study, path):
    grouped, colours = groups(study["runs"])
    figure, axes = plt.subplots(figsize=(8.5, 5.5), dpi=120)
    for (solver, friction), runs in grouped.items():
        points = [(r["wall_seconds"], r["l2"], r["dx"]) for r in runs if plottable(r)]
        if not points:
            continue
        points.sort()
        axes.plot([p[0] for p in points], [p[1] for p in points], marker=SOLVER_MARKERS.get(solver, "^"),
                  color=colours[friction], linestyle="-" if solver == "moc" else "--",
                  label=f"{solver}, {friction}")
        for seconds, error, dx in points:
            axes.annotate(f"{dx:.3g}", (seconds, error), textcoords="offset points", xytext=(4, 3), fontsize=6,
                          color=colours[friction])
    # One front per friction model: each model has its own reference, so only runs of the same
    # model are comparable in error.
    labelled = False
    for friction in colours:
        front = sorted((r["wall_seconds"], r["l2"]) for r in study["runs"]
                       if r.get("pareto") and plottable(r) and r["friction"] == friction)
        if front:
            axes.plot([p[0] for p in front], [p[1] for p in front], color="black", linewidth=1.0, linestyle=":",
                      marker="o", markersize=11, markerfacecolor="none",
                      label=None if labelled else "Pareto front (per friction model)")
            labelled = True
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("wall time of the time stepping, median of repeats (s)")
    axes.set_ylabel("relative L2 of the probe head (seed eq. 19, -)")
    axes.set_title(title_of(study, "accuracy against cost"), fontsize=9)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=7, loc="best")
    note = "labels: dx in m; the reference run itself (error 0) is not drawn"
    axes.text(0.01, 0.01, note, transform=axes.transAxes, fontsize=6, color="gray")
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def convergence(study, path):
    grouped, colours = groups(study["runs"])
    orders = {(c["solver"], c["friction"]): c for c in study["convergence"]}
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 5), dpi=120)
    for axes, key, order_key, label in ((left, "l2", "l2_order", "relative L2 (seed eq. 19, -)"),
                                        (right, "peak_error", "peak_error_order", "|peak head error| (m)")):
        for (solver, friction), runs in grouped.items():
            points = sorted((r["dx"], abs(r[key])) for r in runs
                            if r["status"] == "ok" and r.get(key) is not None and abs(r[key]) > 0
                            and not r["is_reference"])
            if not points:
                continue
            fitted = orders.get((solver, friction), {}).get(order_key, {}).get("fitted")
            suffix = f", p = {fitted:.2f}" if fitted is not None else ""
            axes.plot([p[0] for p in points], [p[1] for p in points], marker=SOLVER_MARKERS.get(solver, "^"),
                      color=colours[friction], linestyle="-" if solver == "moc" else "--",
                      label=f"{solver}, {friction}{suffix}")
            pairs = orders.get((solver, friction), {}).get(order_key, {}).get("pairwise", [])
            for pair in pairs:
                x = math.sqrt(pair["dx_coarse"] * pair["dx_fine"])
                y = math.sqrt(dict(points).get(pair["dx_coarse"], 1) * dict(points).get(pair["dx_fine"], 1))
                axes.annotate(f"{pair['order']:.2f}", (x, y), fontsize=6, color=colours[friction],
                              textcoords="offset points", xytext=(0, 4))
        axes.set_xscale("log")
        axes.set_yscale("log")
        axes.set_xlabel("grid spacing dx (m)")
        axes.set_ylabel(label)
        axes.grid(True, which="both", alpha=0.3)
        axes.legend(fontsize=7, loc="best", title="p: fitted observed order", title_fontsize=7)
    left.set_title(title_of(study, "convergence"), fontsize=9)
    right.set_title("small numbers: order between neighbouring dx", fontsize=8)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def compare(result, path):
    rows = result["pipes"]
    if not rows:
        sys.exit("plot_study.py: compare.json has no pipes to plot")
    labels = [f"{r['pipe']}\n{r['run_b']} vs {r['run_a']}" for r in rows]
    positions = range(len(rows))
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), dpi=120)
    width = 0.38
    left.bar([p - width / 2 for p in positions], [r["l2_head_start"] for r in rows], width, label="head at start")
    left.bar([p + width / 2 for p in positions], [r["l2_head_end"] for r in rows], width, label="head at end")
    left.set_xticks(list(positions), labels, fontsize=7)
    left.set_ylabel("relative L2 between the runs (seed eq. 19, -)")
    left.set_title(f"{result['network']}: difference per pipe", fontsize=9)
    left.legend(fontsize=7)
    shares_a = [r["time_share_a"] or 0 for r in rows]
    shares_b = [r["time_share_b"] or 0 for r in rows]
    right.bar([p - width / 2 for p in positions], shares_a, width, label=f"run {rows[0]['run_a']}")
    right.bar([p + width / 2 for p in positions], shares_b, width, label=f"run {rows[0]['run_b']}")
    right.set_xticks(list(positions), labels, fontsize=7)
    right.set_ylabel("estimated share of the run time (-)")
    right.set_title("time share per pipe (estimate: points x steps x ns per point-step)", fontsize=8)
    right.legend(fontsize=7)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    study_parser = commands.add_parser("study", help="accuracy_cost.png and convergence.png from DIR/study.json")
    study_parser.add_argument("directory")
    study_parser.add_argument("--accuracy-cost", help="output PNG (default DIR/accuracy_cost.png)")
    study_parser.add_argument("--convergence", help="output PNG (default DIR/convergence.png)")
    compare_parser = commands.add_parser("compare", help="compare.png from DIR/compare.json")
    compare_parser.add_argument("directory")
    compare_parser.add_argument("--out", help="output PNG (default DIR/compare.png)")
    args = parser.parse_args()
    if args.command == "study":
        study = load(args.directory, "study.json")
        accuracy_cost(study, args.accuracy_cost or os.path.join(args.directory, "accuracy_cost.png"))
        convergence(study, args.convergence or os.path.join(args.directory, "convergence.png"))
    else:
        compare(load(args.directory, "compare.json"), args.out or os.path.join(args.directory, "compare.png"))


if __name__ == "__main__":
    main()
