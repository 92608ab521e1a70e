#!/usr/bin/python3
"""The mixed superquadric bed heated from its floor on both hosts (docs/sqhost.md).

Reads SQDIR (liggghts_inputs/in.sq_mixed_bed on liggghts-ibd-sq: superquadric DEM) and SPHDIR
(in.sq_mixed_bed_spheres on liggghts-ibd: sphere DEM, the same superquadrics as thermal bodies),
each with its log (log.*, the last thermo block: f_heat = stored heat, f_heat[2] = heat added),
dump (id type z f_heat[1] f_heat[6]) and, where present, the touching pairs (NAME_contacts.txt). Writes OUT/sq_mixed_bed.png (left: bed mean temperature
300 K x stored/initial heat against time since the floor was heated; right: particle mean
temperature against centre height at the end, one marker per shape class) and
OUT/sq_mixed_bed.csv (t, mean T of both), and prints the numbers the README quotes.

usage: /usr/bin/python3 post/sq_mixed_bed.py SQDIR SPHDIR [--out docs/img] [--dt 1e-3] [--T0 300]
"""
import argparse
import csv
import glob
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from liggghts_io import last_thermo, local_dump_entries, read_dump, snapshot_columns  # noqa: E402

CLASSES = {1: ("blocky m = 7", "s"), 2: ("elongated 3:1:1", "D"), 3: ("near-sphere m = 2.2", "o")}


def load(d, name, dt, t0):
    log = sorted(glob.glob(os.path.join(d, "log*")))[0]
    th = last_thermo(log)
    step0 = th["Step"][0]
    t = (th["Step"] - step0) * dt
    mean = t0 * th["heat"] / th["heat"][0]  # every particle starts at T0: stored heat ~ mean T
    final = snapshot_columns(read_dump(os.path.join(d, name + ".dump"))[-1])
    return t, mean, th["heat[2]"], final


def main():
    p = argparse.ArgumentParser()
    p.add_argument("sqdir")
    p.add_argument("sphdir")
    p.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "img"))
    p.add_argument("--dt", type=float, default=1e-3)
    p.add_argument("--T0", type=float, default=300.0)
    a = p.parse_args()
    sq = load(a.sqdir, "sq_mixed_bed", a.dt, a.T0)
    sph = load(a.sphdir, "sq_mixed_bed_spheres", a.dt, a.T0)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "sq_mixed_bed.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "mean_T_superquadric_K", "mean_T_sphere_K", "added_superquadric_J", "added_sphere_J"])
        for row in zip(sq[0], sq[1], sph[1], sq[2], sph[2]):
            w.writerow(["%.6g" % v for v in row])
    for label, (t, mean, added, final), d, name in (("superquadric host", sq, a.sqdir, "sq_mixed_bed"),
                                                   ("sphere host", sph, a.sphdir, "sq_mixed_bed_spheres")):
        pairs = local_dump_entries(  # touching pairs (c_cpl[1] c_cpl[2])
            os.path.join(d, name + "_contacts.txt"))
        if pairs is not None:
            print("%s: %d touching particle pairs, coordination number %.2f" % (label, pairs, 2.0 * pairs / len(final["z"])))
        z, temp = final["z"], final["f_heat[1]"]
        top = temp[z >= np.percentile(z, 75)].mean()
        bottom = temp[z <= np.percentile(z, 25)].mean()
        print("%s: %d particles, bed height %.2f mm (highest centre); at t = %.2f s mean T %.3f K, heat in "
              "%.4f J; lowest quarter %.2f K, highest quarter %.2f K" %
              (label, len(z), z.max() * 1e3, t[-1], mean[-1], added[-1], bottom, top))
    print("heat in, superquadric / sphere host: %.4f" % (sq[2][-1] / sph[2][-1]))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    ax1.plot(sq[0], sq[1], "-", color="tab:red", label="superquadric DEM (liggghts-ibd-sq)")
    ax1.plot(sph[0], sph[1], "--", color="tab:blue", label="sphere DEM, superquadric thermal bodies (liggghts-ibd)")
    ax1.set_xlabel("time since the floor was set to 400 K (s)")
    ax1.set_ylabel("bed mean temperature (K)")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    for (t, mean, added, final), colour, host in ((sq, "tab:red", "sq"), (sph, "tab:blue", "sphere")):
        for typ, (name, marker) in CLASSES.items():
            sel = final["type"] == typ
            ax2.plot(final["f_heat[1]"][sel], final["z"][sel] * 1e3, marker, color=colour, mfc="none" if host == "sphere" else colour,
                     ms=5, label="%s, %s" % (host, name))
    ax2.axvline(400, color="k", lw=0.8, ls="--")
    ax2.set_xlabel("particle mean temperature at t = %.1f s (K)" % sq[0][-1])
    ax2.set_ylabel("height of the centre (mm)")
    ax2.legend(fontsize=7, ncol=2)
    ax2.grid(alpha=0.3)
    fig.suptitle("Mixed superquadric bed heated from the floor: superquadric vs sphere contact network", fontsize=10)
    fig.tight_layout()
    png = os.path.join(a.out, "sq_mixed_bed.png")
    fig.savefig(png, dpi=120)
    print("wrote", png)


if __name__ == "__main__":
    main()
