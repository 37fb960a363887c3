#!/usr/bin/python3
"""End-to-end check of the files a run writes, read as a user would: h5py for the HDF5 files and a
real XML parser for the XDMF sidecars (every DataItem must name an HDF5 dataset of the stated
shape and type). Usage: test_h5py_xdmf.py RUBBLE_EXECUTABLE SCRATCH_DIR"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    import h5py
    import numpy as np
except ImportError as e:  # Debian's python3-h5py is installed by scripts/setup-deps.sh
    print(f"SKIP: {e}")
    sys.exit(77)

rubble, scratch = sys.argv[1], sys.argv[2]
shutil.rmtree(scratch, ignore_errors=True)
cmd = [rubble, "run", "-q", "--output-dir", scratch, "--set", "initial.n_particles=64", "--set",
       "initial.cloud_radius_m=200", "--set", "initial.particle_radius_m=5", "--set", "run.t_end_s=100", "--set", "output.snapshot_interval_s=50",
       "--set", "contact.enabled=false", "--set", "initial.kind=\"cloud\"", "--set", "spin.enabled=false"]
subprocess.run(cmd, check=True)

snaps = sorted(f for f in os.listdir(scratch) if f.startswith("snap_") and f.endswith(".h5"))
assert len(snaps) == 3, snaps
with h5py.File(os.path.join(scratch, snaps[-1]), "r") as f:
    assert f.attrs["format"] == b"rubble" or f.attrs["format"] == "rubble"
    assert int(f.attrs["schema_version"]) == 1
    assert f["particles/position"].shape == (64, 3)
    assert f["particles/id"].dtype == np.uint64
    assert np.all(np.isfinite(f["particles/velocity"][:]))
    cfg = f["config"][()]
    cfg = cfg.decode() if isinstance(cfg, bytes) else cfg
    assert "n_particles = 64" in cfg, cfg
    assert abs(f["header"].attrs["time_s"] - 100.0) < 1e-9

with h5py.File(os.path.join(scratch, "diagnostics.h5"), "r") as f:
    t = f["diagnostics/time_s"][:]
    assert t[0] == 0.0 and abs(t[-1] - 100.0) < 1e-9, t
    e = f["diagnostics/total_energy_J"][:]
    assert np.all(np.isfinite(e)) and f["diagnostics/total_energy_J"].attrs["unit"] in (b"J", "J")

types = {("Float", "8"): np.float64, ("UInt", "8"): np.uint64, ("Int", "4"): np.int32}
for xmf in ["snapshots.xmf"] + [s[:-3] + ".xmf" for s in snaps]:
    root = ET.parse(os.path.join(scratch, xmf)).getroot()
    items = root.findall(".//DataItem")
    assert items, xmf
    for item in items:
        fname, dset = item.text.strip().split(":")
        with h5py.File(os.path.join(scratch, fname), "r") as f:
            shape = tuple(int(x) for x in item.attrib["Dimensions"].split())
            assert f[dset].shape == shape, (xmf, dset, f[dset].shape, shape)
            assert f[dset].dtype == types[(item.attrib["NumberType"], item.attrib["Precision"])], (xmf, dset)
    grids = root.findall(".//Grid[@GridType='Uniform']")
    assert len(grids) == (3 if xmf == "snapshots.xmf" else 1), (xmf, len(grids))
print("h5py + XDMF: OK")
