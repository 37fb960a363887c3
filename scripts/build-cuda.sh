#!/usr/bin/env bash
# CUDA compile check. Builds Kokkos 3.4.1 for CUDA (Serial + CUDA, lambdas on) from the same
# Debian trilinos source, with the two fixes CUDA 13 needs and nvcc_wrapper's default arch set,
# cached in its own prefix; then compiles every rubble target with nvcc_wrapper in build-cuda/.
# Nothing runs on a machine without a GPU; where `nvidia-smi -L` lists one, the test suite runs too.
#   RUBBLE_CUDA_ARCH   Kokkos arch option (default AMPERE80: sm_80 PTX also runs on sm_90/Hopper)
source "$(dirname "$0")/common.sh"

CUDA_ARCH=${RUBBLE_CUDA_ARCH:-AMPERE80}
NVCC_ARCH=sm_80
case "$CUDA_ARCH" in
  VOLTA70) NVCC_ARCH=sm_70 ;; TURING75) NVCC_ARCH=sm_75 ;; AMPERE80) NVCC_ARCH=sm_80 ;; AMPERE86) NVCC_ARCH=sm_86 ;;
  *) die "RUBBLE_CUDA_ARCH=$CUDA_ARCH: accepted VOLTA70, TURING75, AMPERE80, AMPERE86" ;;
esac
CUDA_SRC="$RUBBLE_DEPS/src/kokkos-3.4.1-cuda"
CUDA_PREFIX="$RUBBLE_DEPS/kokkos-3.4.1-cuda-$CUDA_ARCH"
CUDA_BUILD_DIR=${RUBBLE_CUDA_BUILD_DIR:-$ROOT/build-cuda}

export PATH="/usr/local/cuda/bin:$PATH"
command -v nvcc >/dev/null || die "nvcc not found (expected the CUDA toolkit in /usr/local/cuda)"

patch_kokkos_for_cuda13() {
  [ -f "$CUDA_SRC/.rubble-patched-$NVCC_ARCH" ] && return
  rm -rf "$CUDA_SRC"; cp -r "$KOKKOS_SRC_DIR" "$CUDA_SRC"
  log "patching Kokkos for CUDA 13 in $CUDA_SRC"
  # 1. CUDA 13's __half cannot back Kokkos::half_t: fall back to the generic half type.
  local half="$CUDA_SRC/core/src/Cuda/Kokkos_Cuda_Half.hpp"
  grep -q '^#ifdef KOKKOS_ENABLE_CUDA$' "$half" || die "unexpected $half: patch 1 does not apply"
  sed -i '0,/^#ifdef KOKKOS_ENABLE_CUDA$/s//#if defined(KOKKOS_ENABLE_CUDA) \&\& 0 \/* rubble: generic half with CUDA 13 *\//' "$half"
  # 2. CUDA 13 takes a cudaMemLocation and a flags argument in cudaMemPrefetchAsync.
  local space="$CUDA_SRC/core/src/Cuda/Kokkos_CudaSpace.cpp"
  /usr/bin/python3 - "$space" <<'PY' || die "unexpected Kokkos_CudaSpace.cpp: patch 2 does not apply"
import sys
p = sys.argv[1]
s = open(p).read()
old = """    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, space.cuda_device(),
                                        space.cuda_stream()));"""
new = """#if CUDART_VERSION >= 13000
    cudaMemLocation location;
    location.type = cudaMemLocationTypeDevice;
    location.id = space.cuda_device();
    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, location, 0u,
                                        space.cuda_stream()));
#else
    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, space.cuda_device(),
                                        space.cuda_stream()));
#endif"""
if old not in s:
    sys.exit(1)
open(p, "w").write(s.replace(old, new))
PY
  # 3. nvcc_wrapper's default sm_35 is rejected by CUDA 13.
  sed -i "s/^default_arch=\"sm_35\"/default_arch=\"$NVCC_ARCH\"/" "$CUDA_SRC/bin/nvcc_wrapper"
  grep -q "^default_arch=\"$NVCC_ARCH\"" "$CUDA_SRC/bin/nvcc_wrapper" || die "nvcc_wrapper patch did not apply"
  touch "$CUDA_SRC/.rubble-patched-$NVCC_ARCH"
}

build_kokkos_cuda() {
  if [ -f "$CUDA_PREFIX/.rubble-complete" ]; then log "Kokkos (CUDA $CUDA_ARCH): cached in $CUDA_PREFIX"; return; fi
  fetch_kokkos_source
  patch_kokkos_for_cuda13
  log "Kokkos (CUDA $CUDA_ARCH + Serial): building into $CUDA_PREFIX (a few minutes, once)"
  local b="$RUBBLE_DEPS/build/kokkos-cuda-$CUDA_ARCH"
  rm -rf "$b"; mkdir -p "$b"
  cmake -S "$CUDA_SRC" -B "$b" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$CUDA_PREFIX" \
    -DCMAKE_CXX_COMPILER="$CUDA_SRC/bin/nvcc_wrapper" -DCMAKE_CXX_STANDARD=17 \
    -DKokkos_ENABLE_CUDA=ON -DKokkos_ENABLE_CUDA_LAMBDA=ON -DKokkos_ENABLE_SERIAL=ON \
    -DKokkos_ARCH_"$CUDA_ARCH"=ON -DKokkos_ENABLE_TESTS=OFF >"$b.log" 2>&1 \
    || die "Kokkos CUDA configure failed; see $b.log"
  cmake --build "$b" -j "$(nproc)" >>"$b.log" 2>&1 || die "Kokkos CUDA build failed; see $b.log"
  cmake --install "$b" >>"$b.log" 2>&1 || die "Kokkos CUDA install failed; see $b.log"
  touch "$CUDA_PREFIX/.rubble-complete"
}

main # Debian packages and the Kokkos source
build_kokkos_cuda
if [ ! -f "$CUDA_BUILD_DIR/build.ninja" ]; then
  log "configuring $CUDA_BUILD_DIR (nvcc_wrapper, Kokkos $CUDA_PREFIX)"
  cmake -S "$ROOT" -B "$CUDA_BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DKokkos_ROOT="$CUDA_PREFIX" \
    -DCMAKE_CXX_COMPILER="$CUDA_PREFIX/bin/nvcc_wrapper" >"$CUDA_BUILD_DIR.configure.log" 2>&1 \
    || { cat "$CUDA_BUILD_DIR.configure.log" >&2; die "CMake configure (CUDA) failed (log above)"; }
fi
log "compiling every rubble target for CUDA in $CUDA_BUILD_DIR"
cmake --build "$CUDA_BUILD_DIR" -j "$(nproc)" || die "CUDA build failed (compiler output above)"
if command -v nvidia-smi >/dev/null && nvidia-smi -L >/dev/null 2>&1; then
  log "GPU found ($(nvidia-smi -L | head -n1)): running the test suite on it"
  (cd "$CUDA_BUILD_DIR" && ctest --output-on-failure -LE long) || die "tests failed on the GPU"
else
  log "no GPU here: CUDA compile check only (every target built)"
fi
log "CUDA compile check passed"
