#!/usr/bin/python3
"""The main deck (liggghts_inputs/in.demo_heated_bed) under several heating schemes and grids.

  run_demo_schemes.py --exe liggghts-ibd --work DIR [--grids 8 12 16 24]
                      [--schemes implicit implicit-be trbdf2 rkl2 auto] [--nsettle N] [--nheat N]

Each run must end with exit status 0 at its last step, with heat entering from the floor
(f_heat[2] > 0) and the fix's ledger closed: max |f_heat[6]| (imbalance / largest term) over the
thermo rows <= --tol (1e-10). Prints one line per run and PASS/FAIL; exit status 1 on any FAIL.
The deck is run as run_demo.sh runs it (from liggghts_inputs/, -var out, -log), with
OMP_NUM_THREADS as set by the caller (default 1).
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
from liggghts_io import log_errors, run_deck, thermo_rows  # noqa: E402

DECKS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "liggghts_inputs")


def run(a, grid, scheme):
    work = os.path.join(a.work, "grid%d_%s" % (grid, scheme))
    variables = [("grid", grid), ("scheme", scheme), ("nsettle", a.nsettle), ("nheat", a.nheat)]
    start = time.time()
    rc, log = run_deck(a.exe, "in.demo_heated_bed", work, "demo", variables=variables, check=False,
                       cwd=DECKS, threads=os.environ.get("OMP_NUM_THREADS", "1"))
    wall = time.time() - start
    errors = log_errors(log)
    rows = thermo_rows(log) if os.path.exists(log) else []
    last_step = rows[-1]["Step"] if rows else -1
    heating = [r for r in rows if r["Step"] >= a.nsettle]
    worst = max((abs(r["heat[6]"]) for r in heating), default=float("nan"))
    heat_in = heating[-1]["heat[2]"] if heating else float("nan")
    fails = []
    if rc != 0 or errors:
        fails.append("exit %d %s" % (rc, errors[0] if errors else ""))
    if last_step != a.nsettle + a.nheat:
        fails.append("ended at step %d, not %d" % (last_step, a.nsettle + a.nheat))
    if not worst <= a.tol:
        fails.append("ledger |f_heat[6]| = %.3g > %g" % (worst, a.tol))
    if not heat_in > 0:
        fails.append("no heat entered (f_heat[2] = %s)" % heat_in)
    print("grid %2d %-12s %s: steps %d, max |imbalance|/scale %.3g, heat in %.6g J, %.0f s%s"
          % (grid, scheme, "PASS" if not fails else "FAIL", last_step, worst, heat_in, wall,
             "" if not fails else " -- " + "; ".join(fails)), flush=True)
    return not fails


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--exe", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--grids", type=int, nargs="+", default=[8, 12, 16, 24])
    p.add_argument("--schemes", nargs="+", default=["implicit", "implicit-be", "trbdf2", "rkl2", "auto"])
    p.add_argument("--nsettle", type=int, default=40000)
    p.add_argument("--nheat", type=int, default=1500)
    p.add_argument("--tol", type=float, default=1e-10)
    a = p.parse_args()
    a.exe = os.path.abspath(a.exe)
    a.work = os.path.abspath(a.work)
    ok = all([run(a, g, s) for g in a.grids for s in a.schemes])
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
