#!/usr/bin/env python3
"""scripts/plot-ladder.py: its 1/(R/r) fit recovers a known law, and a run on a small table writes the
plot and the table with that fit (skipped, exit 77, without matplotlib)."""
import csv
import importlib.util
import math
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
script = os.path.join(here, "..", "scripts", "plot-ladder.py")
if importlib.util.find_spec("matplotlib") is None:
    print("no matplotlib: skipped")
    sys.exit(77)
spec = importlib.util.spec_from_file_location("plot_ladder", script)
ladder = importlib.util.module_from_spec(spec)
spec.loader.exec_module(ladder)

# kappa = 0.93 + 0.4/(R/r) exactly: the fit gives q_inf, A back and no residual.
xs = [13.0, 18.0, 23.0, 30.0]
q_inf, a, res, n = ladder.fit_inverse(xs, [0.93 + 0.4 / x for x in xs])
assert abs(q_inf - 0.93) < 1e-12 and abs(a - 0.4) < 1e-12 and res < 1e-12 and n == 4, (q_inf, a, res, n)
# A point off the law shows as a residual; fewer than two points give no fit.
_, _, res, _ = ladder.fit_inverse(xs, [0.93 + 0.4 / x + (0.01 if x == 18.0 else 0.0) for x in xs])
assert res > 0.004, res
assert ladder.fit_inverse([13.0], [0.95]) is None
assert ladder.fit_inverse([13.0, float("nan")], [0.95, 0.94]) is None

out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/test_plot_ladder"
os.makedirs(out, exist_ok=True)
table = os.path.join(out, "table.csv")
cols = ["case", "configuration", "n_particles", "eta_b_initial", "t_c1_h", "t_c2_h", "t_c3_h", "phi_deg",
        "kappa_1", "kappa_2", "kappa_3", "failure_mode"]
with open(table, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(cols)
    for i, n_spheres in enumerate([2000, 5000, 10000]):
        per_radius = (n_spheres / 0.74) ** (1.0 / 3.0)
        k = 0.93 + 0.4 / per_radius
        w.writerow(["HCP-%d" % i, "HCP", n_spheres, 0.74, "", "", "", 50 + i, k, k, k, "interior dilation"])
    w.writerow(["HCP-20k", "HCP", "", "", "", "", "", "", "", "", "", ""])  # not run: left out
subprocess.run([sys.executable, script, table, "-o", out], check=True)
assert os.path.getsize(os.path.join(out, "ladder.png")) > 10000
md = open(os.path.join(out, "ladder.md")).read()
row = [line for line in md.splitlines() if line.startswith("| HCP | kappa_3 |")]
assert row, md
cells = [c.strip() for c in row[0].strip("|").split("|")]
assert cells[2] == "3" and cells[3] == "0.9300" and cells[4] == "0.4000" and cells[5] == "0.0000", cells
lo, hi = (0.93 + 0.4 / ((n / 0.7) ** (1.0 / 3.0)) for n in (1e5, 4e4))
assert cells[6] == "%.4f – %.4f" % (lo, hi), (cells[6], lo, hi)
assert "| HCP | phi_deg |" not in md, md
assert "HCP-20k" not in md

# Another reading of T_c3: kappa_3 scales as 1/T, phi is left out of that row, the head names it.
rows = list(csv.DictReader(open(table)))
for r in rows[:3]:
    r["t_c3_h"] = "2.40"
with open(table, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=cols)
    w.writeheader()
    w.writerows(rows)
subprocess.run([sys.executable, script, table, "-o", out, "--name", "held", "--tc3", "HCP-1=2.50:hold x 2"],
               check=True)
md = open(os.path.join(out, "held.md")).read()
assert os.path.getsize(os.path.join(out, "held.png")) > 10000
row = [line for line in md.splitlines() if line.startswith("| HCP-1 |")]
cells = [c.strip() for c in row[0].strip("|").split("|")]
k1 = 0.93 + 0.4 / ((5000 / 0.74) ** (1.0 / 3.0))
assert cells[7] == "2.5000" and abs(float(cells[11]) - k1 * 2.40 / 2.50) < 1e-6 and cells[8] == "–", cells
assert "HCP-1: T_c3 2.5000 h (search: 2.4000 h)" in md and "hold x 2" in md, md
bad = subprocess.run([sys.executable, script, table, "-o", out, "--tc3", "HCP-9=2.5"], capture_output=True, text=True)
assert bad.returncode != 0 and "HCP-9" in bad.stderr and "HCP-0" in bad.stderr, bad.stderr
print("plot-ladder: fit and files as expected")
