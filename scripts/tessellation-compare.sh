#!/usr/bin/env bash
# eta_B of a spin-up's branch checkpoints with plain and with radical Voronoi cells (docs/physics.md,
# "Packing of a mixture"): each branch checkpoint (the first one and every mark <= MAX_MARK_H) is
# restarted for 2 s of simulated time with the analysis at every row, once per tessellation.
#
#   scripts/tessellation-compare.sh SPINUP_DIR OUT.csv MAX_MARK_H
#   e.g. scripts/tessellation-compare.sh output/studies/table3-ppc/PPC/spinup ppc.csv 2.6
#
# RUBBLE (the binary, default build/bin/rubble). Writes mark_h,time_s,kind,eta_b,internal.
set -euo pipefail
[ $# -eq 3 ] || { sed -n 2,9p "$0"; exit 2; }
B=$1; OUT=$2; MAXMARK=$3
root=$(cd "$(dirname "$0")/.." && pwd)
rubble=${RUBBLE:-$root/build/bin/rubble}
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "mark_h,time_s,kind,eta_b,internal" > $OUT
first=1
tail -n +2 $B/branches.csv | while IFS=, read m t step p f; do
  f=$(echo $f | tr -d ' '); m=$(echo $m | tr -d ' ')
  if [ $first = 0 ] && $py -c "import sys; sys.exit(0 if $m > $MAXMARK else 1)"; then continue; fi
  first=0
  for k in plain radical; do
    d=$tmp/run
    rm -rf "$d"
    "$rubble" run "$B/job.toml" --restart "$B/$f" --set output.dir="$d" --set run.t_end_s="$($py -c "print($t + 2)")" \
      --set analysis.interval_s=0 --set analysis.tessellation=$k --set spin.branch_period_max_h=0 --quiet \
      --kokkos-threads=1 > "$tmp/log" 2>&1 || { cat "$tmp/log" >&2; exit 1; }
    $py -c "
import h5py; g=h5py.File('$d/diagnostics.h5')['diagnostics']; print('$m,$t,$k,%.6f,%d'%(g['eta_b'][-1],g['internal_particles'][-1]))" >> $OUT
  done
done
