#!/usr/bin/python3
"""Scaling evidence: ns per particle-step from 10^3 to 5x10^4 particles at
grid 32 in float, (a) the CPU pool engine through ibd-bench with 1 and 2 threads, (b) the LIGGGHTS
fix through liggghts_inputs/in.scaling on 1 rank and under mpirun -np 2 (one thread per rank).

Writes OUT/scaling.csv (source, particles, workers, ns_per_particle_step, seconds, ...) and
OUT/scaling.png; prints the spread of each curve (max / min - 1).

usage: /usr/bin/python3 post/scaling.py [--build DIR] [--out DIR] [--quick] [--repeat R] [--replot CSV]
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import debian_python  # noqa: E402
from liggghts_io import run_deck, thermo_rows  # noqa: E402

debian_python.ensure()

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
COUNTS = [1000, 2000, 5000, 10000, 20000, 50000]
LATTICE = {1000: 10, 2000: 13, 5000: 17, 10000: 22, 20000: 27, 50000: 37}  # n^3 ~ count


BENCH_STEPS = 4  # the same number of sub-steps at every size: per-advance costs do not bias
FIX_STEPS = 3    # thermal steps (one sub-step each) of the timed run of in.scaling


def bench(exe, count, threads, steps):
    cmd = [exe, "--particles", str(count), "--grid", "32", "--precision", "float",
           "--threads", str(threads), "--steps", str(steps), "--copy-mib", "64"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    d = json.loads(out.strip().splitlines()[-1])
    return {"source": "ibd-bench", "particles": count, "workers": threads,
            "ns_per_particle_step": d["ns_per_particle_step"], "seconds": d["seconds"],
            "steps": d["steps"], "bytes_per_particle": d["bytes_per_particle"]}


def fix_run(exe, count, ranks, steps, work):
    """One timed run of in.scaling (n^3 particles, one thread per rank): the LIGGGHTS loop time
    and f_heat[10] (bytes per particle) of its last thermo row."""
    decks = os.path.join(ROOT, "liggghts_inputs")
    _, log = run_deck(os.path.abspath(exe), os.path.join(decks, "in.scaling"), work, "%d.%d" % (count, ranks), ranks,
                      [("n", LATTICE[count]), ("nsteps", steps)], cwd=decks)
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms",
                       open(log, errors="replace").read())
    secs, nsteps, atoms = float(loops[-1][0]), int(loops[-1][1]), int(loops[-1][2])
    return {"source": "fix", "particles": atoms, "workers": ranks,
            "ns_per_particle_step": secs * 1e9 / (atoms * nsteps), "seconds": secs,
            "steps": nsteps, "bytes_per_particle": thermo_rows(log)[-1].get("heat[10]", 0.0)}


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    styles = {("ibd-bench", 1): ("C0", "o", "pool engine, 1 thread"),
              ("ibd-bench", 2): ("C0", "s", "pool engine, 2 threads"),
              ("fix", 1): ("C1", "o", "fix, 1 rank"),
              ("fix", 2): ("C1", "s", "fix, mpirun -np 2")}
    for key, (color, marker, label) in styles.items():
        pts = sorted((r["particles"], r["ns_per_particle_step"]) for r in rows
                     if (r["source"], int(r["workers"])) == key)
        if pts:
            ax.plot([p[0] for p in pts], [p[1] / 1e3 for p in pts], marker=marker, color=color,
                    ls="-" if key[1] == 1 else "--", label=label)
    ax.set_xscale("log")
    ax.set_xlabel("particles (grid 32^3, float)")
    ax.set_ylabel("wall time per particle-step (us)")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend()
    ax.set_title("Time per particle-step against bed size")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def spreads(rows):
    out = {}
    for r in rows:
        out.setdefault((r["source"], int(r["workers"])), []).append(float(r["ns_per_particle_step"]))
    return {k: max(v) / min(v) - 1 for k, v in out.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(HERE, "out"))
    ap.add_argument("--quick", action="store_true", help="1000 and 2000 particles only")
    ap.add_argument("--replot", help="plot an existing CSV")
    ap.add_argument("--repeat", type=int, default=2, help="runs per point, the fastest is kept")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.replot:
        with open(a.replot) as f:
            rows = list(csv.DictReader(f))
    else:
        counts = COUNTS[:2] if a.quick else COUNTS
        bench_exe = os.path.join(a.build, "src_fix_ibd", "ibd-bench")
        fix_exe = os.path.join(a.build, "src_fix_ibd", "liggghts", "liggghts-ibd")
        rows = []
        with tempfile.TemporaryDirectory() as work:
            for count in counts:
                for workers in (1, 2):
                    for run in (lambda: bench(bench_exe, count, workers, BENCH_STEPS),
                                lambda: fix_run(fix_exe, count, workers, FIX_STEPS, work)):
                        # best of --repeat: the machine is shared, the minimum is the code's time
                        rows.append(min((run() for _ in range(a.repeat)),
                                        key=lambda r: r["ns_per_particle_step"]))
                        print(rows[-1], flush=True)
        with open(os.path.join(a.out, "scaling.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    plot(rows, os.path.join(a.out, "scaling.png"))
    for (src, workers), s in sorted(spreads(rows).items()):
        print(f"{src} workers {workers}: spread max/min - 1 = {s:.3f}")


if __name__ == "__main__":
    main()
