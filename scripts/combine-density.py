#!/usr/bin/env python3
"""Puts the density studies of several configurations (Table 4 / Fig. 19) into one folder, so that
scripts/plot-study.py draws them in one figure and one kappa table covers them all.

Each input folder holds a study's fig19.csv (configuration, case, bulk_density_kg_m3,
omega_c1..3_rad_s), as `rubble study --tabulate` writes it. Its kappa.csv is taken as it is where
the folder has one; otherwise the configuration's kappa_i are fitted here with the study's own
formula (Eq. 22, least squares through the origin: analysis/CriticalLimits.cpp, fitKappa); a
kappa.csv that is given must agree with that fit of its own fig19.csv (checked, to 1e-6).

    scripts/combine-density.py docs/results/table4-density-small/{.,RCP,RCPC,PP1,PP2} \\
        -o docs/results/table4-density-small/all
    scripts/plot-study.py docs/results/table4-density-small/all
"""
import argparse
import csv
import math
import os
import sys

G = 6.674e-11  # m^3 kg^-1 s^-2 (SPEC; core/Units.hpp)
COLUMNS = ["configuration", "densities", "kappa_1", "kappa_1_stderr", "rho_c1_kg_m3", "kappa_2",
           "kappa_2_stderr", "rho_c2_kg_m3", "kappa_3", "kappa_3_stderr", "rho_c3_kg_m3", "fit_period_h"]


def rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def fit(rho, omega, period_h):
    """kappa, its standard error and the critical density at period_h (fitKappa's formula)."""
    xs = [math.sqrt(4 * math.pi * G * r / 3) for r in rho]
    sxx = sum(x * x for x in xs)
    kappa = sum(x * w for x, w in zip(xs, omega)) / sxx
    rss = sum((w - kappa * x) ** 2 for x, w in zip(xs, omega))
    err = math.sqrt(rss / (len(rho) - 1) / sxx) if len(rho) > 1 else 0.0
    w = 2 * math.pi / (period_h * 3600)
    return kappa, err, 3 * w * w / (4 * math.pi * G * kappa * kappa)


def fitted(configuration, points, period_h):
    row = {"configuration": configuration, "densities": str(len(points)), "fit_period_h": str(period_h)}
    rho = [float(p["bulk_density_kg_m3"]) for p in points]
    for i in (1, 2, 3):
        omega = [float(p["omega_c%d_rad_s" % i]) for p in points]
        k, e, rc = fit(rho, omega, period_h)
        row.update({"kappa_%d" % i: "%.8g" % k, "kappa_%d_stderr" % i: "%.4g" % e, "rho_c%d_kg_m3" % i: "%.8g" % rc})
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dirs", nargs="+", help="folders with a fig19.csv (and maybe a kappa.csv)")
    ap.add_argument("-o", "--out", required=True, help="folder for the combined fig19.csv and kappa.csv")
    ap.add_argument("--period-h", type=float, default=2.26, help="period of the critical densities (h)")
    a = ap.parse_args()

    points, fits, seen = [], [], set()
    for d in a.dirs:
        pts = rows(os.path.join(d, "fig19.csv"))
        if not pts:
            sys.exit("combine-density: %s has no fig19.csv (or it is empty)" % os.path.join(d, "fig19.csv"))
        given = {r["configuration"]: r for r in rows(os.path.join(d, "kappa.csv"))}
        for c in dict.fromkeys(p["configuration"] for p in pts):
            if c in seen:
                sys.exit("combine-density: configuration %s is in more than one folder (%s)" % (c, d))
            seen.add(c)
            mine = [p for p in pts if p["configuration"] == c]
            points += mine
            ours = fitted(c, mine, a.period_h)
            if c in given:
                for i in (1, 2, 3):  # the same formula as the study's: the same kappa
                    k_given, k_ours = float(given[c]["kappa_%d" % i]), float(ours["kappa_%d" % i])
                    if abs(k_given - k_ours) > 1e-6:
                        sys.exit("combine-density: %s kappa_%d: %s/kappa.csv has %.8f, the fit here %.8f"
                                 % (c, i, d, k_given, k_ours))
                fits.append({k: given[c].get(k, "") for k in COLUMNS})
            else:
                fits.append(ours)
            print("%-5s %d densities from %s; kappa_3 = %s (%s)" % (c, len(mine), d, fits[-1]["kappa_3"],
                                                                   "its kappa.csv" if c in given else "fitted here"))
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "fig19.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(points[0].keys()))
        w.writeheader()
        w.writerows(points)
    with open(os.path.join(a.out, "kappa.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(fits)
    print("combine-density: %s/fig19.csv, kappa.csv (%d configurations)" % (a.out, len(fits)))


if __name__ == "__main__":
    main()
