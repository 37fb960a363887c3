#!/usr/bin/env python3
"""Failure-mode pictures (issue 14 item 4): where a pile moved between two snapshots, in its own frame.

    scripts/plot-failure.py RUN_DIR [--from SNAP] [--to SNAP] [-o PNG]
    scripts/plot-failure.py --study output/studies/table3-small [--case RCPC]

RUN_DIR is a run folder (a hold of the T_c3 search, `<study>/<case>/hold_T<mark>h`, or a spin-up);
by default the first and the last snapshot of it are compared (a hold: its branch checkpoint
`<case>/spinup/branch_T<mark>h.h5`, where it started, and its end). The rigid motion of the body between them (rotation about its spin, drift) is removed by a
least-squares rotation fitted to the particles that moved least (Kabsch, twice, dropping the 20%
that moved most), so what is left is the deformation: surface shedding shows as a coloured rim,
interior failure as a coloured core. Panels: equatorial cut (|z| < one diameter in the start's
principal frame) and polar cut (|y| < one diameter), spheres drawn to scale and coloured by their
residual displacement in particle radii; the 5% that moved most are outlined. When the end snapshot
has the RVE analysis, a second row shows the mobilized friction angle theta of each particle's RVE.

With --study: per case, one PNG for the hold at T_c3 (the shortest period held stable) and one for
the hold just past it (the longest period that was not stable), from the study's holds.csv, written
as failure.png in each hold folder.
"""
import argparse
import csv
import glob
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rubble_python  # noqa: E402

rubble_python.require("numpy", "h5py", "matplotlib")

import h5py  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
import numpy as np  # noqa: E402


def read_snapshot(path):
    with h5py.File(path, "r") as f:
        p = f["particles"]
        ids = p["id"][...]
        order = np.argsort(ids)
        out = {"id": ids[order], "x": p["position"][...][order], "r": p["radius"][...][order],
               "m": p["mass"][...][order], "time_s": float(f["header"].attrs["time_s"])}
        if "analysis" in f and "rve_theta_deg" in f["analysis"]:
            out["theta"] = f["analysis/rve_theta_deg"][...][order]
    return out


def kabsch(a, b, w):
    """Rotation R and centres ca, cb minimising sum w |R (a - ca) - (b - cb)|^2."""
    ca = np.average(a, axis=0, weights=w)
    cb = np.average(b, axis=0, weights=w)
    h = ((a - ca) * w[:, None]).T @ (b - cb)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rot = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return rot, ca, cb


def residual_displacement(start, end):
    """Per particle |deformation| between the snapshots, and both in the start's principal frame."""
    common, ia, ib = np.intersect1d(start["id"], end["id"], return_indices=True)
    a, b, m = start["x"][ia], end["x"][ib], start["m"][ia]
    keep = np.ones(len(a), bool)
    for _ in range(3):
        rot, ca, cb = kabsch(a[keep], b[keep], m[keep])
        back = (b - cb) @ rot + ca  # the end positions carried back into the start's frame
        d = np.linalg.norm(back - a, axis=1)
        keep = d <= np.quantile(d, 0.8)
    # The start's principal frame: axes of its inertia tensor, longest first (x = a, z = c).
    rel = a - np.average(a, axis=0, weights=m)
    inertia = (m[:, None, None] * (np.einsum("ij,ik->ijk", rel, rel))).sum(axis=0)
    _, axes = np.linalg.eigh(inertia)  # ascending moments: the long axis first, the short (spin) axis last
    pa = rel @ axes
    return common, ia, ib, d, pa


def draw_cut(ax, xy, r, values, sel, cmap, vmin, vmax, outline):
    coll = EllipseCollection(2 * r[sel], 2 * r[sel], np.zeros(sel.sum()), units="xy", offsets=xy[sel],
                             transOffset=ax.transData, cmap=cmap, linewidths=0.0)
    coll.set_array(values[sel])
    coll.set_clim(vmin, vmax)
    ax.add_collection(coll)
    o = sel & outline
    if o.any():
        ring = EllipseCollection(2 * r[o], 2 * r[o], np.zeros(o.sum()), units="xy", offsets=xy[o],
                                 transOffset=ax.transData, facecolors="none", edgecolors="k", linewidths=0.8)
        ax.add_collection(ring)
    lim = np.abs(xy[sel]).max() + r.max() if sel.any() else 1.0
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    return coll


