#!/usr/bin/python3
"""Markdown tables for docs/accuracy-cost.md from study.json files written by `surge study`.

    /usr/bin/python3 scripts/accuracy_cost_tables.py docs/figures/accuracy_cost_test1.json [more.json ...]
"""
import json
import sys

# Seed Table 2 (physics.md §5): seconds on an i5-8265U, its SPH and MOC with its friction model.
SEED_SPH = {0.08: 4.556, 0.04: 17.740, 0.02: 72.025, 0.01: 281.380, 0.005: 1183.520, 0.0025: 4433.690}
SEED_MOC = {0.08: 5.404, 0.04: 19.093, 0.02: 84.534, 0.01: 310.852, 0.005: 1222.514, 0.0025: 4707.004}


def nominal(dx):
    return min(SEED_SPH, key=lambda d: abs(d - dx) / d)


def fmt(value, spec):
    return "—" if value is None else format(value, spec)


def main():
    for path in sys.argv[1:]:
        with open(path, encoding="utf-8") as handle:
            study = json.load(handle)
        runs = {(r["solver"], r["friction"], nominal(r["dx_requested"])): r for r in study["runs"]}
        frictions = list(dict.fromkeys(r["friction"] for r in study["runs"]))
        print(f"### {study['network']}: wall time of the time stepping (s, median of {study['repeat']})\n")
        header = "| Δx (m) | seed SPH | seed MOC | " + " | ".join(
            f"SPH {f} | MOC {f}" for f in frictions) + " |"
        print(header)
        print("|" + "---|" * (3 + 2 * len(frictions)))
        for dx in sorted({k[2] for k in runs}, reverse=True):
            cells = [f"{dx:g}", f"{SEED_SPH[dx]:.3f}", f"{SEED_MOC[dx]:.3f}"]
            for f in frictions:
                for solver in ("sph", "moc"):
                    run = runs.get((solver, f, dx))
                    cells.append(fmt(run and run["wall_seconds"], ".3f"))
            print("| " + " | ".join(cells) + " |")
        print(f"\n### {study['network']}: error of the valve head against the finest MOC run of the same friction\n")
        print("| solver | friction | Δx (m) | nodes | steps | wall (s) | ns/point-step | simulation RSS (MB) | L2 (eq. 19) | peak error (m) | phase error (s) |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in study["runs"]:
            l2 = "reference" if r["is_reference"] else fmt(r["l2"], ".2e")
            print(f"| {r['solver']} | {r['friction']} | {r['dx']:.4g} | {r['nodes']} | {r['steps']} | "
                  f"{r['wall_seconds']:.3f} | {r['ns_per_point_step']:.1f} | {r['simulation_rss_bytes'] / 1e6:.1f} | "
                  f"{l2} | {fmt(r['peak_error'], '+.4f')} | {fmt(r['phase_error'], '+.1e')} |")
        print("\nObserved order of L2 (least-squares over Δx, reference run excluded):\n")
        for c in study["convergence"]:
            fitted = c["l2_order"]["fitted"]
            print(f"* {c['solver']}, {c['friction']}: {fmt(fitted, '.2f')}")
        print()


if __name__ == "__main__":
    main()
