#!/usr/bin/env python3
"""Plot the demo deck (liggghts_inputs/in.demo_hot_band): particle heights coloured by their
mean temperature, and the inside of the particles -- centre, mean and surface temperature --
for each shape, from the text dump `demo.dump` (columns id type z f_heat[1..5]).

Usage: post/plot_demo.py DIR [--timestep 2e-5]   (writes DIR/demo.png)
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import debian_python  # noqa: E402

debian_python.ensure()
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from liggghts_io import read_dump, snapshot_columns  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--timestep", type=float, default=2e-5)
    ap.add_argument("--band", default="0.035,0.07", help="z range of the hot band, m")
    a = ap.parse_args()
    frames = [(snap[0], snapshot_columns(snap)) for snap in read_dump(os.path.join(a.dir, "demo.dump"))]
    if not frames:
        sys.exit(f"ERROR: no frames in {a.dir}/demo.dump")
    t = np.array([s for s, _ in frames]) * a.timestep
    ids = frames[-1][1]["id"].astype(int)
    types = dict(zip(ids, frames[-1][1]["type"].astype(int)))

    def series(col):
        out = {i: np.full(len(frames), np.nan) for i in ids}
        for k, (_, d) in enumerate(frames):
            for j, v in zip(d["id"].astype(int), d[col]):
                if j in out:
                    out[j][k] = v
        return out

    z, mean, centre, surface = series("z"), series("f_heat[1]"), series("f_heat[4]"), series("f_heat[5]")
    lo, hi = map(float, a.band.split(","))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    ax1.axhspan(lo, hi, color="orange", alpha=0.15, label="hot band (surface at 600 K)")
    vmin, vmax = 300, max(np.nanmax(v) for v in mean.values())
    for i in ids:
        sc = ax1.scatter(t, z[i], c=mean[i], cmap="inferno", vmin=vmin, vmax=vmax, s=6)
    fig.colorbar(sc, ax=ax1, label="particle mean temperature, K")
    ax1.set_xlabel("time, s")
    ax1.set_ylabel("height z, m")
    ax1.set_title("particles falling through the hot band")
    ax1.legend(loc="upper right", fontsize=8)
    names = {1: "cube-like, m = 6", 2: "elongated 2:1:1, m = 4"}
    colours = {1: "tab:blue", 2: "tab:red"}
    for ty in sorted(set(types.values())):
        members = [i for i in ids if types[i] == ty]
        for label, data, style in (("surface", surface, ":"), ("mean", mean, "-"), ("centre", centre, "--")):
            avg = np.nanmean(np.array([data[i] for i in members]), axis=0)
            ax2.plot(t, avg, style, color=colours[ty], label=f"{names.get(ty, ty)}: {label}")
    ax2.set_xlabel("time, s")
    ax2.set_ylabel("temperature, K (average over particles of a shape)")
    ax2.set_title("inside the particles: surface leads, centre lags")
    ax2.legend(fontsize=7)
    path = os.path.join(a.dir, "demo.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    main()
