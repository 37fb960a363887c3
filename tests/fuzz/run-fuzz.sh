#!/bin/bash
# Builds a libFuzzer target with Debian's clang (ASan + UBSan) and runs it for a bounded time on a
# corpus of the repository's real files (issue 15, "Fuzzing"). A crash, a sanitizer report or an
# exception other than the reader's own error fails; the input is kept as crash-* in WORK.
#   tests/fuzz/run-fuzz.sh TARGET SECONDS WORK      (TARGET: config, mesh)
# The mesh target needs the Kokkos install (headers; KOKKOS_PREFIX, default /opt/rubble-deps/
# kokkos-3.4.1-openmp), Eigen and HDF5 (Debian's paths).
# ctest runs it in the `fuzz` label for a few seconds; on demand, e.g. 10 minutes:
#   tests/fuzz/run-fuzz.sh config 600 build/fuzz
# Exits 77 (skipped) where clang++ has no libFuzzer; 1 on a finding (libFuzzer's own default is 77).
set -u
target=$1
seconds=$2
mkdir -p "$3"
work=$(cd "$3" && pwd)
root=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$work/corpus-$target"
cxx=${FUZZ_CXX:-clang++}
if ! command -v "$cxx" >/dev/null ||
   ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long){return 0;}' |
       "$cxx" -x c++ -fsanitize=fuzzer - -o "$work/probe" 2>/dev/null; then
  echo "no clang++ with libFuzzer here: skipped"
  exit 77
fi
case $target in
  config)
    sources=("$root/tests/fuzz/fuzz_config.cpp" "$root/core/Config.cpp" "$root/core/ConfigSchema.cpp")
    extra=()
    seeds=("$root"/configs/*.toml "$root"/configs/studies/*.toml) ;;
  mesh)
    kokkos=${KOKKOS_PREFIX:-/opt/rubble-deps/kokkos-3.4.1-openmp}
    [ -d "$kokkos/include" ] || { echo "no Kokkos headers in $kokkos: skipped"; exit 77; }
    sources=("$root/tests/fuzz/fuzz_mesh.cpp" "$root/analysis/ShapeIO.cpp" "$root/analysis/ShapeModel.cpp"
             "$root/analysis/MeshIntegrity.cpp" "$root/core/Hdf5File.cpp")
    extra=(-fopenmp -isystem "$kokkos/include" -isystem /usr/include/eigen3 -isystem /usr/include/hdf5/serial
           -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5)
    # Seeds: the first byte picks OBJ (0) or a vertex/facet CSV pair split at "\n--\n" (1).
    mkdir -p "$work/seeds-mesh"
    for f in "$root"/../shared/data/shapes/*.obj; do
      [ -f "$f" ] && { printf '\0'; head -c 16000 "$f"; } >"$work/seeds-mesh/$(basename "$f")"
    done
    v=$root/../shared/data/shapes/Didymos_A_vert_met.csv
    [ -f "$v" ] && { printf '\1'; head -40 "$v"; printf '\n--\n'; head -40 "${v%_vert_met.csv}_facet.csv"; } \
      >"$work/seeds-mesh/didymos.csv"
    printf '\0v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n' >"$work/seeds-mesh/tetra.obj"
    seeds=("$work"/seeds-mesh/*) ;;
  *) echo "unknown fuzz target '$target' (accepted: config, mesh)"; exit 2 ;;
esac
bin=$work/fuzz_$target
if [ ! -x "$bin" ] || [ -n "$(find "${sources[@]}" -newer "$bin" 2>/dev/null)" ]; then
  "$cxx" -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$root" "${sources[@]}" "${extra[@]}" -o "$bin" || { echo "FAIL: building $bin"; exit 1; }
fi
# FUZZ_RUNS=N (ctest): a reproducible run — a fresh corpus of the seeds only, seed 1, N inputs —
# so the default suite gives the same verdict on every machine; otherwise SECONDS on a growing corpus.
corpus=corpus-$target
limit=(-max_total_time="$seconds")
if [ -n "${FUZZ_RUNS:-}" ]; then
  corpus=ctest-corpus-$target
  rm -rf "$work/$corpus"
  mkdir -p "$work/$corpus"
  limit=(-runs="$FUZZ_RUNS" -seed=1)
fi
cp -n "${seeds[@]}" "$work/$corpus/" 2>/dev/null
cd "$work" && "$bin" "$corpus" "${limit[@]}" -error_exitcode=1 -timeout_exitcode=1 -max_len=16384 \
  -print_final_stats=1 2>&1 | tail -25
exit "${PIPESTATUS[0]}"
