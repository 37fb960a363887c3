#!/usr/bin/env python3
"""The resolution ladder (issue 14 item 2; docs/studies.md, "Resolution ladder"): a study's rows
at several sphere counts of one configuration, against N and against the particles per radius
R/r ~ (N / eta_B,0)^(1/3) (R: the body's equivalent radius, r: the sphere radius; exact for a
monodisperse pile, the volume-weighted mean size otherwise).

  ladder.png  kappa_1, kappa_2, kappa_3 and phi against N (top, log) and against R/r (bottom), one
              line per configuration (rows without a value are left out of that panel); the grey
              band is the paper's 40,000-100,000 spheres
  ladder.md   the rows in order of N with R/r, the change of each quantity per rung, and per
              configuration with two or more rungs the fit of kappa_1..3 = q_inf + A/(R/r) (least squares;
              exact through two rungs) with its largest residual and its value at the paper's N
              (dashed in the R/r panels). The 1/(R/r) form is the share of a surface layer one
              sphere thick; it is a model to read the trend, not a measurement at the paper's N.

    scripts/plot-ladder.py TABLE.csv [TABLE.csv ...] [-o DIR] [--name NAME] [--tc3 CASE=HOURS[:SOURCE] ...]
    e.g. scripts/plot-ladder.py output/studies/ladder-hcp-rcp/table.csv -o docs/results/ladder-hcp-rcp

Several tables (e.g. rungs run into different --dir folders) are merged; a case named twice keeps
its last row with a T_c3.

Another reading of T_c3 (a convergence check's, a longer hold's, the surface lift-off's) replaces
the search's with --tc3 CASE=HOURS:SOURCE: kappa_3 is rescaled with it (kappa ~ 1/T at the row's
density) and phi is left out of that row, since phi is read within a step of the search's T_c3
and the table does not hold theta_max at other periods. --name writes NAME.png and NAME.md, whose
head lists every replaced value and its source.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rubble_python  # noqa: E402

rubble_python.require("matplotlib")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

QUANTITIES = [("kappa_1", r"$\kappa_1$"), ("kappa_2", r"$\kappa_2$"), ("kappa_3", r"$\kappa_3$"),
              ("phi_deg", r"$\phi$ (deg)")]


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def read_rows(paths):
    by_case = {}
    for p in paths:
        if not os.path.exists(p):
            sys.exit("plot-ladder: no file '%s' (a study's table.csv: rubble study ... --tabulate)" % p)
        with open(p) as f:
            for r in csv.DictReader(f):
                n = num(r.get("n_particles"))
                if not math.isfinite(n):
                    continue  # a case that has not run
                old = by_case.get(r["case"])
                if old is None or math.isfinite(num(r.get("kappa_3"))) or not math.isfinite(num(old.get("kappa_3"))):
                    by_case[r["case"]] = r
    rows = sorted(by_case.values(), key=lambda r: (r["configuration"], num(r["n_particles"])))
    for r in rows:
        eta = num(r.get("eta_b_initial"))
        r["per_radius"] = (num(r["n_particles"]) / eta) ** (1.0 / 3.0) if eta > 0 else math.nan
    return rows


# phi is a maximum over the RVEs, which grows with their number: no 1/(R/r) law to fit.
FITTED = ("kappa_1", "kappa_2", "kappa_3")

# The paper's models: 40,000-100,000 spheres, R/r = (N / eta)^(1/3) at eta ~ 0.7.
PAPER_N = (4e4, 1e5)
PAPER_R_OVER_r = tuple((n / 0.7) ** (1.0 / 3.0) for n in PAPER_N)


def apply_tc3(rows, overrides):
    """Replace T_c3 of the named cases (CASE=HOURS[:SOURCE]); returns the notes for the table's head."""
    by_case = {r["case"]: r for r in rows}
    notes = []
    for o in overrides:
        case, eq, rest = o.partition("=")
        hours, _, source = rest.partition(":")
        t_new = num(hours)
        if not eq or case not in by_case or not (t_new > 0):
            sys.exit("plot-ladder: --tc3 '%s': expected CASE=HOURS[:SOURCE] with CASE one of %s and HOURS > 0"
                     % (o, ", ".join(sorted(by_case)) or "(no rows)"))
        r = by_case[case]
        t_old, k_old = num(r.get("t_c3_h")), num(r.get("kappa_3"))
        if not (t_old > 0 and math.isfinite(k_old)):
            sys.exit("plot-ladder: --tc3 '%s': case %s has no T_c3 and kappa_3 to rescale" % (o, case))
        r["t_c3_h"] = "%.4f" % t_new
        r["kappa_3"] = "%.6f" % (k_old * t_old / t_new)
        r["phi_deg"] = ""
        notes.append("%s: T_c3 %.4f h (search: %.4f h), kappa_3 %s (search: %.6f)%s"
                     % (case, t_new, t_old, r["kappa_3"], k_old, "; " + source if source else ""))
    return notes


def fit_inverse(xs, ys):
    """Least-squares q_inf, A of y = q_inf + A/x and the largest |residual|; None below two points."""
    pts = [(1.0 / x, y) for x, y in zip(xs, ys) if math.isfinite(x) and math.isfinite(y) and x > 0]
    n = len(pts)
    if n < 2:
        return None
    mu = sum(u for u, _ in pts) / n
    mv = sum(v for _, v in pts) / n
    suu = sum((u - mu) ** 2 for u, _ in pts)
    if suu <= 0:
        return None
    a = sum((u - mu) * (v - mv) for u, v in pts) / suu
    q_inf = mv - a * mu
    return q_inf, a, max(abs(q_inf + a * u - v) for u, v in pts), n


