#!/usr/bin/python3
"""The rotating drum (liggghts_inputs/in.drum, docs/drum.md): fix ibd/superquadric beside fix heat/gran.

Reads HGDIR (in.drum -var thermal heatgran) and IBDDIR (-var thermal ibd), each with its log
(the file given to -log: LOG, default log.drum; its last thermo block is the heating phase:
c_Tave, c_dTave, c_dTmax) and drum.dump. Writes OUT/drum.png (left: mean particle temperature
against time since the drum was heated; right: internal spread max - min per particle, mean and
largest over particles -- heat/gran has one temperature per particle: spread 0) and OUT/drum.csv
(t, mean T of both, spread mean / max of ours), and prints the numbers docs/drum.md quotes
(including the last snapshot per atom type from the dumps).

usage: /usr/bin/python3 post/drum.py HGDIR IBDDIR [--log log.drum] [--out docs/img] [--dt 4e-5] [--bound 300]
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import debian_python  # noqa: E402

debian_python.ensure()
import numpy as np  # noqa: E402
from liggghts_io import last_thermo, read_dump, snapshot_columns  # noqa: E402

TYPES = {1: "near-cube m = 4", 2: "elongated 2:1:1 m = 2.5"}


def load(directory, log, dt):
    """Heating-phase thermo (time from its first row) and the last dump snapshot."""
    th = last_thermo(os.path.join(directory, log))
    t = (th["Step"] - th["Step"][0]) * dt
    final = snapshot_columns(read_dump(os.path.join(directory, "drum.dump"))[-1])
    return t, th, final


def per_type(final, column):
    return {ty: final[column][final["type"] == ty].mean() for ty in TYPES if np.any(final["type"] == ty)}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("hgdir")
    p.add_argument("ibddir")
    p.add_argument("--log", default="log.drum", help="log file name in both directories")
    p.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "img"))
    p.add_argument("--dt", type=float, default=4e-5, help="DEM timestep of the runs, s")
    p.add_argument("--bound", type=float, default=300.0, help="Twall - T0, K: no spread can exceed it")
    a = p.parse_args()
    t_hg, hg, final_hg = load(a.hgdir, a.log, a.dt)
    t_ibd, ibd, final_ibd = load(a.ibddir, a.log, a.dt)
    n = min(len(t_hg), len(t_ibd))
    if n < 2 or not np.allclose(t_hg[:n], t_ibd[:n]):
        sys.exit("ERROR: post/drum.py: the two runs have different thermo times (same deck settings?)")
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "drum.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "mean_T_heatgran_K", "mean_T_ibd_K", "spread_mean_ibd_K", "spread_max_ibd_K"])
        for k in range(n):
            w.writerow(["%.6g" % t_hg[k], "%.10g" % hg["Tave"][k], "%.10g" % ibd["Tave"][k],
                        "%.6g" % ibd["dTave"][k], "%.6g" % ibd["dTmax"][k]])
    t0 = hg["Tave"][0]
    rise_hg, rise_ibd = hg["Tave"][n - 1] - t0, ibd["Tave"][n - 1] - t0
    print("%d particles, t = %.3f s of heating: mean T rise heat/gran %.4f K, ibd %.4f K (ibd / heat/gran %.4f)"
          % (len(final_ibd["id"]), t_hg[n - 1], rise_hg, rise_ibd, rise_ibd / rise_hg))
    print("ibd internal spread max - min at the end: mean %.3f K, largest %.3f K (largest over the run %.3f K)"
          % (ibd["dTave"][n - 1], ibd["dTmax"][n - 1], ibd["dTmax"][:n].max()))
    if "Tlo" in ibd:
        print("ibd coldest / hottest cell over the run: %.3f K / %.3f K" % (ibd["Tlo"][:n].min(), ibd["Thi"][:n].max()))
    for label, final, col in (("heat/gran", final_hg, "f_Temp[0]"), ("ibd", final_ibd, "f_heat[1]")):
        means = per_type(final, col)
        print("%s, last snapshot, mean T per type: %s" % (label, ", ".join(
            "%s %.3f K" % (TYPES[ty], v) for ty, v in means.items())))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    ax1.plot(t_hg[:n], hg["Tave"][:n], "--", color="tab:blue", label="fix heat/gran (one T per particle)")
    ax1.plot(t_ibd[:n], ibd["Tave"][:n], "-", color="tab:red", label="fix ibd/superquadric (volume mean)")
    ax1.set_xlabel("time since the drum wall was set to 600 K (s)")
    ax1.set_ylabel("mean particle temperature (K)")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.plot(t_ibd[:n], ibd["dTmax"][:n], "-", color="tab:red", label="ibd: largest over particles")
    ax2.plot(t_ibd[:n], ibd["dTave"][:n], "-", color="tab:orange", label="ibd: mean over particles")
    ax2.plot(t_hg[:n], hg["dTave"][:n], "--", color="tab:blue", label="heat/gran: 0 (lumped)")
    ax2.axhline(a.bound, color="k", lw=0.8, ls=":", label="wall - initial temperature (the data's bound)")
    ax2.set_xlabel("time since the drum wall was set to 600 K (s)")
    ax2.set_ylabel("internal spread max - min per particle (K)")
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    fig.suptitle("Rotating drum, %d particles, wall 600 K: resolved particles vs fix heat/gran"
                 % len(final_ibd["id"]), fontsize=10)
    fig.tight_layout()
    png = os.path.join(a.out, "drum.png")
    fig.savefig(png, dpi=120)
    print("wrote", png, "and", os.path.join(a.out, "drum.csv"))


if __name__ == "__main__":
    main()
