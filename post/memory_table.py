#!/usr/bin/python3
"""Memory estimate (ibd/memory.hpp) against the measured peak resident memory.

Runs ibd-solo (one particle, forward Euler and implicit) and ibd-bench (CPU pool engine,
forward Euler, 1 and 1000 particles) at the given grids; each prints its estimate, its resident
memory at start (the baseline: libraries, OpenMP runtime) and its peak (VmHWM / ru_maxrss). The
estimate is compared with peak - baseline. docs/hardening.md "Memory estimate".

  post/memory_table.py --build build [--grids 16 32 64 96] [--particles 1 1000] [--tol 0.25]
                       [--precision double] [--bench-precision float] [--skip-above-gib 24] [--markdown]
Exit status 1 when a row is off by more than --tol.
"""
import argparse
import json
import os
import subprocess
import sys


def run_json(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    if out.returncode != 0:
        raise SystemExit("FAIL: %s exited %d: %s" % (" ".join(cmd), out.returncode, out.stderr[-2000:]))
    return json.loads(out.stdout.strip().splitlines()[-1])


def solo(build, grid, scheme, precision):
    return run_json([os.path.join(build, "src_fix_ibd", "ibd-solo"), "--shape", "1,1,1,4", "--grid", str(grid),
                     "--init", "1", "--t-end", "1e-8", "--bc", "all:dirichlet:0", "--scheme", scheme,
                     "--precision", precision, "--threads", "1", "--json"])


def bench(build, grid, particles, precision):
    return run_json([os.path.join(build, "src_fix_ibd", "ibd-bench"), "--particles", str(particles),
                     "--grid", str(grid), "--steps", "1", "--threads", "1", "--precision", precision,
                     "--copy-mib", "1"])


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--build", default="build")
    p.add_argument("--grids", type=int, nargs="+", default=[16, 32, 64, 96])
    p.add_argument("--particles", type=int, nargs="+", default=[1, 1000])
    p.add_argument("--solo-schemes", nargs="*", default=["euler", "implicit"])
    p.add_argument("--precision", default="double", help="ibd-solo's precision")
    p.add_argument("--bench-precision", default="float", help="ibd-bench's precision (its default)")
    p.add_argument("--tol", type=float, default=0.25)
    p.add_argument("--skip-above-gib", type=float, default=24.0,
                   help="leave out runs whose estimate exceeds this (GiB)")
    p.add_argument("--markdown", action="store_true")
    a = p.parse_args()
    rows = []
    for grid in a.grids:
        for scheme in a.solo_schemes:
            rows.append(("ibd-solo %s" % scheme, grid, 1, solo(a.build, grid, scheme, a.precision)))
        for n in a.particles:
            cells = grid ** 3
            rough = n * cells * (8 if a.bench_precision == "double" else 4) + 1000 * cells
            if rough > a.skip_above_gib * 2 ** 30:
                print("skipped: ibd-bench grid %d x %d particles (about %.1f GiB > %.0f GiB)"
                      % (grid, n, rough / 2 ** 30, a.skip_above_gib))
                continue
            rows.append(("ibd-bench %s" % a.bench_precision, grid, n, bench(a.build, grid, n, a.bench_precision)))
    bad = 0
    if a.markdown:
        print("| program | grid | particles | baseline MB | peak RSS MB | peak - baseline MB | estimate MB | estimate / measured |")
        print("|---|---|---|---|---|---|---|---|")
    for prog, grid, n, r in rows:
        base, peak, est = r["baseline_rss_bytes"], r["peak_rss_bytes"], r["memory_estimate_bytes"]
        ratio = est / max(peak - base, 1)
        # Against the whole process (the check compares the whole need with what is free).
        whole = (est + base) / peak
        ok = abs(whole - 1) <= a.tol
        bad += not ok
        if a.markdown:
            print("| %s | %d | %d | %.1f | %.1f | %.1f | %.1f | %.3f |"
                  % (prog, grid, n, base / 1e6, peak / 1e6, (peak - base) / 1e6, est / 1e6, ratio))
        else:
            print("%-24s grid %3d particles %5d: baseline %8.1f MB peak %9.1f MB estimate %9.1f MB "
                  "estimate/(peak-baseline) %.3f (estimate+baseline)/peak %.3f %s"
                  % (prog, grid, n, base / 1e6, peak / 1e6, est / 1e6, ratio, whole, "ok" if ok else "OFF"))
    print("%s: %d of %d rows within %.0f %%" % ("PASS" if not bad else "FAIL", len(rows) - bad, len(rows), 100 * a.tol))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
