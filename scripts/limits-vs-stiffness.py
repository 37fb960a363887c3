#!/usr/bin/env python3
"""T_c1, T_c2 and T_c3 against contact stiffness (issue 13, docs/spinup.md "Convergence").

Reads the table.csv (or table.md) of one or more study folders and takes the cases named CONF (k_N x 1) and
CONF-kN<f> (k_N x f), e.g. RCP, RCP-kN2, RCP-kN4, RCP-kN8. Plots each limit against 1/f (so rigid
grains are at 0: a limit that converges as 1/k_N is a straight line there) and prints the table
with the change per doubling of k_N.

    scripts/limits-vs-stiffness.py output/studies/convergence-small/table.csv [more.csv ...] \
        --png docs/results/convergence-small/limits-vs-stiffness.png --csv limits-vs-stiffness.csv
"""
import argparse
import csv
import re

import os as _os  # noqa: E402
import sys as _sys  # noqa: E402

_sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
import rubble_python  # noqa: E402
rubble_python.require("matplotlib")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def value(row, key):
    try:
        return float(row[key])
    except (KeyError, ValueError):
        return float("nan")


def markdown_rows(f):
    """The case rows of a study's table.md (or of what `rubble study --case ... --tabulate` prints)."""
    for line in f:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 12 and cells[0] not in ("case",) and not cells[0].startswith("---"):
            num = lambda c: re.match(r"[-+0-9.eE]*", c).group(0) or "nan"  # noqa: E731
            yield {"case": cells[0], "t_c1_h": num(cells[7]), "t_c2_h": num(cells[8]), "t_c3_h": num(cells[9]),
                   "t_c3_status": cells[9].partition(" ")[2]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tables", nargs="+")
    ap.add_argument("--png")
    ap.add_argument("--eta-png", help="also plot d(eta_B) against T for the spin-ups given with --spinup")
    ap.add_argument("--spinup", action="append", default=[], metavar="LABEL=DIR",
                    help="a spin-up folder (with diagnostics.h5) for --eta-png; repeatable")
    ap.add_argument("--t-ref", type=float, default=4000.0, help="reference time of d(eta_B), s (spin.time_start_s)")
    ap.add_argument("--csv")
    a = ap.parse_args()
    rows = {}
    for path in a.tables:
        with open(path) as f:
            for r in (markdown_rows(f) if path.endswith(".md") else csv.DictReader(f)):
                m = re.fullmatch(r"([A-Za-z0-9]+?)(?:-kN(\d+))?", r["case"])
                if m and value(r, "t_c1_h") == value(r, "t_c1_h"):
                    rows[(m.group(1), int(m.group(2) or 1))] = r
    confs = sorted({c for c, _ in rows})
    out = []
    for c in confs:
        prev = None
        for f in sorted(k for cc, k in rows if cc == c):
            r = rows[(c, f)]
            t = [value(r, k) for k in ("t_c1_h", "t_c2_h", "t_c3_h")]
            d = [x - y for x, y in zip(t, prev)] if prev else [float("nan")] * 3
            out.append([c, f] + t + d + [r.get("t_c3_status", "")])
            prev = t
    print(f"{'case':6} {'k_N x':>5} {'T_c1':>7} {'T_c2':>7} {'T_c3':>7}   change from k_N / 2: T_c1, T_c2, T_c3 (h)")
    for o in out:
        print(f"{o[0]:6} {o[1]:5d} {o[2]:7.4f} {o[3]:7.4f} {o[4]:7.4f}   {o[5]:+.4f} {o[6]:+.4f} {o[7]:+.4f}")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["configuration", "kN_factor", "t_c1_h", "t_c2_h", "t_c3_h", "d_t_c1_h", "d_t_c2_h",
                        "d_t_c3_h", "t_c3_status"])
            w.writerows(out)
    if a.png:
        fig, axes = plt.subplots(1, len(confs), figsize=(5 * len(confs), 4), squeeze=False)
        for ax, c in zip(axes[0], confs):
            sel = [o for o in out if o[0] == c]
            x = [1.0 / o[1] for o in sel]
            for i, (name, mk) in enumerate((("T_c1", "o"), ("T_c2", "s"), ("T_c3", "^"))):
                ax.plot(x, [o[2 + i] for o in sel], mk + "-", label=name)
            ax.set_xlabel("k_N(1% overlap) / k_N   (0 = rigid grains)")
            ax.set_ylabel("spin period (h)")
            ax.set_xlim(left=0)
            ax.set_title(f"{c}: limits against contact stiffness")
            ax.grid(alpha=0.3)
            ax.legend()
        fig.tight_layout()
        fig.savefig(a.png, dpi=120)
    if a.eta_png and a.spinup:
        eta_figure(a.spinup, a.t_ref, a.eta_png)


def eta_figure(spinups, t_ref, png):
    """d(eta_B) from the reference row against the prescribed period, one line per spin-up."""
    import h5py
    import numpy as np

    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for item in spinups:
        label, _, d = item.partition("=")
        with h5py.File(f"{d}/diagnostics.h5", "r") as f:
            g = f["diagnostics"]
            t, T, eta = g["time_s"][:], g["spin_period_target_h"][:], g["eta_b"][:]
        ok = np.isfinite(eta) & (t >= t_ref - 1e-6)
        k0 = np.argmax(ok)
        ax.plot(T[ok], eta[ok] - eta[k0], label=label)
    ax.axhline(-1e-3, color="k", lw=0.8, ls="--", label="T_c2 tolerance")
    ax.set_xlim(2.6, 2.28)
    ax.set_ylim(-3e-3, 2e-4)
    ax.set_xlabel("prescribed spin period T (h)")
    ax.set_ylabel("eta_B - eta_B,0")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    main()
