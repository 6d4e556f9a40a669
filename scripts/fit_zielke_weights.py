#!/usr/bin/python3
"""Fits the `surge14` exponential sum to Zielke's laminar weighting function (docs/friction.md).

    /usr/bin/python3 scripts/fit_zielke_weights.py [--terms 14]

Prints weights m_k and exponents n_k of W(τ) ≈ Σ m_k exp(−n_k τ) that minimise the largest relative
error on 1e-8 ≤ τ ≤ 1 (the first exponent is fixed at the first zero of J2 squared, so the long-time
decay is exact), and that error. The coefficients in src/friction/weighting.cpp came from this script;
tests/unit/weighting_test.cpp checks them against the exact W. Needs numpy and scipy (Debian's
python3-numpy, python3-scipy).
"""
import argparse

import numpy as np
from scipy.optimize import least_squares, nnls
from scipy.special import jn_zeros

BESSEL_ZEROS_SQUARED = jn_zeros(2, 12) ** 2
SHORT_TIME = [0.282095, -1.25, 1.057855, 0.9375, 0.396696, -0.351563]  # Zielke 1968, τ ≤ 0.02


def zielke(tau):
    """Zielke's exact W: the short-time series for τ < 0.02, the J2-zero sum beyond."""
    out = np.empty_like(tau)
    short = tau < 0.02
    t = tau[short]
    out[short] = sum(c * t ** ((j - 1) / 2) for j, c in enumerate(SHORT_TIME))
    out[~short] = np.exp(-np.outer(tau[~short], BESSEL_ZEROS_SQUARED)).sum(axis=1)
    return out


def fit(terms):
    tau = np.logspace(-8.5, 0.2, 1500)
    exact = zielke(tau)
    inside = (tau >= 1e-8) & (tau <= 1.0)
    # Start: the first two J2 exponents, then a log grid; non-negative least squares for the weights.
    start = np.concatenate([BESSEL_ZEROS_SQUARED[:2],
                            10 ** np.linspace(np.log10(BESSEL_ZEROS_SQUARED[1]) + 0.5, 9.2, terms - 2)])
    weights, _ = nnls(np.exp(-np.outer(tau, start)) / exact[:, None], np.ones_like(tau))
    x = np.concatenate([np.log(np.maximum(weights, 1e-3)), np.log(start[1:])])

    def unpack(x):
        return np.exp(x[:terms]), np.concatenate([[BESSEL_ZEROS_SQUARED[0]], np.exp(x[terms:])])

    def relative_error(x):
        m, n = unpack(x)
        return np.exp(-np.outer(tau, n)) @ m / exact - 1.0

    x = least_squares(relative_error, x, method="lm", max_nfev=20000).x
    # Towards the minimax fit: least squares of |error|^(p/2) for growing p.
    for p in (4, 8, 16):
        x = least_squares(lambda x: np.abs(relative_error(x)) ** (p / 2) * np.sign(relative_error(x)), x,
                          max_nfev=5000).x
    m, n = unpack(x)
    return m, n, np.abs(relative_error(x))[inside].max()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--terms", type=int, default=14)
    args = parser.parse_args()
    m, n, worst = fit(args.terms)
    print("weights   =", ", ".join(f"{v:.6g}" for v in m))
    print("exponents =", ", ".join(f"{v:.6g}" for v in n))
    print(f"worst relative error on 1e-8 <= tau <= 1: {worst:.3e}")


if __name__ == "__main__":
    main()
