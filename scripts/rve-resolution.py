#!/usr/bin/env python3
"""How the mobilized friction angle depends on the RVE size (Eqs. 15-16, 20): theta_max regrouped
from a snapshot's per-particle stresses into RVEs of other sizes.

    scripts/rve-resolution.py SNAP.h5 [SNAP.h5 ...] [--rve-particles 300,150,75,38] [--csv OUT]
    scripts/rve-resolution.py --study output/studies/table3-small --case PPC [--rubble build/bin/rubble]

phi (Eq. 20's max over the RVEs) is a maximum over few samples at the studies' ~2,000 spheres: with
RVEs of ~300 particles (the paper's size, `analysis.rve_particles`) such a pile has ~8 of them,
where the paper's 40,000-100,000 spheres have 130-330. This script takes the per-particle
moments V_i sigma_i a snapshot stores (/analysis/stress x /analysis/voronoi_volume, over the
particles the run put in an RVE), splits them again with rubble's own tree (analysis/GranularStress.cpp:
halve along the longest extent at the median, ties by index, until a leaf holds at most
sqrt(2) x rve_particles) and prints, per size, the number of RVEs and theta_max. At the file's own
size it must give the file's RVEs back (checked; a mismatch is an error), so the other rows are the
same analysis with only the RVE size changed.

With --study/--case: the snapshots of the case's hold at T_c3 (the shortest stable mark of
holds.csv; the body at the critical spin), the maximum over them per size, and where the case's
kappa_3 lies against the continuum limits at each such phi (`rubble theory`). It reads the study's
table.csv; it runs nothing but `rubble theory`.
"""
import argparse
import csv
import glob
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rubble_python  # noqa: E402

rubble_python.require("numpy", "h5py")
import h5py  # noqa: E402
import numpy as np  # noqa: E402


def split(x, idx, max_leaf, group, nxt):
    """analysis/GranularStress.cpp split(): groups numbered depth first, left half first."""
    stack = [idx]
    # Depth-first, left before right, as the C++ recursion.
    while stack:
        part = stack.pop()
        if len(part) <= max_leaf:
            group[part] = nxt
            nxt += 1
            continue
        span = x[part].max(axis=0) - x[part].min(axis=0)
        axis = 0 if span[0] >= span[1] and span[0] >= span[2] else (1 if span[1] >= span[2] else 2)
        mid = len(part) // 2
        # The mid smallest by (coordinate, index): what std::nth_element leaves on the left.
        key = np.lexsort((part, x[part, axis]))
        left, right = part[key[:mid]], part[key[mid:]]
        stack.append(right)
        stack.append(left)
    return nxt


def partition(x, take, rve_particles):
    group = np.full(len(x), -1, dtype=np.int64)
    idx = np.flatnonzero(take)
    if len(idx):
        split(x, idx, max(1, int(math.sqrt(2.0) * rve_particles)), group, 0)
    return group


def theta_deg(sigma):
    """Eq. 20 on the symmetric part's principal stresses (compression negative); NaN in tension."""
    s = 0.5 * (sigma + sigma.T)
    ev = np.linalg.eigvalsh(s)  # ascending: s3 (most compressive) first
    s1, s3 = ev[2], ev[0]
    centre = 0.5 * (s1 + s3)
    if not centre < 0:
        return float("nan")
    return math.degrees(math.asin(min(1.0, max(-1.0, -0.5 * (s1 - s3) / centre))))


def rve_thetas(moment, volume, group):
    n = group.max() + 1
    out = np.full(n, np.nan)
    for j in range(n):
        sel = group == j
        out[j] = theta_deg(moment[sel].sum(axis=0).reshape(3, 3) / volume[sel].sum())
    return out


def read_snapshot(path):
    with h5py.File(path, "r") as f:
        if "analysis" not in f:
            sys.exit(f"rve-resolution: {path} has no /analysis group (a snapshot written with analysis.enabled)")
        a = f["analysis"]
        x = f["particles/position"][...]
        ids = f["particles/id"][...]
        stress = a["stress"][...]
        vol = a["voronoi_volume"][...]
        rve = a["rve"][...]
        own = a["rves/theta_deg"][...]
        t = float(f["header"].attrs["time_s"]) if "time_s" in f["header"].attrs else float("nan")
    # rubble partitions in its state order; snapshots are in id order, the state too (no reordering).
    if np.any(np.diff(ids.astype(np.int64)) <= 0):
        order = np.argsort(ids, kind="stable")
        x, stress, vol, rve = x[order], stress[order], vol[order], rve[order]
    return dict(x=x, moment=stress * vol[:, None], volume=vol, rve=rve, own=own, time=t)


def run_rve_particles(path):
    """analysis.rve_particles of the run that wrote the snapshot (its /config), or None."""
    with h5py.File(path, "r") as f:
        text = f["config"][()] if "config" in f else b""
    text = text.decode() if isinstance(text, bytes) else str(text)
    section = None
    for line in text.splitlines():
        line = line.split("#")[0].strip()
        if line.startswith("["):
            section = line.strip("[]").strip()
        elif section == "analysis" and line.startswith("rve_particles") and "=" in line:
            return int(float(line.split("=", 1)[1]))
    return None


