#!/bin/bash
# Builds a libFuzzer target with Debian's clang (ASan + UBSan) and runs it for a bounded time on a
# corpus of the repository's real files (issue 15, "Fuzzing"). A crash, a sanitizer report or an
# exception other than the reader's own error fails; the input is kept as crash-* in WORK.
#   tests/fuzz/run-fuzz.sh TARGET SECONDS WORK      (TARGET: config)
# ctest runs it in the `fuzz` label for a few seconds; on demand, e.g. 10 minutes:
#   tests/fuzz/run-fuzz.sh config 600 build/fuzz
# Exits 77 (skipped) where clang++ has no libFuzzer.
set -u
target=$1
seconds=$2
work=$3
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
    seeds=("$root"/configs/*.toml "$root"/configs/studies/*.toml) ;;
  *) echo "unknown fuzz target '$target' (accepted: config)"; exit 2 ;;
esac
bin=$work/fuzz_$target
if [ ! -x "$bin" ] || [ -n "$(find "${sources[@]}" -newer "$bin" 2>/dev/null)" ]; then
  "$cxx" -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$root" "${sources[@]}" -o "$bin" || { echo "FAIL: building $bin"; exit 1; }
fi
cp -n "${seeds[@]}" "$work/corpus-$target/" 2>/dev/null
cd "$work" && "$bin" "corpus-$target" -max_total_time="$seconds" -max_len=16384 -print_final_stats=1 2>&1 | tail -25
exit "${PIPESTATUS[0]}"
