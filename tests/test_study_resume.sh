#!/usr/bin/env bash
# The tiny end-to-end study (configs/studies/tiny.toml): it must yield a complete Table-3 row, and a
# study killed hard (SIGKILL of the orchestrator and its jobs) twice - during the spin-up and during
# the T_c3 holds - and rerun must finish with the same table as an uninterrupted one.
#   test_study_resume.sh RUBBLE SOURCE_DIR SCRATCH_DIR
set -euo pipefail
rubble=$1 src=$2 scratch=$3
rm -rf "$scratch"; mkdir -p "$scratch"; cd "$scratch"
study="$src/configs/studies/tiny.toml"

# 1. Uninterrupted.
"$rubble" study "$study" -j 2 > whole.log
cp output/studies/tiny/table.csv whole-table.csv
cp output/studies/tiny/holds.csv whole-holds.csv
cat whole.log
# A complete row: N, eta_B, phi, T_c1, T_c2 and a found T_c3.
/usr/bin/python3 - whole-table.csv <<'PY'
import csv, sys
row = next(csv.DictReader(open(sys.argv[1])))
need = ["n_particles", "eta_b_initial", "phi_deg", "t_c1_h", "t_c2_h", "t_c3_h", "kappa_3", "failure_mode"]
missing = [k for k in need if not row[k]]
if missing or row["t_c3_status"] != "found":
    sys.exit("FAIL: incomplete row (missing %s, T_c3 %s): %s" % (missing, row["t_c3_status"], row))
PY
# The RVE-size check regroups the T_c3 hold's snapshots with rubble's own tree: at the run's size it
# must give the file's RVEs and thetas back (the script exits non-zero otherwise).
"$src/scripts/rve-resolution.py" --study output/studies/tiny --case HCP --rubble "$rubble" --rve-particles 300,38 \
  > rve.log || { cat rve.log; echo "FAIL: scripts/rve-resolution.py"; exit 1; }
cat rve.log
grep -q "grouping reproduced" rve.log || { echo "FAIL: rve-resolution did not check the grouping"; exit 1; }

# 1b. Convergence checks of T_c3: the finished study resumed with [study] convergence reruns the two
# decisive holds (stable at T_c3, creeping a step shorter) with dt / 2, the analysis interval / 2 and
# the hold x 1.5, each from its branch checkpoint, and reports them beside an unchanged T_c3.
"$rubble" study "$study" -j 2 --set 'study.convergence=["dt2","an2","long"]' > checks.log
cat checks.log
/usr/bin/python3 - whole-table.csv output/studies/tiny <<'PY'
import csv, os, sys, tomllib
before = next(csv.DictReader(open(sys.argv[1])))
study = sys.argv[2]
row = next(csv.DictReader(open(os.path.join(study, "table.csv"))))
for k in ("t_c3_h", "t_c3_status", "kappa_3", "holds"):
    if row[k] != before[k]:
        sys.exit("FAIL: the checks changed %s: %s -> %s" % (k, before[k], row[k]))
checks = list(csv.DictReader(open(os.path.join(study, "checks.csv"))))
holds = {float(h["period_h"]): h["verdict"] for h in csv.DictReader(open(os.path.join(study, "holds.csv")))}
t3 = float(row["t_c3_h"])
marks = sorted({float(c["period_h"]) for c in checks})
below = max(p for p in holds if p < t3)
if marks != [below, t3] or len(checks) != 6:
    sys.exit("FAIL: expected dt2, an2, long at %.4f and %.4f h, got %s" % (below, t3, [(c["check"], c["period_h"]) for c in checks]))
