#!/usr/bin/env bash
# Installs what is missing, builds build/, and runs the main job on the embedded default
# configuration: a Didymos-mass cloud of 2000 spheres (r = 10 m) collapsing under self-gravity
# for 2000 s. Until the contact, builder and spin-up issues land, this is the most complete job.
# Outputs go to output/demo (override: ./scripts/demo.sh DIR). Extra arguments go to `rubble run`.
source "$(dirname "$0")/common.sh"
configure_and_build
OUT=${1:-$ROOT/output/demo}
shift || true
log "running: build/bin/rubble run --output-dir $OUT --overwrite $*"
OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} OMP_PROC_BIND=false "$BUILD_DIR/bin/rubble" run --output-dir "$OUT" --overwrite "$@" \
  || die "the demo run failed (message above)"
if /usr/bin/python3 -c "import h5py, matplotlib" 2>/dev/null; then
  /usr/bin/python3 "$ROOT/scripts/plot-diagnostics.py" "$OUT/diagnostics.h5" -o "$OUT/diagnostics.png" \
    && log "plot: $OUT/diagnostics.png"
fi
log "done. Open $OUT/snapshots.xmf in ParaView (Point Gaussian, radius = 'radius'); inspect files with build/bin/rubble info FILE"
