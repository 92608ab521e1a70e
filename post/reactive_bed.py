#!/usr/bin/env python3
"""Reactive bed (liggghts_inputs/in.reactive_bed, docs/sources.md "Reactive bed"): runs the deck
resolved (lumped 0) and lumped (lumped 1) and plots the centre and surface temperatures of the
three hottest particles of each run against time, on a logarithmic axis of T - T0.

  /usr/bin/python3 post/reactive_bed.py --exe build/src_fix_ibd/liggghts/liggghts-ibd \
      [--work /tmp/reactive_bed] [--out docs/img/reactive_bed.png]
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import debian_python  # noqa: E402

debian_python.ensure()
import numpy as np  # noqa: E402
import lammps_dump  # noqa: E402

T0 = 500.0
DT = 1e-3  # DEM timestep of the deck, s


def run(exe, work, lumped):
    deck = os.path.join(HERE, "..", "liggghts_inputs", "in.reactive_bed")
    log = os.path.join(work, "log.reactive_bed_%d" % lumped)
    subprocess.run([exe, "-in", deck, "-var", "out", work, "-var", "lumped", str(lumped), "-log", log,
                    "-echo", "none"], check=True, stdout=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="1"), cwd=work)
    snaps = lammps_dump.read_dump(os.path.join(work, "reactive_bed_%d.dump" % lumped))
    t = np.array([s[0] * DT for s in snaps])
    cols = [lammps_dump.snapshot_columns(s) for s in snaps]
    ids = cols[0]["id"]
    centre = np.array([c["f_heat[4]"] for c in cols])   # (time, atom)
    surface = np.array([c["f_heat[5]"] for c in cols])
    return t, ids, centre, surface, log


def ledger(log):
    worst = 0.0
    header = None
    for line in open(log):
        w = line.split()
        if w and w[0] == "Step":
            header = w
        elif header and w and w[0].isdigit() and len(w) == len(header):
            worst = max(worst, abs(float(w[header.index("heat[6]")])))
        elif line.startswith("Loop time"):
            header = None
    return worst


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--exe", required=True)
    p.add_argument("--work", default="/tmp/reactive_bed")
    p.add_argument("--out", default=os.path.join(HERE, "..", "docs", "img", "reactive_bed.png"))
    a = p.parse_args()
    a.exe = os.path.abspath(a.exe)
    os.makedirs(a.work, exist_ok=True)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.6, 4.4))
    for lumped, style, name in ((0, "-", "resolved"), (1, "--", "lumped")):
        t, ids, centre, surface, log = run(a.exe, a.work, lumped)
        # the hottest at the end, or at ignition for a run that ran away
        end = min(len(t) - 1, int(np.argmax(centre.max(axis=1) > T0 + 200)) or len(t) - 1)
        hottest = np.argsort(centre[end])[::-1][:3]
        print("%s: ledger max |f_heat[6]| %.3g; hottest ids %s; final centre %s K, surface %s K" % (
            name, ledger(log), [int(ids[k]) for k in hottest],
            ["%.4g" % centre[-1, k] for k in hottest], ["%.4g" % surface[-1, k] for k in hottest]))
        for n, k in enumerate(hottest):
            ax.plot(t, np.maximum(centre[:, k] - T0, 1e-3), style, color="C%d" % (2 * lumped),
                    label="%s, centre" % name if n == 0 else None, lw=1.2)
            ax.plot(t, np.maximum(surface[:, k] - T0, 1e-3), style, color="C%d" % (2 * lumped + 1),
                    label="%s, surface" % name if n == 0 else None, lw=0.9)
    ax.set_yscale("log")
    ax.set_ylim(0.1, 1e5)
    ax.set_xlabel("time, s")
    ax.set_ylabel("T - T0, K  (T0 = gas = initial = 500 K)")
    ax.set_title("27 reactive superquadrics, Bi = 3, delta = 2.5: three hottest particles")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    fig.savefig(a.out, dpi=130)
    print("wrote", a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