def plot(start_path, end_path, out_path, title=""):
    start, end = read_snapshot(start_path), read_snapshot(end_path)
    common, ia, ib, d, pa = residual_displacement(start, end)
    r = start["r"][ia]
    rmean = float(np.mean(r))
    disp = d / rmean
    slab = 2.0 * rmean
    eq, pol = np.abs(pa[:, 2]) < slab, np.abs(pa[:, 1]) < slab
    outline = disp >= np.quantile(disp, 0.95)
    vmax = max(float(np.quantile(disp, 0.99)), 1e-3)
    has_theta = "theta" in end
    rows = 2 if has_theta else 1
    fig, axes = plt.subplots(rows, 2, figsize=(11, 5.2 * rows), squeeze=False)
    c = draw_cut(axes[0, 0], pa[:, [0, 1]], r, disp, eq, "viridis", 0.0, vmax, outline)
    axes[0, 0].set_title("equatorial cut (x = long axis, y)")
    draw_cut(axes[0, 1], pa[:, [0, 2]], r, disp, pol, "viridis", 0.0, vmax, outline)
    axes[0, 1].set_title("polar cut (x, z = spin axis)")
    fig.colorbar(c, ax=axes[0, :].tolist(), label="displacement since the start, particle radii (body frame)")
    if has_theta:
        theta = end["theta"][ib]
        good = np.isfinite(theta)
        t = np.where(good, theta, 0.0)
        lo, hi = (np.nanpercentile(theta, 2), np.nanmax(theta)) if good.any() else (0.0, 1.0)
        c2 = draw_cut(axes[1, 0], pa[:, [0, 1]], r, t, eq & good, "magma", lo, max(hi, lo + 1.0), outline)
        axes[1, 0].set_title("theta of the RVE at the end, equatorial")
        draw_cut(axes[1, 1], pa[:, [0, 2]], r, t, pol & good, "magma", lo, max(hi, lo + 1.0), outline)
        axes[1, 1].set_title("theta of the RVE at the end, polar")
        fig.colorbar(c2, ax=axes[1, :].tolist(), label="mobilized friction angle theta, deg")
    for ax in axes.flat:
        ax.set_xlabel("m")
    moved = disp[outline]
    fig.suptitle(f"{title}\n{os.path.basename(start_path)} (t = {start['time_s']:.6g} s) -> "
                 f"{os.path.basename(end_path)} (t = {end['time_s']:.6g} s); {len(common)} particles, "
                 f"median {np.median(disp):.3g} r, top 5% >= {moved.min():.3g} r (outlined)", fontsize=9)
    tmp = out_path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, out_path)
    return out_path


def snapshots(run_dir):
    snaps = sorted(glob.glob(os.path.join(run_dir, "snap_*.h5")))
    # A hold of the T_c3 search starts from its branch checkpoint in the spin-up folder.
    name = os.path.basename(os.path.normpath(run_dir))
    if name.startswith("hold_T"):
        branch = os.path.join(os.path.dirname(os.path.normpath(run_dir)), "spinup", "branch_" + name[5:] + ".h5")
        if os.path.exists(branch):
            snaps = [branch] + snaps
    if len(snaps) < 2:
        sys.exit(f"plot-failure: '{run_dir}' holds {len(snaps)} snapshot(s) (snap_*.h5); two are needed")
    return snaps


def tabulated_t_c3(study_dir, case):
    """T_c3 (h) of CASE in the study's table.csv, or None (no table, no column, or not found)."""
    table = os.path.join(study_dir, "table.csv")
    if not os.path.exists(table):
        return None
    for r in csv.DictReader(open(table)):
        if r.get("case") == case and r.get("t_c3_h"):
            try:
                return float(r["t_c3_h"])
            except ValueError:
                return None
    return None


def study_holds(study_dir, only):
    table = os.path.join(study_dir, "holds.csv")
    if not os.path.exists(table):
        sys.exit(f"plot-failure: no {table}: run the study (or `rubble study FILE --tabulate`) first")
    rows = list(csv.DictReader(open(table)))
    for case in sorted({r["case"] for r in rows}):
        if only and case not in only:
            continue
        held = sorted((float(r["period_h"]), r["verdict"]) for r in rows if r["case"] == case)
        failed = [p for p, v in held if v != "stable"]
        if not failed:
            print(f"plot-failure: {case}: no hold failed (T_c3 above the window): nothing past T_c3 to show")
            continue
        # T_c3 as the study's search decided it (table.csv: with non-monotone verdicts the shortest
        # stable mark above a confirmed creep, docs/studies.md); past it (faster spin) the failing hold
        # just shorter. Without a table: the shortest stable period above the longest failing one.
        t_c3 = tabulated_t_c3(study_dir, case)
        if t_c3 is not None and any(v != "stable" for p, v in held if p < t_c3 - 1e-9):
            past = max(p for p, v in held if v != "stable" and p < t_c3 - 1e-9)
            marks = [past, t_c3]
        else:
            past = max(failed)
            stable = [p for p, v in held if v == "stable" and p > past]
            marks = [past] + ([min(stable)] if stable else [])
        for mark in marks:
            yield case, mark, os.path.join(study_dir, case, f"hold_T{mark:.4f}h")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", nargs="?")
    ap.add_argument("--from", dest="start", help="start snapshot (default: the folder's first)")
    ap.add_argument("--to", dest="end", help="end snapshot (default: the folder's last)")
    ap.add_argument("-o", "--output", help="PNG (default: RUN_DIR/failure.png)")
    ap.add_argument("--study", help="a study folder: one PNG per case around its T_c3")
    ap.add_argument("--case", action="append", default=[])
    a = ap.parse_args()
    if a.study:
        for case, mark, hold in study_holds(a.study, a.case):
            if not os.path.isdir(hold):
                print(f"plot-failure: {case}: {hold} is missing (outputs of another machine?)")
                continue
            s = snapshots(hold)
            print(plot(s[0], s[-1], os.path.join(hold, "failure.png"), f"{case}: hold at T = {mark:.4f} h"))
        return
    if not a.run_dir:
        ap.error("give RUN_DIR or --study")
    s = snapshots(a.run_dir)
    start = a.start or s[0]
    end = a.end or s[-1]
    print(plot(start, end, a.output or os.path.join(a.run_dir, "failure.png"), a.run_dir))


if __name__ == "__main__":
    main()
