#!/usr/bin/env bash
# Installs what rubble needs, idempotently:
#   1. Debian packages (compilers and libraries listed in DEBIAN_PACKAGES below);
#   2. Kokkos 3.4.1 (OpenMP + Serial) built from Debian's trilinos 13.2.0-4 source into a fixed
#      prefix outside the repository ($RUBBLE_DEPS, default /opt/rubble-deps).
# A second run checks and skips. Sourced by demo.sh/test.sh; can be run on its own.
set -euo pipefail

RUBBLE_DEPS=${RUBBLE_DEPS:-/opt/rubble-deps}
TRILINOS_VERSION=13.2.0-4
KOKKOS_SRC_DIR="$RUBBLE_DEPS/src/kokkos-3.4.1"
KOKKOS_PREFIX="$RUBBLE_DEPS/kokkos-3.4.1-openmp"

DEBIAN_PACKAGES=(
  build-essential cmake ninja-build pkg-config clang-format dpkg-dev
  libeigen3-dev libhdf5-dev hdf5-tools libopenmpi-dev openmpi-bin voro++-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtomlplusplus-dev libfmt-dev
  python3-matplotlib python3-h5py python3-numpy python3-scipy
)

log() { printf '[setup] %s\n' "$*"; }
die() { printf '[setup] ERROR: %s\n' "$*" >&2; exit 1; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else
    die "need root (or sudo) to run: $*"; fi
}

install_debian_packages() {
  local missing=()
  for p in "${DEBIAN_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then log "Debian packages: all present"; return; fi
  log "Debian packages: installing ${missing[*]}"
  as_root apt-get update -qq || die "apt-get update failed (is the Debian archive reachable?)"
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    >/dev/null || die "apt-get install failed for: ${missing[*]}"
}

fetch_kokkos_source() {
  [ -f "$KOKKOS_SRC_DIR/CMakeLists.txt" ] && { log "Kokkos source: cached in $KOKKOS_SRC_DIR"; return; }
  local work="$RUBBLE_DEPS/src/download"
  as_root mkdir -p "$work"
  as_root chown "$(id -u):$(id -g)" "$RUBBLE_DEPS" "$RUBBLE_DEPS/src" "$work"
  local srclist=/etc/apt/sources.list.d/rubble-deb-src.sources
  if ! apt-cache showsrc "trilinos=$TRILINOS_VERSION" 2>/dev/null | grep -q "^Version: $TRILINOS_VERSION"; then
    if [ ! -f "$srclist" ]; then
      log "adding a deb-src entry for bookworm ($srclist)"
      printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
        | as_root tee "$srclist" >/dev/null
    fi
    as_root apt-get update -qq || die "apt-get update failed after adding $srclist"
  fi
  log "Kokkos source: downloading trilinos $TRILINOS_VERSION (166 MB, once)"
  (cd "$work" && apt-get source --download-only -qq "trilinos=$TRILINOS_VERSION" >/dev/null) \
    || die "apt-get source trilinos=$TRILINOS_VERSION failed"
  local tarball
  tarball=$(ls "$work"/trilinos_*.orig.tar.* 2>/dev/null | head -n1)
  [ -n "$tarball" ] || die "no trilinos orig tarball in $work"
  log "Kokkos source: extracting packages/kokkos from $(basename "$tarball")"
  local tmp="$RUBBLE_DEPS/src/extract.$$"
  mkdir -p "$tmp"
  tar -xf "$tarball" -C "$tmp" --wildcards '*/packages/kokkos/*' || die "extracting kokkos from $tarball failed"
  rm -rf "$KOKKOS_SRC_DIR"
  mv "$tmp"/*/packages/kokkos "$KOKKOS_SRC_DIR"
  rm -rf "$tmp" "$work"
}

build_kokkos_openmp() {
  if [ -f "$KOKKOS_PREFIX/lib/cmake/Kokkos/KokkosConfig.cmake" ] && [ -f "$KOKKOS_PREFIX/.rubble-complete" ]; then
    log "Kokkos (OpenMP+Serial): cached in $KOKKOS_PREFIX"; return
  fi
  fetch_kokkos_source
  log "Kokkos (OpenMP+Serial): building into $KOKKOS_PREFIX (about a minute, once)"
  local b="$RUBBLE_DEPS/build/kokkos-openmp"
  rm -rf "$b"; mkdir -p "$b"
  cmake -S "$KOKKOS_SRC_DIR" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_INSTALL_PREFIX="$KOKKOS_PREFIX" -DCMAKE_CXX_STANDARD=17 \
    -DKokkos_ENABLE_OPENMP=ON -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_TESTS=OFF \
    -DBUILD_SHARED_LIBS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON >"$b.log" 2>&1 \
    || die "Kokkos configure failed; see $b.log"
  cmake --build "$b" -j "$(nproc)" >>"$b.log" 2>&1 || die "Kokkos build failed; see $b.log"
  cmake --install "$b" >>"$b.log" 2>&1 || die "Kokkos install failed; see $b.log"
  touch "$KOKKOS_PREFIX/.rubble-complete"
}

main() {
  install_debian_packages
  build_kokkos_openmp
  log "ready: Kokkos_ROOT=$KOKKOS_PREFIX"
}

if [ "${BASH_SOURCE[0]}" = "$0" ]; then main "$@"; fi