def fits(rows):
    """{(configuration, quantity): (q_inf, A, largest residual, rungs)} against R/r."""
    out = {}
    for c in sorted({r["configuration"] for r in rows}):
        mine = [r for r in rows if r["configuration"] == c]
        for key in FITTED:
            f = fit_inverse([r["per_radius"] for r in mine], [num(r.get(key)) for r in mine])
            if f:
                out[(c, key)] = f
    return out


def plot(rows, out, name="ladder"):
    configs = sorted({r["configuration"] for r in rows})
    fitted = fits(rows)
    fig, axes = plt.subplots(2, len(QUANTITIES), figsize=(4 * len(QUANTITIES), 7), squeeze=False)
    for col, (key, label) in enumerate(QUANTITIES):
        for row, (xkey, xlabel) in enumerate([("n_particles", "N (spheres)"), ("per_radius", r"$R/r$")]):
            ax = axes[row][col]
            for c in configs:
                pts = [(num(r[xkey]), num(r[key])) for r in rows if r["configuration"] == c]
                pts = [(x, y) for x, y in pts if math.isfinite(x) and math.isfinite(y)]
                if pts:
                    line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=c)
                    f = fitted.get((c, key))
                    if xkey == "per_radius" and f:
                        xs = [min(p[0] for p in pts) + i * (PAPER_R_OVER_r[1] - min(p[0] for p in pts)) / 50
                              for i in range(51)]
                        ax.plot(xs, [f[0] + f[1] / x for x in xs], "--", color=line.get_color(), lw=1,
                                label="%s: q + A/(R/r)" % c if col == 0 else None)
            lo, hi = PAPER_N if xkey == "n_particles" else PAPER_R_OVER_r
            ax.axvspan(lo, hi, color="0.85", label="paper's N" if col == 0 and row == 0 else None)
            if xkey == "n_particles":
                ax.set_xscale("log")
                ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
                ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_xlabel(xlabel)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3, which="both")
            if col == 0:
                ax.legend(fontsize=8)
    fig.suptitle("resolution ladder%s: limits against the number of spheres and the spheres per radius"
                 % ("" if name == "ladder" else " (%s)" % name))
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def table(rows, notes=()):
    cols = ["case", "configuration", "n_particles", "per_radius", "eta_b_initial", "t_c1_h", "t_c2_h", "t_c3_h",
            "phi_deg", "kappa_1", "kappa_2", "kappa_3", "failure_mode"]
    head = ["case", "config", "N", "R/r", "η_B,0", "T_c1 (h)", "T_c2 (h)", "T_c3 (h)", "φ (°)", "κ_1", "κ_2",
            "κ_3", "failure mode"]

    def cell(r, c):
        v = r.get(c, "")
        if c == "per_radius":
            return "%.1f" % v if math.isfinite(v) else ""
        return v if v not in (None, "") else "–"

    lines = []
    if notes:
        lines += ["T_c3 of these rows is not the search's (kappa_3 rescaled, phi left out):", ""]
        lines += ["- " + n for n in notes] + [""]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(cell(r, c) for c in cols) + " |" for r in rows]
    lines += ["", "Change per rung (the next larger N of the same configuration minus this one):", ""]
    lines += ["| from → to | Δκ_1 | Δκ_2 | Δκ_3 | Δφ (°) |", "|---|---|---|---|---|"]
    for a, b in zip(rows, rows[1:]):
        if a["configuration"] != b["configuration"]:
            continue
        d = []
        for key, _ in QUANTITIES:
            x, y = num(a.get(key)), num(b.get(key))
            d.append("%+.4f" % (y - x) if math.isfinite(x) and math.isfinite(y) else "–")
        lines.append("| %s → %s | %s |" % (a["case"], b["case"], " | ".join(d)))
    fitted = fits(rows)
    if fitted:
        lo, hi = PAPER_R_OVER_r
        lines += ["", "Fit q = q_inf + A/(R/r) per configuration (least squares; exact through two rungs, so its "
                  "residual says nothing there); 'paper' is the fit at R/r %.1f-%.1f (%d-%d spheres at "
                  "eta 0.7), a model, not a measurement:" % (lo, hi, PAPER_N[0], PAPER_N[1]), ""]
        lines += ["| config | quantity | rungs | q_inf | A | largest residual | at the paper's N |",
                  "|---|---|---|---|---|---|---|"]
        for (c, key), (q_inf, a, res, n) in sorted(fitted.items()):
            lines.append("| %s | %s | %d | %.4f | %.4f | %.4f | %.4f – %.4f |"
                         % (c, key, n, q_inf, a, res, min(q_inf + a / hi, q_inf + a / lo),
                            max(q_inf + a / hi, q_inf + a / lo)))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tables", nargs="+", help="table.csv of ladder studies")
    ap.add_argument("-o", "--out", default=".", help="folder for NAME.png and NAME.md (default: here)")
    ap.add_argument("--name", default="ladder", help="base name of the outputs (default: ladder)")
    ap.add_argument("--tc3", action="append", default=[], metavar="CASE=HOURS[:SOURCE]",
                    help="another reading of a case's T_c3 (repeatable; see above)")
    a = ap.parse_args()
    rows = read_rows(a.tables)
    if not rows:
        sys.exit("plot-ladder: no case with a spin-up in %s" % ", ".join(a.tables))
    notes = apply_tc3(rows, a.tc3)
    os.makedirs(a.out, exist_ok=True)
    png, md = (os.path.join(a.out, a.name + ext) for ext in (".png", ".md"))
    plot(rows, png, a.name)
    with open(md, "w") as f:
        f.write(table(rows, notes))
    print("plot-ladder: %d row(s): %s, %s" % (len(rows), png, md))


if __name__ == "__main__":
    main()