def analyse(snap, sizes, size0, path):
    take = snap["rve"] >= 0
    rows = []
    # Check: the run's grouping and thetas are reproduced.
    if size0 is None or not np.array_equal(partition(snap["x"], take, size0), snap["rve"]):
        sys.exit(f"rve-resolution: {path}: the tree split at rve_particles = {size0} does not give the "
                 "file's /analysis/rve back (another grouping rule than analysis/GranularStress.cpp's)")
    mine = rve_thetas(snap["moment"], snap["volume"], snap["rve"])
    err = np.nanmax(np.abs(mine - snap["own"])) if len(mine) else 0.0
    if not err < 1e-6:
        sys.exit(f"rve-resolution: the file's RVEs give theta differing by {err:g} deg from its /analysis/rves "
                 "(stress or volume not as this script reads them)")
    for size in sizes:
        g = partition(snap["x"], take, size)
        th = rve_thetas(snap["moment"], snap["volume"], g)
        counts = np.bincount(g[g >= 0])
        rows.append(dict(rve_particles=size, rves=len(th), particles_per_rve=float(np.median(counts)),
                         theta_max_deg=float(np.nanmax(th)), theta_median_deg=float(np.nanmedian(th))))
    return rows, err


def theory(rubble, phi):
    out = subprocess.run([rubble, "theory", "--phi-min", f"{phi:.4f}", "--phi-max", f"{phi:.4f}"],
                         capture_output=True, text=True, check=True).stdout.split("\n")
    vals = [line.split() for line in out if line.strip() and not line.lstrip().startswith("phi")]
    _, upper, lower = map(float, vals[0][:3])
    return lower, upper


def find_rubble():
    here = os.path.dirname(os.path.abspath(__file__))
    for c in (os.path.join(here, "rubble"), os.path.join(here, "..", "build", "bin", "rubble")):
        if os.access(c, os.X_OK):
            return c
    found = shutil.which("rubble")
    if not found:
        sys.exit("rve-resolution: no rubble binary for `rubble theory` (give --rubble PATH)")
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("snapshots", nargs="*")
    ap.add_argument("--study")
    ap.add_argument("--case")
    ap.add_argument("--rve-particles", default="300,150,75,38",
                    help="RVE sizes (target particles per RVE; default 300,150,75,38)")
    ap.add_argument("--rubble", default=None,
                    help="rubble binary for `rubble theory` (default: the rubble beside this script when installed, "
                         "else build/bin/rubble, else rubble on PATH)")
    ap.add_argument("--csv", help="write the rows to this CSV")
    a = ap.parse_args()
    sizes = [int(s) for s in a.rve_particles.split(",") if s]
    if any(s < 1 for s in sizes):
        sys.exit(f"rve-resolution: --rve-particles {a.rve_particles}: sizes must be integers >= 1")
    kappa3 = None
    snaps = list(a.snapshots)
    if a.study:
        if not a.case:
            sys.exit("rve-resolution: --study needs --case NAME")
        holds = os.path.join(a.study, "holds.csv")
        table = os.path.join(a.study, "table.csv")
        for p in (holds, table):
            if not os.path.exists(p):
                sys.exit(f"rve-resolution: {p} not found (run `rubble study ... --tabulate` first)")
        stable = [float(r["period_h"]) for r in csv.DictReader(open(holds))
                  if r["case"] == a.case and r["verdict"] == "stable"]
        if not stable:
            sys.exit(f"rve-resolution: {holds} has no stable hold of case '{a.case}'")
        mark = min(stable)
        hold = os.path.join(a.study, a.case, f"hold_T{mark:.4f}h")
        snaps += sorted(glob.glob(os.path.join(hold, "snap_*.h5")))
        if not snaps:
            sys.exit(f"rve-resolution: no snapshots in {hold}")
        for r in csv.DictReader(open(table)):
            if r["case"] == a.case and r["kappa_3"]:
                kappa3 = float(r["kappa_3"])
        print(f"# {a.case}: the hold at T_c3 = {mark:.2f} h ({hold}), kappa_3 = {kappa3}")
    if not snaps:
        ap.error("give snapshot files or --study DIR --case NAME")
    best = {}
    table_rows = []
    for path in snaps:
        snap = read_snapshot(path)
        size0 = run_rve_particles(path)
        rows, err = analyse(snap, sizes, size0, path)
        print(f"{path}: t = {snap['time']:.1f} s, {int((snap['rve'] >= 0).sum())} particles in "
              f"{snap['rve'].max() + 1} RVEs (rve_particles = {size0}: its grouping reproduced, its thetas to {err:.1e} deg)")
        print(f"  {'rve_particles':>13} {'RVEs':>5} {'median N':>8} {'theta_max':>9} {'theta_median':>12}")
        for r in rows:
            print(f"  {r['rve_particles']:>13} {r['rves']:>5} {r['particles_per_rve']:>8.0f} "
                  f"{r['theta_max_deg']:>9.2f} {r['theta_median_deg']:>12.2f}")
            table_rows.append(dict(snapshot=os.path.basename(path), time_s=snap["time"], **r))
            b = best.setdefault(r["rve_particles"], r)
            if r["theta_max_deg"] > b["theta_max_deg"]:
                best[r["rve_particles"]] = r
    if kappa3 is not None:
        rubble = a.rubble or find_rubble()
        print(f"# max over the hold's snapshots; kappa_3 = {kappa3:.3f} against the limits at that phi")
        print(f"  {'rve_particles':>13} {'RVEs':>5} {'phi':>6} {'lower':>6} {'upper':>6}  kappa_3 is")
        for size in sizes:
            r = best[size]
            lo, up = theory(rubble, r["theta_max_deg"])
            where = "below" if kappa3 < lo else ("above" if kappa3 > up else "between")
            print(f"  {size:>13} {r['rves']:>5} {r['theta_max_deg']:>6.2f} {lo:>6.3f} {up:>6.3f}  {where}")
    if a.csv:
        with open(a.csv + ".tmp", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(table_rows[0].keys()))
            w.writeheader()
            w.writerows(table_rows)
        os.replace(a.csv + ".tmp", a.csv)


if __name__ == "__main__":
    main()
