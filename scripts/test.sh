#!/usr/bin/env bash
# Installs what is missing, builds build/, checks formatting, and runs the default test suite
# (everything but the `long` label) on every enabled backend: OpenMP with 2 threads and Serial.
# Extra arguments go to ctest (e.g. ./scripts/test.sh -L physics, or -L long for the long suite).
source "$(dirname "$0")/common.sh"
configure_and_build

log "format check (clang-format --dry-run on project sources)"
mapfile -t sources < <(cd "$ROOT" && git ls-files '*.cpp' '*.hpp' 2>/dev/null || true)
if [ ${#sources[@]} -gt 0 ]; then
  (cd "$ROOT" && clang-format --dry-run -Werror "${sources[@]}") \
    || die "some files are not clang-formatted: run clang-format -i on the files named above"
fi

log "running ctest (default suite: -LE long; OMP_NUM_THREADS=2)"
cd "$BUILD_DIR"
args=("$@")
if [ ${#args[@]} -eq 0 ]; then args=(-LE long); fi
OMP_NUM_THREADS=2 OMP_PROC_BIND=false ctest --output-on-failure -j 2 "${args[@]}" \
  || die "tests failed (see the output above; rerun one with ctest -R NAME -V in $BUILD_DIR)"
log "all tests passed"
