#!/usr/bin/python3
"""The seed's SPH findings with surge's numbers (docs/sph.md). Runs build/surge on the reference rig
variants and writes, into --out (default docs/figures):

  sph_vs_moc.png        valve head SPH against MOC, tests 1 and 2, dx = 0.02 m
  sph_alpha.png         artificial viscosity α = 0.1, 0.8, 1.6, 2.0 (first peaks)
  sph_resolution.png    relative L2 (seed eq. 19, and on the head change) against the finest MOC run
  sph_presmoothing.png  with and without pre-smoothing around the closure
  sph_study.json        every number quoted in docs/sph.md, including the forward-Euler failure

    /usr/bin/python3 scripts/sph_study.py [--surge build/surge] [--out docs/figures] [--finest 0.0025]
"""
import argparse
import json
import os
import subprocess
import tempfile

import h5py
import matplotlib
import numpy as np
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NETWORKS = {"test1": "networks/martins2016_test1.yaml", "test2": "networks/martins2016_test2.yaml"}


class Runner:
    def __init__(self, surge, work):
        self.surge, self.work, self.count = surge, work, 0

    def run(self, network, solver="moc", dx=0.02, sph=None, friction=None, expect_failure=False, change=None):
        """Runs a variant of `network` and returns (time, valve head, summary) or the failure text;
        `change(document)` may edit the parsed network first."""
        with open(network) as handle:
            document = yaml.safe_load(handle)
        if change:
            change(document)
        if sph:
            document.setdefault("defaults", {})["sph"] = sph
        self.count += 1
        variant = os.path.join(self.work, f"variant{self.count}.yaml")
        with open(variant, "w") as handle:
            yaml.safe_dump(document, handle)
        out = os.path.join(self.work, f"out{self.count}")
        command = [self.surge, "run", variant, "--solver", solver, "--dx", str(dx), "--out", out, "--quiet"]
        if friction:
            command += ["--friction", friction]
        result = subprocess.run(command, capture_output=True, text=True)
        if expect_failure:
            return result.returncode, result.stderr.strip(), os.path.exists(os.path.join(out, "results.h5"))
        if result.returncode != 0:
            raise SystemExit(f"{' '.join(command)} failed:\n{result.stderr}")
        with h5py.File(os.path.join(out, "results.h5"), "r") as results:
            time, head = results["time"][:], results["nodes/valve/head"][:]
        with open(os.path.join(out, "summary.json")) as handle:
            summary = json.load(handle)
        return time, head, summary


