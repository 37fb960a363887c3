#!/usr/bin/env python3
"""Plot a rubble diagnostics table (output/.../diagnostics.h5): energies and their relative drift,
momentum and angular momentum, and the shape (axis ratios and extents) against time.

    scripts/plot-diagnostics.py output/demo/diagnostics.h5 [-o diagnostics.png]
"""
import argparse

import os as _os  # noqa: E402
import sys as _sys  # noqa: E402

_sys.path.insert(0, _os.path.dirname(_os.path.abspath(__file__)))
import rubble_python  # noqa: E402
rubble_python.require("numpy", "h5py", "matplotlib")

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table")
    ap.add_argument("-o", "--output", default=None, help="PNG to write (default: next to the table)")
    a = ap.parse_args()
    with h5py.File(a.table, "r") as f:
        d = {k: f["diagnostics"][k][:] for k in f["diagnostics"]}
    t = d["time_s"] / 3600.0
    fig, ax = plt.subplots(3, 2, figsize=(11, 10), sharex=True)
    ax[0, 0].plot(t, d["kinetic_energy_J"], label="kinetic")
    ax[0, 0].plot(t, d["rotational_energy_J"], label="rotational")
    ax[0, 0].plot(t, d["potential_energy_J"], label="potential")
    ax[0, 0].plot(t, d["total_energy_J"], "k", label="total")
    ax[0, 0].set_ylabel("energy (J)")
    ax[0, 0].legend()
    e0 = d["total_energy_J"][0]
    ax[0, 1].plot(t, (d["total_energy_J"] - e0) / abs(e0))
    ax[0, 1].set_ylabel("relative energy drift")
    # Momentum and angular momentum relative to their natural scales: P_s = sqrt(2 M E_kin),
    # L_s = P_s a / 2 (a: largest extent), so that round-off shows as ~1e-16..1e-12.
    p = np.sqrt(d["momentum_x_kg_m_s"] ** 2 + d["momentum_y_kg_m_s"] ** 2 + d["momentum_z_kg_m_s"] ** 2)
    lvec = np.stack([d[f"angular_momentum_{c}_kg_m2_s"] for c in "xyz"])
    dl = np.linalg.norm(lvec - lvec[:, :1], axis=0)
    ekin = np.maximum(d["kinetic_energy_J"], 1e-300)
    mass = np.nan
    with h5py.File(a.table, "r") as f:
        if "total_mass_kg" in f["diagnostics"]:
            mass = f["diagnostics"]["total_mass_kg"][0]
    if not np.isfinite(mass):
        mass = 1.0
    p_scale = np.sqrt(2 * mass * ekin.max())
    l_scale = p_scale * d["a_m"].max() / 2
    ax[1, 0].semilogy(t, np.maximum(p / p_scale, 1e-18), label="|P| / P_scale")
    ax[1, 0].semilogy(t, np.maximum(dl / l_scale, 1e-18), label="|L - L(0)| / L_scale")
    ax[1, 0].set_ylabel("conservation (relative)")
    ax[1, 0].legend()
    ax[1, 1].plot(t, d["b_over_a"], label="b/a")
    ax[1, 1].plot(t, d["c_over_a"], label="c/a")
    ax2 = ax[1, 1].twinx()
    ax2.plot(t, d["a_m"], "k--", label="a (m)")
    ax2.set_ylabel("a (m)")
    ax[1, 1].set_ylabel("axis ratio")
    ax[1, 1].legend(loc="lower left")
    ax[2, 0].plot(t, d["coordination_number"], label="coordination number")
    ax[2, 0].plot(t, d["wall_contacts"] / max(1.0, d["wall_contacts"].max()), label="wall contacts (scaled)")
    ax[2, 0].set_ylabel("contacts")
    ax[2, 0].legend()
    ax[2, 1].plot(t, 100 * d["max_overlap_over_rmin"])
    ax[2, 1].axhline(1.0, color="r", ls=":", label="1% of r_min")
    ax[2, 1].set_ylabel("largest overlap (% of r_min)")
    ax[2, 1].legend()
    for axis in ax[2]:
        axis.set_xlabel("time (h)")
    fig.suptitle(a.table)
    fig.tight_layout()
    out = a.output or a.table.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
