#!/usr/bin/env python3
"""Continuum spin limits against the friction angle (the curves of the paper's Fig. 23), from
`rubble theory --csv theory.csv`; optional simulated points (phi_deg, kappa) from a CSV.

    build/bin/rubble theory --phi-min 5 --phi-max 60 --phi-step 1 --csv theory.csv
    scripts/plot-theory.py theory.csv [--points kappa3.csv] [-o theory.png]
"""
import argparse

import os as _os  # noqa: E402
import sys as _sys  # noqa: E402

_sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
import rubble_python  # noqa: E402
rubble_python.require("numpy", "matplotlib")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table")
    ap.add_argument("--points", default=None, help="CSV of phi_deg,kappa from simulations")
    ap.add_argument("-o", "--output", default=None)
    a = ap.parse_args()
    d = np.genfromtxt(a.table, delimiter=",", names=True)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(d["phi_deg"], d["kappa_upper"], "k-", label="upper: Drucker-Prager, volume average (Holsapple 2007)")
    ax.plot(d["phi_deg"], d["kappa_lower"], "k--", label="lower: elastic sphere, first yield at the centre")
    if a.points:
        p = np.genfromtxt(a.points, delimiter=",", names=True)
        ax.plot(p[p.dtype.names[0]], p[p.dtype.names[1]], "o", label="simulations")
    ax.set_xlabel(r"friction angle $\phi$ (deg)")
    ax.set_ylabel(r"$\kappa = \Omega / \sqrt{4\pi G\rho/3}$")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out = a.output or a.table.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
