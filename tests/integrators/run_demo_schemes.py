#!/usr/bin/python3
"""The main deck (liggghts_inputs/in.demo_heated_bed) under several heating schemes and grids.

  run_demo_schemes.py --exe liggghts-ibd --work DIR [--grids 8 12 16 24]
                      [--schemes implicit implicit-be trbdf2 rkl2 auto] [--nsettle N] [--nheat N]
                      [--settle-without-fix] [--model slab_pointsource|liggghts] [--expect-bound]

Each run must end with exit status 0 at its last step, with heat entering from the floor
(f_heat[2] > 0) and the fix's ledger closed: max |f_heat[6]| (imbalance / largest term) over the
thermo rows <= --tol (1e-10). Prints one line per run and PASS/FAIL; exit status 1 on any FAIL.
The deck is run as run_demo.sh runs it (from liggghts_inputs/, -var out, -log), with
OMP_NUM_THREADS as set by the caller (default 1). --settle-without-fix runs a copy of the deck
whose settling run has no ibd/superquadric fix: that fix only holds every particle at 300 K and
never touches the mechanics, and the heating run defines its own, so the heating run is the same
while the settling costs only the DEM.
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
from liggghts_io import log_errors, run_deck, thermo_rows  # noqa: E402

DECKS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "liggghts_inputs")


def deck_without_settling_fix(work):
    """A copy of the main deck (in `work`, run from DECKS) whose settling run has no thermal fix."""
    text = open(os.path.join(DECKS, "in.demo_heated_bed")).read()
    first = text.index("fix heat all ibd/superquadric")
    settle = text.index("\nrun             ${nsettle}", first)
    thermo = text.index("thermo_style", first)
    style = text[thermo:text.index("\n", thermo)]  # the thermo columns, kept for the heating run
    heating_thermo = text.index("\nthermo ", settle)
    text = (text[:first] + "thermo_style    custom step atoms ke\nthermo          5000" +
            text[settle:heating_thermo] + "\n" + style + text[heating_thermo:])
    text = text.replace("unfix           heat\n", "", 1)
    assert thermo < settle and text.count("ibd/superquadric") == 1, "unexpected layout of in.demo_heated_bed"
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "in.demo_heated_bed_no_settling_fix")
    open(path, "w").write(text)
    return path


def run(a, grid, scheme):
    work = os.path.join(a.work, "grid%d_%s" % (grid, scheme))
    variables = [("grid", grid), ("scheme", scheme), ("nsettle", a.nsettle), ("nheat", a.nheat)]
    if a.model:
        variables.append(("model", a.model))
    deck = deck_without_settling_fix(work) if a.settle_without_fix else "in.demo_heated_bed"
    start = time.time()
    rc, log = run_deck(a.exe, deck, work, "demo", variables=variables, check=False,
                       cwd=DECKS, threads=os.environ.get("OMP_NUM_THREADS", "1"))
    wall = time.time() - start
    errors = log_errors(log)
    rows = thermo_rows(log) if os.path.exists(log) else []
    last_step = rows[-1]["Step"] if rows else -1
    heating = [r for r in rows if r["Step"] >= a.nsettle and "heat[6]" in r]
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
    # The fix says at the end of a run how often the contact exchange bound limited the rate.
    bound = [l for l in open(log, errors="replace")] if os.path.exists(log) else []
    bound = [l.strip() for l in bound if "contact exchange bound limited" in l]
    if bound:
        print("  " + bound[-1][:160])
    if a.expect_bound and not bound:
        fails.append("no contact exchange bound line in the log")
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
    p.add_argument("--settle-without-fix", action="store_true")
    p.add_argument("--expect-bound", action="store_true",
                   help="require the fix's end-of-run line on the contact exchange bound")
    p.add_argument("--model", help="contact_model of the deck (default: the deck's, slab_pointsource)")
    a = p.parse_args()
    a.exe = os.path.abspath(a.exe)
    a.work = os.path.abspath(a.work)
    ok = all([run(a, g, s) for g in a.grids for s in a.schemes])
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
