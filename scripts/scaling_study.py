#!/usr/bin/python3
"""Scaling curve of `surge run` (docs/performance.md §Scaling): run time against network size and
resolution, and the cost model t ≈ τ · grid points · steps it implies.

    /usr/bin/python3 scripts/scaling_study.py [--build build] [--out out/scaling] [--repeats 3] [--threads 1]
                                              [--sides 7,12,23,32,50,72] [--dx 10,5,2.5] [--duration 2]

For every grid side n (n × n junctions, 2n(n − 1) + 2 pipes: 86 … 10 226 pipes) and every dx it
generates the looped grid of scripts/generate_grid_network.py (demands scaled by 100 / n², so the
supply flow is the same for every size), runs it REPEATS times and keeps the minimum of the
time-stepping loop (summary.json `wall_seconds`) and of the process CPU time (user + system, from
wait4), with the peak resident memory. It fits τ by least squares through the origin, t = τ · N · S
(N grid points summed over the pipes, S steps), and the two-term model t = τ_p · N · S + τ_e · P · S
(P pipes: the per-pipe cost of relations, node solves, virtual calls and recording), prints the
table and the fits as Markdown and writes OUT/scaling.csv, docs/figures/scaling_size.png and
docs/figures/scaling_resolution.png.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def generate(directory, rows, columns, dx, duration):
    """The looped grid of scripts/generate_grid_network.py, demands scaled by 100 / (rows · columns)."""
    path = os.path.join(directory, f"grid_{rows}x{columns}_dx{dx:g}.yaml")
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "generate_grid_network.py"), "--rows", str(rows),
                    "--columns", str(columns), "--demand-scale", f"{100.0 / (rows * columns):.3g}", "--dx", str(dx),
                    "--duration", str(duration), "--out", path], check=True, stdout=subprocess.DEVNULL)
    return path


def run_once(surge, network, out, threads):
    """(loop s, process CPU s, peak RSS MiB, grid points, steps, pipes) of one `surge run`."""
    child = subprocess.Popen([surge, "run", network, "--out", out, "--threads", str(threads), "--quiet"])
    _, status, usage = os.wait4(child.pid, 0)
    if status != 0:
        sys.exit(f"surge run {network} failed (status {status})")
    with open(os.path.join(out, "summary.json")) as handle:
        summary = json.load(handle)
    points = sum(pipe["reaches"] + 1 for pipe in summary["pipes"].values())
    return (summary["wall_seconds"], usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0, points,
            summary["steps"], len(summary["pipes"]))


def fit(rows):
    work = np.array([r["points"] * r["steps"] for r in rows], float)
    edges = np.array([r["pipes"] * r["steps"] for r in rows], float)
    loop = np.array([r["loop_s"] for r in rows])
    # Through the origin, weighted by 1/t so every size counts alike (relative errors).
    tau = np.sum(work * loop / loop ** 2) / np.sum(work ** 2 / loop ** 2)
    one = tau * work / loop - 1.0
    design = np.column_stack([work / loop, edges / loop])
    (tau_point, tau_pipe), *_ = np.linalg.lstsq(design, np.ones_like(loop), rcond=None)
    two = (tau_point * work + tau_pipe * edges) / loop - 1.0
    return tau, one, tau_point, tau_pipe, two


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "scaling"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--sides", default="7,12,23,32,50,72")
    parser.add_argument("--dx", default="10,5,2.5", help="m, comma-separated")
    parser.add_argument("--duration", type=float, default=2.0, help="s")
    parser.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    args = parser.parse_args()
    surge = os.path.join(args.build, "surge")
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for side in [int(word) for word in args.sides.split(",")]:
        for dx in [float(word) for word in args.dx.split(",")]:
            network = generate(args.out, side, side, dx, args.duration)
            samples = [run_once(surge, network, os.path.join(args.out, "run"), args.threads) for _ in range(args.repeats)]
            loop, cpu, rss = (min(s[i] for s in samples) for i in range(3))
            _, _, _, points, steps, pipes = samples[0]
            rows.append({"side": side, "pipes": pipes, "dx": dx, "points": points, "steps": steps, "loop_s": loop,
                         "process_cpu_s": cpu, "peak_rss_mib": rss,
                         "ns_per_point_step": loop / (points * steps) * 1e9})
            print(f"  n = {side}, dx = {dx:g} m: {pipes} pipes, {points} points, {steps} steps, loop {loop:.3f} s, "
                  f"process CPU {cpu:.2f} s", file=sys.stderr)
    with open(os.path.join(args.out, "scaling.csv"), "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    tau, one, tau_point, tau_pipe, two = fit(rows)

    print(f"threads {args.threads}, duration {args.duration} s, minimum of {args.repeats} runs; load average "
          f"{open('/proc/loadavg').read().split()[0]} at the end")
    print("| pipes | dx (m) | grid points N | steps S | loop (s) | ns per point-step | process CPU (s) | peak RSS (MiB) | one-term model error |")
    print("|---|---|---|---|---|---|---|---|---|")
    for row, error in zip(rows, one):
        print(f"| {row['pipes']} | {row['dx']:g} | {row['points']} | {row['steps']} | {row['loop_s']:.4f} | "
              f"{row['ns_per_point_step']:.2f} | {row['process_cpu_s']:.2f} | {row['peak_rss_mib']:.0f} | {100 * error:+.0f} % |")
    print(f"\none-term model t = tau N S: tau = {tau * 1e9:.2f} ns per point-step; relative error rms "
          f"{100 * np.sqrt(np.mean(one ** 2)):.0f} %, largest {100 * np.max(np.abs(one)):.0f} %")
    print(f"two-term model t = tau_p N S + tau_e P S: tau_p = {tau_point * 1e9:.2f} ns per point-step, tau_e = "
          f"{tau_pipe * 1e9:.1f} ns per pipe-step; relative error rms {100 * np.sqrt(np.mean(two ** 2)):.0f} %, "
          f"largest {100 * np.max(np.abs(two)):.0f} %")

    os.makedirs(args.figures, exist_ok=True)
    dxs = sorted({row["dx"] for row in rows}, reverse=True)
    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    for dx in dxs:
        subset = [row for row in rows if row["dx"] == dx]
        axes.loglog([r["pipes"] for r in subset], [r["loop_s"] for r in subset], "o-", label=f"dx = {dx:g} m")
        axes.loglog([r["pipes"] for r in subset], [tau * r["points"] * r["steps"] for r in subset], "k:", lw=0.8)
    axes.set_xlabel("pipes")
    axes.set_ylabel("time-stepping loop (s)")
    axes.set_title(f"surge run, looped grids, {args.duration:g} s simulated; dotted: τ·N·S, τ = {tau * 1e9:.2f} ns")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(os.path.join(args.figures, "scaling_size.png"), dpi=110)
    figure, axes = plt.subplots(figsize=(6.4, 4.4))
    for side in sorted({row["side"] for row in rows}):
        subset = sorted([row for row in rows if row["side"] == side], key=lambda r: r["dx"])
        axes.loglog([r["dx"] for r in subset], [r["loop_s"] for r in subset], "o-", label=f"{subset[0]['pipes']} pipes")
    if len(dxs) > 1:
        reference = [row for row in rows if row["side"] == max(r["side"] for r in rows)]
        top = max(reference, key=lambda r: r["dx"])
        grid = np.array(sorted(dxs))
        axes.loglog(grid, top["loop_s"] * (top["dx"] / grid) ** 2, "k:", lw=0.8, label="∝ dx⁻² (N and S both ∝ 1/dx)")
    axes.set_xlabel("dx (m)")
    axes.set_ylabel("time-stepping loop (s)")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(os.path.join(args.figures, "scaling_resolution.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
