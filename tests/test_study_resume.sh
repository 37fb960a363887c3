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
