#!/usr/bin/env python3
"""The report's three scenes (its Figs. 2-4, diffusivity 1) as central-slice images.

Runs ibd-solo once per scene, writing the slice z = 0 at four times, and renders one PNG with a
row per scene. Usage:
    post/report_scenes.py --solo build/src_fix_ibd/ibd-solo [--grid 16] [--out out/scenes]
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import debian_python  # noqa: E402

debian_python.ensure()
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

SCENES = [
    ("Fig. 2: sphere m=2, T0=1, Dirichlet 0 on the whole surface",
     ["--shape", "1,1,1,2", "--init", "1", "--bc", "all:dirichlet:0"], [0.005, 0.03, 0.08, 0.15]),
    ("Fig. 3: blocky m=6, T0=0, Dirichlet 1 on +x/-x, adiabatic elsewhere",
     ["--shape", "1,1,1,6", "--init", "0", "--bc", "+x:dirichlet:1", "--bc", "-x:dirichlet:1"],
     [0.01, 0.05, 0.2, 0.8]),
    ("Fig. 4: m=4, a=b=2, c=1, T0=0, Dirichlet 1 at the corners, adiabatic elsewhere",
     ["--shape", "2,2,1,4", "--init", "0", "--bc", "corners:dirichlet:1"], [0.02, 0.2, 1.0, 3.0]),
]


def run_scene(solo, grid, scheme, args, times, prefix):
    cmd = [solo, "--grid", str(grid), "--t-end", str(times[-1]), "--scheme", scheme,
           "--slice", prefix + "_%d.json", "--slice-times", ",".join(map(str, times)), "--json"] + args
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    summary = json.loads(out.strip().splitlines()[-1])
    slices = []
    for i in range(len(times)):
        with open(f"{prefix}_{i}.json") as f:
            slices.append(json.load(f))
    return summary, slices


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--solo", default="build/src_fix_ibd/ibd-solo")
    ap.add_argument("--grid", type=int, default=16)
    ap.add_argument("--scheme", default="euler-fct")
    ap.add_argument("--out", default="out/scenes")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    fig = plt.figure(figsize=(13, 3.4 * len(SCENES)), constrained_layout=True)
    rows = fig.subfigures(len(SCENES), 1)
    for row, (title, args, times) in enumerate(SCENES):
        summary, slices = run_scene(a.solo, a.grid, a.scheme, args, times, os.path.join(a.out, f"scene{row + 2}"))
        print(f"{title}: min {summary['min_T']:.3g} max {summary['max_T']:.3g} "
              f"steps {summary['steps']} wall {summary['wall_s']:.2f}s")
        axes = rows[row].subplots(1, len(slices))
        for ax, s in zip(axes, slices):
            mesh = ax.pcolormesh(np.array(s["X"]), np.array(s["Y"]), np.array(s["T"]),
                                 cmap="inferno", vmin=0, vmax=1, shading="flat")
            ax.set_aspect("equal")
            ax.set_title(f"t = {s['time']:g}", fontsize=9)
            ax.set_xticks([])
            ax.set_yticks([])
        rows[row].suptitle(f"{title} (grid {a.grid}, {a.scheme})", fontsize=10)
        rows[row].colorbar(mesh, ax=list(axes), shrink=0.85, label="T")
    path = os.path.join(a.out, "report_scenes.png")
    fig.savefig(path, dpi=110)
    print("wrote", path)


if __name__ == "__main__":
    main()
