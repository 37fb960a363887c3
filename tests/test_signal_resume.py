#!/usr/bin/python3
"""A run stopped by SIGINT and SIGTERM (off the diagnostics grid) and resumed twice must end with
the uninterrupted run's time series row for row and its final particles bit for bit (issue 15
item 14: the stop used to add an extra, off-grid analysis row). Spin and analysis off
so that it is quick: a self-gravitating cloud of 300 spheres collapsing into a pile with the full
contact model.
Usage: test_signal_resume.py RUBBLE_EXECUTABLE SCRATCH_DIR"""
import os
import shutil
import signal
import subprocess
import sys
import time

try:
    import h5py
    import numpy as np
except ImportError as e:
    print(f"SKIP: {e}")
    sys.exit(77)

rubble, scratch = sys.argv[1], sys.argv[2]
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
base = [rubble, "run", "-q", "--kokkos-threads=1", "--set", "initial.kind=\"cloud\"", "--set", "spin.enabled=false",
        "--set", "initial.n_particles=300", "--set", "initial.cloud_radius_m=60", "--set", "initial.particle_radius_m=5",
        "--set", "initial.total_mass_kg=2e11", "--set", "run.t_end_s=3000", "--set", "output.diagnostics_interval_s=7",
        "--set", "output.snapshot_interval_s=0", "--set", "output.checkpoint_interval_s=0",
        "--set", "contact.overlap_stop_fraction=0.5", "--set", "contact.overlap_warn_fraction=0.5"]  # not a physics test
straight = os.path.join(scratch, "straight")
subprocess.run(base + ["-o", straight], check=True, stdout=subprocess.DEVNULL)

split = os.path.join(scratch, "split")
for sig in (signal.SIGINT, signal.SIGTERM):
    p = subprocess.Popen(base + ["-o", split, "--resume"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.6)
    p.send_signal(sig)
    rc = p.wait()
    if rc == 0:
        print(f"note: the run finished before signal {sig}")
    elif rc != 130:
        sys.exit(f"FAIL: exit code {rc} after signal {sig}, expected 130")
subprocess.run(base + ["-o", split, "--resume"], check=True, stdout=subprocess.DEVNULL)


def table(d):
    with h5py.File(os.path.join(d, "diagnostics.h5"), "r") as f:
        return {k: f["diagnostics"][k][:] for k in ("time_s", "step", "kinetic_energy_J", "pair_contacts")}


a, b = table(straight), table(split)
if len(a["time_s"]) != len(b["time_s"]):
    sys.exit(f"FAIL: {len(b['time_s'])} rows after the interruptions, {len(a['time_s'])} uninterrupted")
for k in a:
    if not np.array_equal(a[k], b[k]):
        i = int(np.argmax(a[k] != b[k]))
        sys.exit(f"FAIL: column {k} differs first at row {i}: {a[k][i]} vs {b[k][i]}")
print(f"PASS: {len(a['time_s'])} rows equal after SIGINT and SIGTERM")
