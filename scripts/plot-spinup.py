#!/usr/bin/env python3
"""Plots of a spin-up run (the paper's Figs. 5-21 style).

    scripts/plot-spinup.py output/demo                 # evolution figure -> output/demo/spinup.png
    scripts/plot-spinup.py output/demo --snapshot output/demo/snap_0000020000.h5
                                                       # + cross-sections and pressure vs radius

Evolution (four panels against time, the path's stages shaded): theta_max and the period T;
s_max and p_max; eta_B, b/a, c/a; coordination number and the fractions of particles with 0 and
1 contacts. Cross-sections (|z| < one particle diameter, body at that snapshot): RVE pressure p,
shear s and mobilized friction angle theta per particle, and the force network (contacts between
particles in the slice, line width ~ |sigma_i| of the pair). Pressure against particle radius:
each particle's -tr(sigma_i)/3, binned by radius (polydisperse piles).
"""
import argparse
import os

import os as _os  # noqa: E402
import sys as _sys  # noqa: E402

_sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
import rubble_python  # noqa: E402
rubble_python.require("numpy", "h5py", "matplotlib")

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_table(path):
    with h5py.File(path, "r") as f:
        return {k: f["diagnostics"][k][:] for k in f["diagnostics"]}


def finite_line(a, t, y, *args, **kw):
    """Analysis columns are NaN in the rows without an analysis pass (analysis.interval_s):
    plot the rows that have one, joined, instead of isolated points a line cannot show."""
    m = np.isfinite(y)
    return a.plot(t[m], y[m], *args, **kw)


def evolution(run_dir, out):
    d = read_table(os.path.join(run_dir, "diagnostics.h5"))
    t = d["time_s"] / 3600.0
    fig, ax = plt.subplots(4, 1, figsize=(9, 12), sharex=True)
    # Shade the stages where the prescribed period changes.
    T = d["spin_period_target_h"]
    changing = np.r_[False, np.diff(T) != 0]
    for a in ax:
        a.fill_between(t, 0, 1, where=changing, transform=a.get_xaxis_transform(), color="0.92", lw=0)
    finite_line(ax[0], t, d["theta_max_deg"], "C3", lw=0.8, label=r"$\theta_{max}$")
    ax[0].set_ylabel(r"$\theta_{max}$ (deg)")
    tw = ax[0].twinx()
    tw.plot(t, d["spin_period_h"], "k", lw=1.2, label="T (measured)")
    tw.plot(t, T, "k--", lw=0.8, label="T (path)")
    tw.set_ylabel("spin period T (h)")
    tw.legend(loc="upper right")
    finite_line(ax[1], t, d["s_max_Pa"], label=r"$s_{max}$")
    finite_line(ax[1], t, d["p_max_Pa"], label=r"$p_{max}$ (most compressive)")
    ax[1].set_ylabel("stress (Pa)")
    ax[1].legend()
    finite_line(ax[2], t, d["eta_b"], "C2", label=r"$\eta_B$")
    ax[2].set_ylabel(r"$\eta_B$")
    t2 = ax[2].twinx()
    t2.plot(t, d["b_over_a"], "C0", label="b/a")
    t2.plot(t, d["c_over_a"], "C1", label="c/a")
    t2.set_ylabel("axis ratios")
    t2.legend(loc="lower left")
    ax[3].plot(t, d["coordination_number"], "k", label="CN")
    ax[3].set_ylabel("coordination number")
    t3 = ax[3].twinx()
    finite_line(t3, t, d["zero_contact_fraction"], "C4", label="0 contacts")
    finite_line(t3, t, d["one_contact_fraction"], "C5", label="1 contact")
    t3.set_ylabel("fraction of particles")
    t3.legend(loc="lower left")
    ax[3].set_xlabel("time (h)")
    dis = np.nonzero(d["disrupted"] > 0)[0]
    if len(dis):
        for a in ax:
            a.axvline(t[dis[0]], color="r", ls=":", lw=1)
        ax[0].text(t[dis[0]], 0.95, " disruption", color="r", transform=ax[0].get_xaxis_transform(), va="top")
    fig.suptitle(os.path.normpath(run_dir))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


