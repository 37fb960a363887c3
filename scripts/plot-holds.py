#!/usr/bin/env python3
"""The holds of a case side by side (the paper's Fig. 22 view): how eta_B, the coordination number
and the farthest sphere's distance move while the body is held at each mark, and when the surface
first lifts off.

    scripts/plot-holds.py STUDY_DIR --case HCP-10k [--folders 'hold_*' 'probe_*'] [-o holds.png]

Each folder of the case whose name matches one of --folders (default: the search's `hold_*`) and
holds a diagnostics.h5 is one line, coloured by its period; time is counted from the start of the
hold (the branch), and each quantity from its value there. The printed table (also written next to
the PNG as CSV) gives per hold: its length, eta_B's change over it, and the **lift-off onset** — the
first row at which the farthest sphere from the centre of mass lies more than --lift (default 5%)
beyond where it was at the start: a sphere leaving the surface, which the creep test sees only
through eta_B and the coordination number. A creep verdict on a hold whose onset is late is a
delay, not a rate: a longer hold can find it at a mark a shorter one calls stable.
"""
import argparse
import csv
import fnmatch
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rubble_python  # noqa: E402

rubble_python.require("numpy", "h5py", "matplotlib")

import h5py  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_hold(folder):
    with h5py.File(os.path.join(folder, "diagnostics.h5"), "r") as f:
        g = f["diagnostics"]
        cols = {k: g[k][:] for k in ("time_s", "eta_b", "coordination_number", "max_distance_m",
                                     "spin_period_target_h")}
    return cols


def onset(t, r, lift):
    """Time from the start of the first row where r exceeds its first value by the fraction lift
    (the rule of liftOffTime, analysis/CriticalLimits.hpp, which gives holds.csv's lift_off_s)."""
    above = np.nonzero(r > r[0] * (1.0 + lift))[0]
    return float(t[above[0]] - t[0]) if len(above) else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study", help="the study's --dir")
    ap.add_argument("--case", required=True)
    ap.add_argument("--folders", nargs="+", default=["hold_*"],
                    help="name patterns of the case's hold folders to draw (e.g. 'hold_*' 'probe_*' 'check_long_*')")
    ap.add_argument("--lift", type=float, default=0.05, help="lift-off: the farthest sphere this fraction farther out")
    ap.add_argument("-o", "--output", help="PNG (default: <study>/<case>/holds.png); the CSV beside it")
    a = ap.parse_args()
    case_dir = os.path.join(a.study, a.case)
    if not os.path.isdir(case_dir):
        sys.exit(f"plot-holds: no folder {case_dir} (is --case one of the study's cases?)")
    folders = sorted(d for d in os.listdir(case_dir)
                     if any(fnmatch.fnmatch(d, p) for p in a.folders)
                     and os.path.exists(os.path.join(case_dir, d, "diagnostics.h5")))
    if not folders:
        sys.exit(f"plot-holds: no folder in {case_dir} matches {' '.join(a.folders)} and holds a diagnostics.h5")
    holds = []
    for d in folders:
        try:
            c = read_hold(os.path.join(case_dir, d))
        except (OSError, KeyError) as e:
            print(f"plot-holds: skipping {d}: {e}", file=sys.stderr)
            continue
        if len(c["time_s"]) < 2:
            continue
        holds.append((d, c))
    periods = [c["spin_period_target_h"][-1] for _, c in holds]
    lo, hi = min(periods), max(periods)
    cmap = plt.get_cmap("viridis")
    fig, ax = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    rows = []
    for (d, c), T in zip(holds, periods):
        t = (c["time_s"] - c["time_s"][0]) / 1000.0
        colour = cmap(0.0 if hi == lo else (T - lo) / (hi - lo))
        label = f"{T:.2f} h ({d})"
        ax[0].plot(t, c["eta_b"] - c["eta_b"][0], color=colour, label=label, lw=1)
        ax[1].plot(t, c["coordination_number"] - c["coordination_number"][0], color=colour, lw=1)
        ax[2].plot(t, c["max_distance_m"] / c["max_distance_m"][0], color=colour, lw=1)
        on = onset(c["time_s"], c["max_distance_m"], a.lift)
        rows.append({"folder": d, "period_h": f"{T:.4f}", "hold_s": f"{c['time_s'][-1] - c['time_s'][0]:.0f}",
                     "eta_b_change": f"{c['eta_b'][-1] - c['eta_b'][0]:.3g}",
                     "coordination_change": f"{c['coordination_number'][-1] - c['coordination_number'][0]:.3g}",
                     "lift_off_onset_s": "" if on is None else f"{on:.0f}"})
    ax[0].set_ylabel("η_B − η_B(branch)")
    ax[1].set_ylabel("coordination − start")
    ax[2].set_ylabel(f"farthest sphere / start\n(lift-off: > {1 + a.lift:g})")
    ax[2].axhline(1 + a.lift, color="grey", ls=":", lw=0.8)
    ax[2].set_xlabel("time since the branch (1000 s)")
    ax[0].axhline(-2e-4, color="grey", ls=":", lw=0.8)
    ax[0].legend(fontsize=7, ncol=2)
    ax[0].set_title(f"{a.case}: the holds ({a.study})")
    fig.tight_layout()
    png = a.output or os.path.join(case_dir, "holds.png")
    fig.savefig(png, dpi=110)
    out_csv = os.path.splitext(png)[0] + ".csv"
    with open(out_csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print(f"{'folder':28s} {'T (h)':>7s} {'hold (s)':>9s} {'d eta_B':>9s} {'d CN':>8s} {'lift-off at (s)':>16s}")
    for r in rows:
        print(f"{r['folder']:28s} {r['period_h']:>7s} {r['hold_s']:>9s} {r['eta_b_change']:>9s} "
              f"{r['coordination_change']:>8s} {r['lift_off_onset_s'] or 'none':>16s}")
    print(f"wrote {png} and {out_csv}")


if __name__ == "__main__":
    main()
