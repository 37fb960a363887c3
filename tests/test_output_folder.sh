#!/bin/bash
# Issue 15, leftovers: what a rerun does with an output folder.
#  1. a run killed before its first checkpoint (snapshots, no checkpoint) is not overwritten by a
#     plain rerun (exit 2, names the folder and --resume/--overwrite);
#  2. --resume of it starts it again (with a note), and every stale "NAME.tmp.PID" is removed;
#  3. --overwrite removes the old snapshots' .xmf files with their .h5.
# Usage: test_output_folder.sh RUBBLE SCRATCH
set -u
rubble=$1
scratch=$2
dir=$scratch/run
rm -rf "$scratch"
mkdir -p "$scratch"
run() { "$rubble" run --set initial.kind=cloud --set spin.enabled=false --set initial.n_particles=200 \
            -o "$dir" "$@" >"$scratch/log.txt" 2>&1; }
fail() { echo "FAIL: $*"; cat "$scratch/log.txt" 2>/dev/null; exit 1; }
run --set run.max_steps=6 --set output.snapshot_interval_s=1 || fail "first run"
rm -f "$dir"/checkpoint_*                       # as if killed before its first checkpoint
n_snap=$(ls "$dir"/snap_*.h5 | wc -l)
run --set run.max_steps=3 && fail "a plain rerun replaced an earlier run's $n_snap snapshots"
grep -q "holds an earlier run" "$scratch/log.txt" || fail "no clear message"
touch "$dir/snap_0000000009.h5.tmp.4242" "$dir/diagnostics.h5.tmp.77"
run --set run.max_steps=3 --resume || fail "--resume without a checkpoint"
grep -q "starting it again" "$scratch/log.txt" || fail "no note that the run starts again"
ls "$dir" | grep -q '\.tmp\.' && fail "stale temporary files left: $(ls "$dir" | grep '\.tmp\.')"
[ -e "$dir/snap_0000000006.xmf" ] && fail "the old run's snap_0000000006.xmf survived the restart"
run --set run.max_steps=2 --overwrite || fail "--overwrite"
[ -e "$dir/snap_0000000003.xmf" ] && fail "--overwrite left snap_0000000003.xmf"
[ -e "$dir/snap_0000000002.h5" ] && [ -e "$dir/snap_0000000002.xmf" ] || fail "the new run's files are missing"
echo ok
