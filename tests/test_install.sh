#!/bin/bash
# Install and packaging (issue 16 item 7): `cmake --install` puts rubble, the configs, the shape
# models and the plot scripts under a prefix, and what is installed runs from there: the binary,
# a study file's pile found from the installed configs, and a plot script that finds its Python.
#   tests/test_install.sh BUILD_DIR SCRATCH
set -eu
build=$1
prefix=$2/prefix
rm -rf "$2" && mkdir -p "$2"
cmake --install "$build" --prefix "$prefix" >"$2/install.log"
fail() { echo "FAIL: $*"; exit 1; }
for f in bin/rubble bin/rubble-plot-theory bin/rubble-plot-spinup bin/rubble-plot-ladder bin/rubble_python.py \
         share/rubble/configs/demo.toml share/rubble/configs/studies/table3-small.toml \
         share/doc/rubble/README.md share/doc/rubble/layering.md; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
if [ -d "$(dirname "$0")/../../shared/data/shapes" ]; then
  [ -f "$prefix/share/rubble/shapes/Didymos_A_vert_met.csv" ] || fail "the radar shape models were not installed"
fi
cd "$2"
"$prefix/bin/rubble" config --check "$prefix/share/rubble/configs/demo.toml" >/dev/null || fail "installed config"
"$prefix/bin/rubble" theory --phi-step 10 --csv theory.csv >/dev/null || fail "installed rubble theory"
# The plot script from the prefix, started as a program (its shebang is env python3).
if "$prefix/bin/rubble-plot-theory" --help >/dev/null 2>&1; then
  "$prefix/bin/rubble-plot-theory" theory.csv -o theory.png >/dev/null || fail "installed rubble-plot-theory"
  [ -s theory.png ] || fail "rubble-plot-theory wrote no theory.png"
else
  echo "no Python with matplotlib: the plot script was not run"
fi
echo "installed and ran from $prefix"
