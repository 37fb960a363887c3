#!/usr/bin/env python3
"""Compares two run folders bit for bit: every HDF5 file (snapshots, checkpoints, diagnostics.h5)
of one against the file of the same name in the other, every dataset by its bytes. Ignored, since
they differ between any two runs: the stored configuration (/config: output.dir), the code version
attributes (git_describe, code_version) and wall-clock columns (*_wall_s). For refactors that must
not change results (issue 16: "a demo run gives the same bits as before").

    scripts/compare-runs.py output/demo-before output/demo-after      # exit 0: identical
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rubble_python  # noqa: E402

rubble_python.require("numpy", "h5py")
import h5py  # noqa: E402
import numpy as np  # noqa: E402

IGNORED_ATTRS = {"git_describe", "code_version"}


def ignored(name):
    return name == "config" or name.endswith("/config") or name.endswith("_wall_s")


def compare(a, b, problems, label):
    items = {}

    def visit(name, obj):
        items[name] = obj

    a.visititems(visit)
    other = {}
    b.visititems(lambda n, o: other.__setitem__(n, o))
    for name in sorted(set(items) | set(other)):
        if ignored(name):
            continue
        if name not in items or name not in other:
            problems.append(f"{label}: /{name} only in {'the second' if name not in items else 'the first'}")
            continue
        x, y = items[name], other[name]
        if isinstance(x, h5py.Dataset):
            u, v = x[()], y[()]
            if isinstance(u, np.ndarray):
                same = u.dtype == v.dtype and u.shape == v.shape and u.tobytes() == v.tobytes()
            else:
                same = u == v
            if not same:
                problems.append(f"{label}: /{name} differs")
        for k in set(x.attrs) | set(y.attrs):
            if k in IGNORED_ATTRS:
                continue
            if k not in x.attrs or k not in y.attrs or np.asarray(x.attrs[k]).tobytes() != np.asarray(y.attrs[k]).tobytes():
                problems.append(f"{label}: attribute {k} of /{name} differs")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("first")
    ap.add_argument("second")
    a = ap.parse_args()
    names = sorted(f for f in os.listdir(a.first) if f.endswith(".h5"))
    others = sorted(f for f in os.listdir(a.second) if f.endswith(".h5"))
    problems = [f"{f}: only in {a.first}" for f in names if f not in others]
    problems += [f"{f}: only in {a.second}" for f in others if f not in names]
    for f in names:
        if f in others:
            with h5py.File(os.path.join(a.first, f), "r") as x, h5py.File(os.path.join(a.second, f), "r") as y:
                compare(x, y, problems, f)
    for p in problems:
        print(p)
    print(f"{len(names)} files compared: " + ("identical" if not problems else f"{len(problems)} difference(s)"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
