#!/usr/bin/python3
"""The timing breakdown of fix ibd/superquadric (docs/performance.md, "Where the fix's time goes"):

  timing_breakdown.py --exe E --deck liggghts_inputs/in.poured_bed_2000 --work W [--np 1 2]

A small poured bed (60 particles, grid 8, contacts, convection, VTK fields, a thermo column of the
fix) on each rank count: the log holds one table per run with every section, the thermal step count
of the run, sections that add up to the fix total within 5 %, and a fix total below LIGGGHTS' loop
time; the sections that ran (contact search, contact models, solve, statistics, output) are > 0.
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "post"))
import timing_chart  # noqa: E402
from liggghts_io import deck_arguments, run_deck  # noqa: E402

STEPS, EVERY = 1200, 20


def run(exe, deck, work, np_):
    econ = "vtk_every 600 vtk_prefix %s" % os.path.join(work, "fields_np%d" % np_)
    variables = [("n", "60"), ("grid", "8"), ("every", str(EVERY)), ("nsteps", str(STEPS)),
                 ("thermo_every", "300"), ("thermo_extra", "f_heat[1]"), ("econ", econ)]
    return run_deck(exe, os.path.basename(deck), work, "timing_np%d" % np_, np_, variables,
                    cwd=os.path.dirname(deck))[1]


def check(log, np_):
    ok = True
    tables = timing_chart.parse_log(log)
    if len(tables) != 1:
        print("FAIL: np %d: %d timing tables in %s (one run: need 1)" % (np_, len(tables), log))
        return False
    t = tables[0]
    missing = [s for s in timing_chart.SECTIONS + ["Fix total"] if s not in t["rows"]]
    if missing:
        print("FAIL: np %d: sections missing: %s" % (np_, ", ".join(missing)))
        return False
    gap = timing_chart.closure(t)
    total = t["rows"]["Fix total"][1]
    print("np %d: %d thermal steps on %d procs, fix total %.4g s, loop %.4g s, sections add up within %.2g"
          % (np_, t["thermal_steps"], t["procs"], total, t["loop_s"] or -1, gap))
    for s in timing_chart.SECTIONS:
        mn, avg, mx, pct = t["rows"][s]
        print("  %-15s min %.4g avg %.4g max %.4g (%.1f %%)" % (s, mn, avg, mx, pct))
        if not (mn <= avg <= mx):
            print("FAIL: %s: min <= avg <= max does not hold" % s)
            ok = False
    if t["thermal_steps"] != STEPS // EVERY or t["procs"] != np_:
        print("FAIL: the header says %d thermal steps on %d procs (need %d on %d)"
              % (t["thermal_steps"], t["procs"], STEPS // EVERY, np_))
        ok = False
    if gap > 0.05:
        print("FAIL: the sections differ from the fix total by %.3g (need <= 0.05)" % gap)
        ok = False
    if t["loop_s"] is None or not (total <= t["loop_s"]):
        print("FAIL: the fix total %.4g s is not within the LIGGGHTS loop time %s" % (total, t["loop_s"]))
        ok = False
    for s in ("Contact search", "Contact models", "Solve", "Statistics", "Output"):
        if not t["rows"][s][2] > 0:
            print("FAIL: section %s booked nothing on any rank" % s)
            ok = False
    return ok


def main():
    p = deck_arguments()
    p.add_argument("--np", type=int, nargs="+", default=[1])
    a = p.parse_args()
    ok = all([check(run(a.exe, os.path.abspath(a.deck), a.work, n), n) for n in a.np])
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