def sections(snapshot, out_prefix):
    with h5py.File(snapshot, "r") as f:
        x = f["particles/position"][:]
        r = f["particles/radius"][:]
        sig = f["analysis/stress"][:].reshape(-1, 3, 3)
        rve = f["analysis/rve"][:]
        p_rve = f["analysis/rves/pressure"][:]
        s_rve = f["analysis/rves/shear"][:]
        th_rve = f["analysis/rves/theta_deg"][:]
        t = f["header"].attrs["time_s"]
    c = np.average(x, axis=0, weights=r**3)
    x = x - c
    sl = np.abs(x[:, 2]) < r.max()
    has = rve >= 0
    fig, ax = plt.subplots(2, 2, figsize=(12, 11))
    for a, vals, label in [(ax[0, 0], p_rve, "RVE mean stress p (Pa, Eq. 21b; compression < 0)"), (ax[0, 1], s_rve, "RVE shear s (Pa)"),
                           (ax[1, 0], th_rve, r"mobilized friction angle $\theta$ (deg)")]:
        v = np.where(has, vals[np.clip(rve, 0, None)], np.nan)
        sc = a.scatter(x[sl, 0], x[sl, 1], c=v[sl], s=(r[sl] / r.max()) * 30, cmap="viridis")
        fig.colorbar(sc, ax=a, label=label)
        a.set_aspect("equal")
        a.set_xlabel("x (m)")
        a.set_ylabel("y (m)")
    # Force network: touching pairs in the slice (3-D distance < r_i + r_j), width ~ mean |sigma| of the two.
    a = ax[1, 1]
    idx = np.nonzero(sl)[0]
    xs, rs = x[idx], r[idx]
    mag = np.abs(np.trace(sig[idx], axis1=1, axis2=2)) / 3
    d = np.linalg.norm(xs[:, None, :] - xs[None, :, :], axis=2)
    i, j = np.nonzero((d < (rs[:, None] + rs[None, :]) * 1.02) & (np.arange(len(idx))[:, None] < np.arange(len(idx))[None, :]))
    w = (mag[i] + mag[j]) / 2
    w = 3 * w / (w.max() if len(w) and w.max() > 0 else 1)
    for k in range(len(i)):
        a.plot([xs[i[k], 0], xs[j[k], 0]], [xs[i[k], 1], xs[j[k], 1]], "k", lw=w[k])
    a.set_aspect("equal")
    a.set_title("force network (equatorial slice)")
    fig.suptitle(f"{snapshot}: t = {t:.6g} s, slice |z| < {r.max():.3g} m")
    fig.tight_layout()
    out = out_prefix + "-sections.png"
    fig.savefig(out, dpi=110)
    print(out)
    # Pressure against particle radius.
    press = -np.trace(sig, axis1=1, axis2=2) / 3
    ok = np.isfinite(press) & (press != 0)
    fig, a = plt.subplots(figsize=(7, 5))
    edges = np.unique(np.quantile(r[ok], np.linspace(0, 1, 9))) if ok.any() else np.array([0, 1])
    if len(edges) < 2:
        edges = np.array([r.min() * 0.99, r.max() * 1.01])
    mid, mean, err = [], [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = ok & (r >= lo) & (r <= hi)
        if m.any():
            mid.append(0.5 * (lo + hi))
            mean.append(press[m].mean())
            err.append(press[m].std() / np.sqrt(m.sum()))
    a.errorbar(mid, mean, yerr=err, fmt="o-")
    a.set_xlabel("particle radius (m)")
    a.set_ylabel(r"particle pressure $-\mathrm{tr}\,\sigma_i/3$ (Pa)")
    a.set_title("pressure against particle radius")
    fig.tight_layout()
    out = out_prefix + "-pressure-radius.png"
    fig.savefig(out, dpi=110)
    print(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--snapshot", action="append", default=[], help="also plot sections of this snapshot")
    ap.add_argument("-o", "--output", default=None, help="evolution PNG (default: RUN_DIR/spinup.png)")
    a = ap.parse_args()
    evolution(a.run_dir, a.output or os.path.join(a.run_dir, "spinup.png"))
    for s in a.snapshot:
        sections(s, s.rsplit(".", 1)[0])


if __name__ == "__main__":
    main()
