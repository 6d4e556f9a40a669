#!/usr/bin/python3
"""Valve head of one network under several friction models, and a table of their damping and cost.

    python3 scripts/plot_friction_models.py A/results.h5 B/results.h5 --labels none steady \
        --out friction.png --table friction.json

Reads each results.h5 and the summary.json beside it (SI units as stored). The table gives, per model,
the peak valve head (m), the valve-head range over the last wave period 4L/c (m) and the run's wall
time (s).
"""
import argparse
import json
import os

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", nargs="+")
    parser.add_argument("--labels", nargs="+", required=True)
    parser.add_argument("--node", default="valve")
    parser.add_argument("--out", required=True, help="output PNG")
    parser.add_argument("--table", required=True, help="output JSON table")
    args = parser.parse_args()
    if len(args.labels) != len(args.results):
        parser.error("one label per results file")

    figure, (whole, zoom) = plt.subplots(2, 1, figsize=(9, 7), dpi=120)
    table = {}
    for path, label in zip(args.results, args.labels):
        with h5py.File(path, "r") as results:
            time = results["time"][:]
            head = results[f"nodes/{args.node}/head"][:]
        with open(os.path.join(os.path.dirname(path), "summary.json")) as handle:
            summary = json.load(handle)
        pipe = next(iter(summary["pipes"].values()))
        length = sum(p["dx"] * p["reaches"] for p in summary["pipes"].values())
        period = 4.0 * length / pipe["wave_speed"]
        last = time > time[-1] - period
        table[label] = {
            "peak_valve_head_m": float(head.max()),
            "last_period_range_m": float(np.ptp(head[last])),
            "wall_seconds": summary["wall_seconds"],
            "friction": pipe.get("friction_details", {}),
        }
        whole.plot(time, head, linewidth=0.8, label=label)
        zoom.plot(time, head, linewidth=0.9, label=label)
    for axes in (whole, zoom):
        axes.set_xlabel("time t (s)")
        axes.set_ylabel(f"head at {args.node} H (m)")
        axes.grid(True, alpha=0.3)
    whole.set_title("Valve head by friction model (seed rig, test 1, MOC, dx = 0.02 m)")
    zoom.set_xlim(0.25, 0.45)
    zoom.set_title("first periods")
    whole.legend(loc="lower left", ncol=2, fontsize=8)
    figure.tight_layout()
    figure.savefig(args.out)
    with open(args.table, "w") as handle:
        json.dump(table, handle, indent=2)


if __name__ == "__main__":
    main()
