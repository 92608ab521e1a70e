#!/usr/bin/python3
"""A deck written for fix heat/gran runs with fix ibd/superquadric as its thermal fix line
(liggghts_inputs/in.heatgran_props, docs/liggghts.md "heat/gran's per-atom properties"):

  heatgran_props.py --exe E --deck D --work W

- both thermal fixes run the deck (dump f_Temp, f_heatFlux; set Temp mid-run; set heatSource);
- ibd: the dumped Temp / heatFlux equal the fix's own columns f_ID[5] / f_ID[6] bit for bit;
- right after `set region left property/atom Temp 400` every particle of the region is uniform at
  400 K (min = max = 400) and the others are untouched;
- the ledger closes to 1e-10 at every thermo row (f_ID[6]), with f_ID[11] booking the reset;
- apart (no contact), `heatSource` Q per particle raises stored heat by N Q t to 1e-10 and f_ID[12]
  books N Q t.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
import dumpcompare  # noqa: E402
from liggghts_io import deck_arguments, run_deck, thermo_rows  # noqa: E402


def snapshots(path):
    return [(step, cols, np.array(rows)) for step, cols, rows in dumpcompare.read_dump(path)]


def check_columns(work):
    ok = True
    for step, cols, a in snapshots(os.path.join(work, "props.dump")):
        same_t = np.array_equal(a[:, cols.index("f_Temp")], a[:, cols.index("f_heat[5]")])
        same_q = np.array_equal(a[:, cols.index("f_heatFlux")], a[:, cols.index("f_heat[6]")])
        ok = ok and same_t and same_q
    print("dumped Temp == f_heat[5], heatFlux == f_heat[6] in every snapshot: %s" % ok)
    return ok


def check_set(work, n):
    (_, cols, a), = snapshots(os.path.join(work, "after_set.dump"))[-1:]
    ids = a[:, 0].astype(int)
    # The region is x < L/2: the lattice columns whose centre (0.5 + column) s lies below n s / 2.
    left = (ids - 1) % n + 0.5 <= n / 2.0  # region block ... xhi includes its boundary
    lo, hi = a[:, cols.index("f_heat[2]")], a[:, cols.index("f_heat[3]")]
    uniform = bool(np.all(lo[left] == 400.0) and np.all(hi[left] == 400.0))
    others = bool(np.all(hi[~left] > lo[~left]))
    print("after set: %d particles uniform at 400 K: %s; %d others not uniform: %s"
          % (left.sum(), uniform, (~left).sum(), others))
    return uniform and others and left.sum() > 0


def check_ledger(log, tol=1e-10):
    rows = [r for r in thermo_rows(log) if "heat[6]" in r]
    worst = max(abs(r["heat[6]"]) for r in rows)
    print("ledger |imbalance| / largest term <= %.2e over %d rows (need %g)" % (worst, len(rows), tol))
    return worst <= tol and any(r["heat[11]"] != 0 for r in rows)


def check_source(a, work):
    """Particles apart, contact model none: stored heat rises by N Q t exactly."""
    deck = os.path.join(work, "in.props_apart")
    text = open(a.deck).read().replace("contact_model liggghts contact_area overlap", "")
    open(deck, "w").write(text)
    _, log = run_deck(a.exe, deck, os.path.join(work, "apart"), "apart",
                      variables=[("thermal", "ibd"), ("dR", "-0.2"), ("Q", "0.01")])
    rows = [r for r in thermo_rows(log) if "heat[12]" in r]
    n, q, steps, dt = 27, 0.01, 500, 1e-3
    start = [r for r in rows if r["Step"] == 2 * steps][-1]
    end = [r for r in rows if r["Step"] == 3 * steps][-1]
    expected = n * q * steps * dt
    got = end["heat"] - start["heat"]
    rel = abs(got - expected) / expected
    booked = abs(end["heat[12]"] - expected) / expected
    print("heatSource apart: stored heat +%.15g J, N Q t = %.15g J (rel %.1e); f_heat[12] rel %.1e (need 1e-10)"
          % (got, expected, rel, booked))
    return rel <= 1e-10 and booked <= 1e-10 and check_ledger(log)


def main():
    p = deck_arguments()
    a = p.parse_args()
    run_deck(a.exe, a.deck, os.path.join(a.work, "heatgran"), "heatgran", variables=[("thermal", "heatgran")])
    ibd = os.path.join(a.work, "ibd")
    _, log = run_deck(a.exe, a.deck, ibd, "ibd", variables=[("thermal", "ibd")])
    ok = check_columns(ibd)
    ok = check_set(ibd, 3) and ok
    ok = check_ledger(log) and ok
    ok = check_source(a, a.work) and ok
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
