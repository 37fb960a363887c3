#!/bin/bash
# Issue 15 item 2: a run whose output disk fills up stops with one clear line that names the
# temporary file and says "No space left on device", exits 2 (no crash at exit), and leaves no
# temporary file behind. Needs a 2 MB tmpfs (root and mount); skipped (77) where there is none.
# Usage: test_disk_full.sh RUBBLE SCRATCH
set -u
rubble=$1
scratch=$2
mnt=$scratch/disk
mkdir -p "$mnt"
mountpoint -q "$mnt" && umount "$mnt"
mount -t tmpfs -o size=2m tmpfs "$mnt" 2>/dev/null || { echo "no tmpfs mount here: skipped"; exit 77; }
trap 'umount "$mnt"' EXIT
"$rubble" run --set initial.kind=cloud --set spin.enabled=false --set initial.n_particles=4000 \
    --set run.max_steps=200 --set output.snapshot_interval_s=1e-9 --set output.dir="$mnt/run" \
    >"$scratch/log.txt" 2>&1
rc=$?
tail -3 "$scratch/log.txt"
[ $rc -eq 2 ] || { echo "FAIL: exit code $rc, expected 2"; exit 1; }
grep -q "rubble: error: HDF5: cannot .*\.h5\.tmp\.[0-9]*': No space left on device" "$scratch/log.txt" ||
    { echo "FAIL: the message does not name the temporary file and the reason"; exit 1; }
if ls "$mnt/run" | grep -q '\.tmp\.'; then
    echo "FAIL: a temporary file was left behind"; exit 1
fi
echo "ok"