def relative_l2(time, head, reference_time, reference_head, of_change):
    """Seed eq. (19) with the reference interpolated onto the run's times; `of_change` measures the
    head change from the initial value instead of the absolute head (whose 46 m offset dominates)."""
    reference = np.interp(time, reference_time, reference_head)
    base = reference_head[0] if of_change else 0.0
    return float(np.sqrt(np.sum((head - reference) ** 2) / np.sum((reference - base) ** 2)))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--surge", default="build/surge")
    parser.add_argument("--out", default="docs/figures")
    parser.add_argument("--finest", type=float, default=0.0025, help="dx of the MOC reference run (m)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    numbers = {"units": {"head": "m", "dx": "m", "time": "s", "wall_seconds": "s"}}
    with tempfile.TemporaryDirectory() as work:
        runner = Runner(args.surge, work)

        # 1. SPH against MOC on both tests.
        figure, panels = plt.subplots(2, 1, figsize=(9, 7), dpi=120)
        numbers["sph_vs_moc"] = {}
        for axes, (test, network) in zip(panels, NETWORKS.items()):
            t_moc, h_moc, s_moc = runner.run(network, "moc")
            t_sph, h_sph, s_sph = runner.run(network, "sph")
            axes.plot(t_moc, h_moc, linewidth=0.9, label="MOC")
            axes.plot(t_sph, h_sph, linewidth=0.9, label="SPH (α = 0.8, symplectic Euler)")
            axes.set_xlim(0.25, 0.6)
            axes.set_title(f"{test}: valve head, dx = 0.02 m, steady friction")
            axes.set_xlabel("time t (s)")
            axes.set_ylabel("head H (m)")
            axes.grid(True, alpha=0.3)
            axes.legend()
            numbers["sph_vs_moc"][test] = {
                "peak_moc": s_moc["nodes"]["valve"]["head_max"], "peak_sph": s_sph["nodes"]["valve"]["head_max"],
                "l2_sph_vs_moc": relative_l2(t_sph, h_sph, t_moc, h_moc, False),
                "l2_change_sph_vs_moc": relative_l2(t_sph, h_sph, t_moc, h_moc, True),
                "wall_seconds_moc": s_moc["wall_seconds"], "wall_seconds_sph": s_sph["wall_seconds"]}
        figure.tight_layout()
        figure.savefig(os.path.join(args.out, "sph_vs_moc.png"))

        # 2. Artificial viscosity.
        t_ref, h_ref, s_ref = runner.run(NETWORKS["test1"], "moc", args.finest)
        figure, axes = plt.subplots(figsize=(9, 4.5), dpi=120)
        axes.plot(t_ref, h_ref, "k", linewidth=1.2, label=f"MOC dx = {args.finest} m")
        numbers["alpha"] = {}
        for alpha in (0.1, 0.8, 1.6, 2.0):
            t, h, s = runner.run(NETWORKS["test1"], "sph", sph={"alpha": alpha})
            axes.plot(t, h, linewidth=0.9, label=f"SPH α = {alpha}")
            numbers["alpha"][str(alpha)] = {"peak": s["nodes"]["valve"]["head_max"],
                                            "l2_change": relative_l2(t, h, t_ref, h_ref, True)}
        axes.set_xlim(0.29, 0.42)
        axes.set_title("Artificial viscosity: SPH dx = 0.02 m, test 1")
        axes.set_xlabel("time t (s)")
        axes.set_ylabel("valve head H (m)")
        axes.grid(True, alpha=0.3)
        axes.legend()
        figure.tight_layout()
        figure.savefig(os.path.join(args.out, "sph_alpha.png"))

        # 3. Resolution: both solvers against the finest MOC run, as the seed's Table 2 sweep.
        numbers["resolution"] = {"reference": f"MOC dx = {args.finest} m", "runs": []}
        for dx in (0.08, 0.04, 0.02, 0.01, 0.005, 0.0025):
            for solver in ("moc", "sph"):
                t, h, s = runner.run(NETWORKS["test1"], solver, dx)
                numbers["resolution"]["runs"].append({
                    "solver": solver, "dx": dx, "l2": relative_l2(t, h, t_ref, h_ref, False),
                    "l2_change": relative_l2(t, h, t_ref, h_ref, True),
                    "peak": s["nodes"]["valve"]["head_max"], "wall_seconds": s["wall_seconds"]})
        figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2), dpi=120)
        for solver in ("moc", "sph"):
            runs = [r for r in numbers["resolution"]["runs"] if r["solver"] == solver and r["dx"] > args.finest * 1.01 or
                    (r["solver"] == solver and solver == "sph")]
            dx = [r["dx"] for r in runs]
            left.loglog(dx, [r["l2_change"] for r in runs], "o-", label=solver.upper())
            right.loglog([r["wall_seconds"] for r in runs], [r["l2_change"] for r in runs], "o-", label=solver.upper())
        left.set_xlabel("Δx (m)")
        left.set_ylabel("relative L2 of the head change")
        left.set_title(f"against MOC dx = {args.finest} m")
        right.set_xlabel("wall time (s)")
        right.set_title("accuracy against cost")
        for axes in (left, right):
            axes.grid(True, which="both", alpha=0.3)
            axes.legend()
        figure.tight_layout()
        figure.savefig(os.path.join(args.out, "sph_resolution.png"))

        # 4. Pre-smoothing around the closure (seed §6), on the rig's closure and on an instantaneous,
        #    frictionless one at the same time, where symplectic Euler overshoots on one step.
        def instantaneous(document):
            document["defaults"]["friction"] = "none"
            for node in document["nodes"]:
                if node.get("type") == "end_valve":
                    node["maneuver"] = {"type": "instantaneous", "time": 0.269}

        figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), dpi=120)
        left.plot(t_ref, h_ref, "k", linewidth=1.2, label=f"MOC dx = {args.finest} m")
        t_exact, h_exact, _ = runner.run(NETWORKS["test1"], "moc", change=instantaneous)
        right.plot(t_exact, h_exact, "k", linewidth=1.2, label="MOC (exact at Courant 1)")
        numbers["presmoothing"] = {"power_closure": {}, "instantaneous_closure": {}}
        for label, sph in (("symplectic Euler", {}), ("symplectic Euler, pre-smoothing 7", {"presmoothing_steps": 7}),
                           ("SSP-RK3", {"integrator": "ssp_rk3"})):
            t, h, s = runner.run(NETWORKS["test1"], "sph", sph=sph)
            left.plot(t, h, linewidth=0.9, label=f"SPH, {label}")
            numbers["presmoothing"]["power_closure"][label] = {
                "peak": s["nodes"]["valve"]["head_max"], "l2_change": relative_l2(t, h, t_ref, h_ref, True)}
            t, h, s = runner.run(NETWORKS["test1"], "sph", sph=sph, change=instantaneous)
            right.plot(t, h, linewidth=0.9, label=f"SPH, {label}")
            numbers["presmoothing"]["instantaneous_closure"][label] = {
                "peak": s["nodes"]["valve"]["head_max"], "exact_peak": float(h_exact.max()),
                "l2_change": relative_l2(t, h, t_exact, h_exact, True)}
        left.set_xlim(0.29, 0.36)
        left.set_title("rig closure (8th power), steady friction")
        right.set_xlim(0.265, 0.30)
        right.set_title("instantaneous closure at 0.269 s, no friction")
        for axes in (left, right):
            axes.set_xlabel("time t (s)")
            axes.set_ylabel("valve head H (m)")
            axes.grid(True, alpha=0.3)
            axes.legend(fontsize=8)
        figure.tight_layout()
        figure.savefig(os.path.join(args.out, "sph_presmoothing.png"))

        # 5. The seed's forward Euler, forced: it must fail, and say where and when.
        code, message, wrote = runner.run(NETWORKS["test1"], "sph", sph={"integrator": "forward_euler", "force": True},
                                          expect_failure=True)
        numbers["forward_euler"] = {"exit_code": code, "message": message, "results_written": wrote}
    with open(os.path.join(args.out, "sph_study.json"), "w") as handle:
        json.dump(numbers, handle, indent=2)
    print(json.dumps(numbers, indent=2))


if __name__ == "__main__":
    main()
