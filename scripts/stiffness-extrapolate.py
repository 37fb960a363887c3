#!/usr/bin/env python3
"""T_c1 and T_c2 of two spin-ups that differ only in k_N (k and 2k), and of their extrapolation to
rigid grains (issue 13, docs/spinup.md "Convergence").

A pile's packing fraction and shape change under spin for two reasons: grains rearrange (the
failure the limits are meant to detect) and contacts unload elastically as the centrifugal force
offsets gravity. The elastic part scales as 1/k_N, so with the same path at k and 2k
    d(eta_B)_rigid(T) ~ 2 d(eta_B)_2k(T) - d(eta_B)_k(T)
(Richardson extrapolation in 1/k_N, on the common grid of prescribed periods); likewise b/a and
c/a. T_c1 / T_c2 are then read off each curve with the SPEC tolerances (0.01 and 0.001).

    scripts/stiffness-extrapolate.py SPINUP_DIR_K SPINUP_DIR_2K [--t-ref 4000] [--csv out.csv]
"""
import argparse
import sys

import os as _os  # noqa: E402
import sys as _sys  # noqa: E402

_sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
import rubble_python  # noqa: E402
rubble_python.require("numpy", "h5py")

import h5py
import numpy as np


def series(d):
    with h5py.File(f"{d}/diagnostics.h5", "r") as f:
        g = f["diagnostics"]
        return {k: g[k][:] for k in ("time_s", "spin_period_target_h", "eta_b", "b_over_a", "c_over_a")}


def on_grid(s, t_ref, grid):
    """Changes from the reference row, as functions of the prescribed period (monotone after t_ref)."""
    t, T = s["time_s"], s["spin_period_target_h"]
    ok = np.isfinite(s["eta_b"]) & (t >= t_ref - 1e-6)
    k0 = np.where(ok)[0][0]
    out = {}
    for key in ("eta_b", "b_over_a", "c_over_a"):
        y = s[key][ok] - s[key][k0]
        TT = T[ok]
        # T falls with time; the first row at or below each grid period (as the SPEC limits read it).
        out[key] = np.array([y[np.where(TT <= g + 1e-9)[0][0]] if np.any(TT <= g + 1e-9) else np.nan for g in grid])
    return out


def first_crossing(grid, y, tol):
    k = np.where(np.abs(y) > tol)[0]
    return grid[k[0]] if len(k) else np.nan


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("k")
    ap.add_argument("k2")
    ap.add_argument("--t-ref", type=float, default=4000.0, help="start of the spin-up (spin.time_start_s), s")
    ap.add_argument("--csv", help="write the three curves on the period grid")
    a = ap.parse_args()
    s1, s2 = series(a.k), series(a.k2)
    lo = max(np.nanmin(s1["spin_period_target_h"]), np.nanmin(s2["spin_period_target_h"]))
    grid = np.round(np.arange(5.0, lo - 1e-9, -0.001), 4)
    c1, c2 = on_grid(s1, a.t_ref, grid), on_grid(s2, a.t_ref, grid)
    rig = {k: 2 * c2[k] - c1[k] for k in c1}
    rows = []
    for name, c in (("k_N", c1), ("2 k_N", c2), ("rigid (extrapolated)", rig)):
        tc1 = first_crossing(grid, np.maximum(np.abs(c["b_over_a"]), np.abs(c["c_over_a"])), 0.01)
        tc2 = first_crossing(grid, c["eta_b"], 0.001)
        at3 = c["eta_b"][np.argmin(np.abs(grid - 3.0))]
        rows.append((name, tc1, tc2, at3))
        print(f"{name:22s} T_c1 = {tc1:.3f} h   T_c2 = {tc2:.3f} h   d(eta_B) at 3.0 h = {at3:+.5f}")
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("period_h,deta_k,deta_2k,deta_rigid,dca_k,dca_2k,dca_rigid\n")
            for i, g in enumerate(grid):
                f.write(f"{g},{c1['eta_b'][i]},{c2['eta_b'][i]},{rig['eta_b'][i]},"
                        f"{c1['c_over_a'][i]},{c2['c_over_a'][i]},{rig['c_over_a'][i]}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
