# Shared by demo.sh, test.sh and build-cuda.sh: install dependencies, configure and build build/.
# shellcheck shell=bash
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=setup-deps.sh
source "$ROOT/scripts/setup-deps.sh"
BUILD_DIR=${RUBBLE_BUILD_DIR:-$ROOT/build}

configure_and_build() {
  main # setup-deps: Debian packages and Kokkos (skipped when present)
  if [ ! -f "$BUILD_DIR/build.ninja" ]; then
    log "configuring $BUILD_DIR"
    cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DKokkos_ROOT="$KOKKOS_PREFIX" \
      >"$BUILD_DIR.configure.log" 2>&1 || { cat "$BUILD_DIR.configure.log" >&2; die "CMake configure failed (log above)"; }
  fi
  log "building in $BUILD_DIR"
  cmake --build "$BUILD_DIR" -j "$(nproc)" || die "build failed (compiler output above)"
}
