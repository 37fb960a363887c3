#!/usr/bin/env python3
"""Plots of a finished (or partly finished) `rubble study` from the CSVs in its folder:

  fig23.png  kappa_3 against phi for every case with a found T_c3, with the continuum curves
             (upper: Drucker-Prager volume average; lower: first yield at the centre) - Fig. 23
  fig19.png  critical spin rates Omega_c,1..3 against bulk density, with the fits
             Omega = kappa sqrt(4 pi G rho / 3) and the observed 2.26 h line - Fig. 19 (density studies)

    scripts/plot-study.py output/studies/table3-small
"""
import argparse
import csv
import math
import os

import os as _os  # noqa: E402
import sys as _sys  # noqa: E402

_sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
import rubble_python  # noqa: E402
rubble_python.require("numpy", "matplotlib")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

G = 6.674e-11


def rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def num(s):
    return float(s) if s not in ("", None) else math.nan


def fig23(d, out):
    if not os.path.exists(os.path.join(d, "theory.csv")):  # (a folder of density fits only)
        return None
    theory = np.genfromtxt(os.path.join(d, "theory.csv"), delimiter=",", names=True)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(theory["phi_deg"], theory["kappa_upper"], "k-", label="upper: Drucker-Prager, volume average")
    ax.plot(theory["phi_deg"], theory["kappa_lower"], "k--", label="lower: elastic sphere, yield at the centre")
    n = 0
    for r in rows(os.path.join(d, "table.csv")):
        phi, k3 = num(r["phi_deg"]), num(r["kappa_3"])
        if math.isfinite(phi) and math.isfinite(k3):
            ax.plot(phi, k3, "o", label=("%s %s" % (r["case"], r["label"])).strip())
            n += 1
    ax.set_xlabel(r"friction angle $\phi$ (deg)")
    ax.set_ylabel(r"$\kappa_3 = \Omega_{c,3} / \sqrt{4\pi G\rho_B/3}$")
    ax.set_title("spin limit against friction angle (%d case(s) with T_c3)" % n)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return out


def fig19(d, out):
    data = rows(os.path.join(d, "fig19.csv"))
    fits = {r["configuration"]: r for r in rows(os.path.join(d, "kappa.csv"))}
    if not fits:
        return None
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.5), sharey=True)
    rho_all = [num(r["bulk_density_kg_m3"]) for r in data]
    grid = np.linspace(0.9 * min(rho_all), 1.1 * max(rho_all), 100)
    for i, ax in enumerate(axes, start=1):
        for k, (conf, f) in enumerate(sorted(fits.items())):
            c = "C%d" % k
            pts = [(num(r["bulk_density_kg_m3"]), num(r["omega_c%d_rad_s" % i])) for r in data if r["configuration"] == conf]
            pts = [p for p in pts if math.isfinite(p[1])]
            if pts:
                ax.plot(*zip(*pts), "o", color=c, label=conf)
            kappa = num(f["kappa_%d" % i])
            if math.isfinite(kappa):
                ax.plot(grid, kappa * np.sqrt(4 * math.pi * G * grid / 3), "-", color=c,
                        label=r"$\kappa_%d$ = %.3f, $\rho_c$ = %.0f" % (i, kappa, num(f["rho_c%d_kg_m3" % i])))
        period = num(next(iter(fits.values()))["fit_period_h"])
        ax.axhline(2 * math.pi / (period * 3600), color="gray", ls=":", label="T = %.2f h" % period)
        ax.set_xlabel(r"bulk density $\rho_B$ (kg/m$^3$)")
        ax.set_title(r"$\Omega_{c,%d}$" % i)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel(r"critical spin rate (rad/s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("study_dir")
    a = ap.parse_args()
    for path in (fig23(a.study_dir, os.path.join(a.study_dir, "fig23.png")),
                 fig19(a.study_dir, os.path.join(a.study_dir, "fig19.png"))):
        if path:
            print(path)


if __name__ == "__main__":
    main()
