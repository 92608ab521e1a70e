#!/usr/bin/python3
"""Temperature against height over time for liggghts_inputs/in.floor_bed (walls).

Reads DIR/floor_bed.dump (id z f_heat[1] f_heat[6]) and writes OUT/floor_profile.png (mean
particle temperature against the height of its centre, one colour per time,
labelled by time since the floor was heated) and OUT/floor_profile.csv (step, id, z, T).

usage: /usr/bin/python3 post/floor_profile.py DIR [--out post/out] [--dt 1e-3 --step0 40000]
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from liggghts_io import read_dump  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "out"))
    p.add_argument("--dt", type=float, default=1e-3)
    p.add_argument("--step0", type=int, default=40000, help="step at which the floor is heated")
    a = p.parse_args()
    snaps = read_dump(os.path.join(a.dir, "floor_bed.dump"))
    os.makedirs(a.out, exist_ok=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.5))
    picks = snaps[:: max(1, len(snaps) // 6)] + [snaps[-1]]
    with open(os.path.join(a.out, "floor_profile.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step", "id", "z_m", "T_K"])
        for step, cols, rows in snaps:
            for r in rows:
                w.writerow([step, int(r[cols.index("id")]), r[cols.index("z")], r[cols.index("f_heat[1]")]])
    colours = plt.cm.inferno(np.linspace(0.1, 0.85, len(picks)))
    for (step, cols, rows), c in zip(picks, colours):
        z = np.array([r[cols.index("z")] for r in rows]) * 1e3
        t = np.array([r[cols.index("f_heat[1]")] for r in rows])
        label = "t = %.2f s" % ((step - a.step0) * a.dt)
        ax.plot(t, z, "o", color=c, label=label)
        print("%s: T from %.2f K (z = %.2f mm) to %.2f K (z = %.2f mm)" % (label, t[np.argmax(z)], z.max(),
                                                                          t[np.argmin(z)], z.min()))
    ax.axvline(400, color="k", lw=0.8, ls="--")
    ax.set_xlabel("particle mean temperature (K)")
    ax.set_ylabel("height of particle centre (mm)")
    ax.set_title("bed heated from a 400 K floor (contact_model slab_pointsource)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "floor_profile.png"), dpi=120)
    print("wrote %s" % os.path.join(a.out, "floor_profile.png"))


if __name__ == "__main__":
    main()