for c in checks:
    p = float(c["period_h"])
    if c["search_verdict"] != holds[p] or c["check_verdict"] not in ("stable", "creeping"):
        sys.exit("FAIL: check row %s" % c)
    if (c["agrees"] == "yes") != (c["check_verdict"] == c["search_verdict"]):
        sys.exit("FAIL: agrees column %s" % c)
    # Each check's job differs from the search's hold in its one key (and the output folder).
    flat = lambda t: {s + "." + k: v for s, kv in t.items() if isinstance(kv, dict) for k, v in kv.items()}
    hold = flat(tomllib.load(open(os.path.join(study, "HCP", "hold_T%.4fh" % p, "job.toml"), "rb")))
    job = flat(tomllib.load(open(os.path.join(study, "HCP", "check_%s_T%.4fh" % (c["check"], p), "job.toml"), "rb")))
    diff = sorted(k for k in set(hold) | set(job) if hold.get(k) != job.get(k) and k != "output.dir")
    keys = {"dt2": ["run.dt_s"], "an2": ["analysis.interval_s", "output.diagnostics_interval_s"],
            "long": ["run.t_end_s"]}[c["check"]]
    if diff != keys:
        sys.exit("FAIL: %s differs from the hold in %s (expected %s)" % (c["check"], diff, keys))
    key = keys[0]
    if c["check"] == "an2":
        if job[key] * 2 != hold[key]:
            sys.exit("FAIL: an2 interval %s vs %s" % (job[key], hold[key]))
        # Twice the analysed rows of the search's hold (the analysis runs at the diagnostics rows).
        import h5py, math
        rows = lambda d: sum(1 for v in h5py.File(os.path.join(study, "HCP", d, "diagnostics.h5"), "r")["diagnostics/eta_b"][:] if math.isfinite(v))
        n_hold, n_check = rows("hold_T%.4fh" % p), rows("check_an2_T%.4fh" % p)
        if not 1.8 * n_hold <= n_check <= 2.2 * n_hold:
            sys.exit("FAIL: an2 analysed %d rows against the hold's %d" % (n_check, n_hold))
    if c["check"] == "long":
        start = hold["spin.hold_from_s"]
        if abs((job[key] - start) - 1.5 * (hold[key] - start)) > 1e-6:
            sys.exit("FAIL: long hold ends at %s (hold %s..%s)" % (job[key], start, hold[key]))
if not row["tc3_checks"] or row["tc3_checks"].startswith("running"):
    sys.exit("FAIL: tc3_checks column '%s'" % row["tc3_checks"])
print("checks: %s" % row["tc3_checks"])
PY
rm -rf output

# 2. Killed during the spin-up (after its first checkpoint), then during the holds, then finished.
kill_when() { # kill_when GLOB: start the study in its own process group, SIGKILL the group once GLOB exists
  setsid "$rubble" study "$study" -j 2 >> killed.log 2>&1 &
  local pid=$! n=0
  until compgen -G "$1" > /dev/null; do
    sleep 0.05; n=$((n + 1))
    kill -0 $pid 2>/dev/null || { echo "FAIL: the study ended before $1 appeared"; exit 1; }
    [ $n -lt 2400 ] || { echo "FAIL: $1 never appeared"; exit 1; }
  done
  kill -KILL -- -$pid; wait $pid || true
  echo "killed the study once $1 existed"
}
kill_when "output/studies/tiny/HCP/spinup/checkpoint_*.h5"
[ ! -e output/studies/tiny/HCP/spinup/job.done ] || { echo "FAIL: the spin-up finished before the kill"; exit 1; }
grep -q "resuming from" output/studies/tiny/HCP/spinup/log.txt && echo "(the spin-up was killed after a checkpoint)" || true
kill_when "output/studies/tiny/HCP/hold_*/log.txt"
"$rubble" study "$study" -j 2 > resumed.log
cat resumed.log
grep -q "start HCP/spinup" resumed.log && { echo "FAIL: the finished spin-up was run again"; exit 1; }
diff whole-table.csv output/studies/tiny/table.csv
diff whole-holds.csv output/studies/tiny/holds.csv
echo "PASS: same table after two kills"
