#!/usr/bin/env python3
"""Plot the surface slopes written by `rubble shape FILE -o slopes.h5` (the paper's Fig. 2): the
shape seen from +z, +x and +y coloured by slope, a longitude-latitude map, and the area-weighted
histogram.

    scripts/plot-slopes.py slopes.h5 [-o slopes.png]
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
from matplotlib.collections import PolyCollection  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("slopes")
    ap.add_argument("-o", "--output", default=None, help="PNG to write (default: next to the input)")
    a = ap.parse_args()
    with h5py.File(a.slopes, "r") as f:
        v = f["shape/vertices"][:]
        t = f["shape/facets"][:]
        s = f["slopes/slope_deg"][:]
        area = f["slopes/area_m2"][:]
        c = f["slopes/centroid_m"][:]
        period = f.attrs["period_h"]
        rho = f.attrs["bulk_density_kg_m3"]
        source = f.attrs["source"]
        source = source.decode() if isinstance(source, bytes) else str(source)
    # `rubble shape --sample-facets N` evaluates every k-th facet only (NaN elsewhere): the maps show
    # the evaluated ones, the histogram and mean weigh only those.
    ok = np.isfinite(s)
    tri = v[t]  # (F, 3, 3)
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    cmap, norm = plt.get_cmap("viridis"), plt.Normalize(0, max(90.0, np.percentile(s[ok], 99)))
    fig = plt.figure(figsize=(14, 9))
    views = [("top (+z)", 2, (0, 1)), ("side (+x)", 0, (1, 2)), ("side (+y)", 1, (0, 2))]
    for k, (title, axis, (i, j)) in enumerate(views):
        ax = fig.add_subplot(2, 3, k + 1)
        visible = (normal[:, axis] > 0) & ok  # evaluated facets facing the viewer, far ones first
        order = np.argsort(c[visible, axis])
        polys = tri[visible][order][:, :, [i, j]]
        ax.add_collection(PolyCollection(polys, array=s[visible][order], cmap=cmap, norm=norm, edgecolors="none"))
        ax.autoscale()
        ax.set_aspect("equal")
        ax.set_title(title)
        ax.set_xlabel("xyz"[i] + " (m)")
        ax.set_ylabel("xyz"[j] + " (m)")
    ax = fig.add_subplot(2, 3, (4, 5))
    lon = np.degrees(np.arctan2(c[:, 1], c[:, 0]))
    lat = np.degrees(np.arcsin(c[:, 2] / np.linalg.norm(c, axis=1)))
    sc = ax.scatter(lon[ok], lat[ok], c=s[ok], s=8, cmap=cmap, norm=norm)
    ax.set_xlabel("longitude (deg)")
    ax.set_ylabel("latitude (deg)")
    ax.set_xlim(-180, 180)
    ax.set_ylim(-90, 90)
    fig.colorbar(sc, ax=ax, label="slope (deg)")
    ax = fig.add_subplot(2, 3, 6)
    ax.hist(s[ok], bins=np.arange(0, 181, 5), weights=area[ok] / area[ok].sum() * 100)
    ax.axvline(np.average(s[ok], weights=area[ok]), color="k", ls="--", label="mean")
    ax.set_xlabel("slope (deg)")
    ax.set_ylabel("area (%)")
    ax.legend()
    fig.suptitle(f"{source}: surface slopes at T = {period:g} h, rho_B = {rho:g} kg/m^3")
    fig.tight_layout()
    out = a.output or a.slopes.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
