#!/usr/bin/python3
"""Runs the contact-heat decks for the ctests of tests/contacts and checks their numbers.

  run_contacts.py static   --exe E --deck D --work W --aR 0.05 0.1 0.2 [--tol 0.25]
  run_contacts.py convergence --exe E --deck D --work W --aR 0.05 0.1 0.2 --grids 8 16 24
                           [--tau 0.03 0.3 1.0] [--reference J] [--tol 0.05] [--coarse-tol 0.10]
                           [--change-tol 0.03]   (static pair on several grids against the
                           axisymmetric reference of post/contact_reference.py)
  run_contacts.py ranks    --exe E --deck D --work W --np 1 2 4 [--tol 1e-12] [--var name=value ...]
  run_contacts.py energy   --exe E --deck D --work W --np N [--tol 1e-10] [--var name=value ...]
  run_contacts.py heatgran --exe E --deck D --ref-deck H --work W [--tol 0.02] [--var ...]
  run_contacts.py none     --exe E --deck D --work W   (deck with contacts; default vs contact_model none)
  run_contacts.py restart  --exe E --deck D --work W [--np N (ranks writing the restart)]
  run_contacts.py chain    --exe E --deck D --work W [--tol 0.01] [--var ...]  (hot/cold walls)
  run_contacts.py floor    --exe E --deck D --work W   (bed heated from the floor, + post plot)
Reuses post/liggghts_io.py (run_deck: -log, OMP_NUM_THREADS=1, mpirun flags) and tests/liggghts/dumpcompare.py.
"""
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "liggghts"))
import dumpcompare  # noqa: E402
from liggghts_io import deck_arguments, deck_constants, run_deck, thermo_rows  # noqa: E402  (post/, on the path through dumpcompare)


def variables(a):
    return [v.split("=", 1) for v in a.var]


def column(snapshot, name):
    """{id: value} of one dump snapshot."""
    _, cols, rows = snapshot
    k = cols.index(name)
    return {int(r[cols.index("id")]): r[k] for r in rows}


def check_ledger(log, tol, key="heat", closed=True):
    """Stored heat constant (closed adiabatic group): worst relative drift over thermo rows;
    with walls (closed=False) only the ledger imbalance f_heat[6]."""
    rows = [r for r in thermo_rows(log) if r.get("Atoms", 1) > 0]
    e0 = rows[0][key]
    drift = max(abs(r[key] - e0) / abs(e0) for r in rows)
    imbalance = max(abs(r.get("heat[6]", 0.0)) for r in rows)
    print("stored heat %.17g J, max relative drift %.3g over %d rows, max |imbalance| %.3g"
          % (e0, drift, len(rows), imbalance))
    return (drift <= tol or not closed) and imbalance <= tol


def case_static(a):
    """Two spheres at rest: Q / (2 k a dT) (Batchelor & O'Brien) at the end of the run."""
    k, radius = two_sphere_constants(a.deck)
    ok = True
    for ar in a.aR:
        work = os.path.join(a.work, "aR%s" % ar)
        _, log = run_deck(a.exe, a.deck, work, "two", 1, [("aR", str(ar))] + variables(a))
        snap = dumpcompare.read_dump(os.path.join(work, "two_spheres.dump"))[-1]
        t, q = column(snap, "f_heat[1]"), column(snap, "f_heat[6]")
        dT = t[1] - t[2]
        ratio, pair = pair_ratio(snap, ar, k, radius)
        good = abs(ratio - 1) <= a.tol and pair <= 1e-12 and check_ledger(log, 1e-10)
        print("a/R = %s: Q1 = %.6g W, Q2 = %.6g W (|Q1+Q2|/|Q1| %.2g), dT = %.4f K, "
              "Q / (2 k a dT) = %.4f  %s" % (ar, q[1], q[2], pair, dT, ratio, "ok" if good else "FAIL"))
        ok = ok and good
    return ok


def two_sphere_constants(deck):
    """Conductivity and radius of the two-sphere deck, from the deck."""
    c = deck_constants(deck)
    return c["thermalConductivity"][0], c["R"]


def pair_ratio(snap, ar, k, radius):
    """Q / (2 k a dT) of the two-sphere deck (dT: difference of the two mean temperatures) and
    the pairwise imbalance |Q1 + Q2| / |Q1|."""
    t, q = column(snap, "f_heat[1]"), column(snap, "f_heat[6]")
    return -q[1] / (2 * k * ar * radius * (t[1] - t[2])), abs(q[1] + q[2]) / abs(q[1])


def case_convergence(a):
    """Two spheres at rest on grids a.grids: Q / (2 k a dT) at alpha t / R^2 = a.tau against the
    reference (within a.coarse_tol below grid 16, a.tol from 16 on), and its largest change
    across the grids >= 16 within a.change_tol. One run per a/R and grid (dumps every 50 steps
    of 1e-4 s: alpha t / R^2 = 0.01 per dump, alpha = 2e-6 m^2/s, R = 1 mm)."""
    ref = json.load(open(a.reference))["results"]
    steps = {tau: int(round(tau * 5000)) for tau in a.tau}
    ok, table = True, {}
    for ar in a.aR:
        for grid in a.grids:
            work = os.path.join(a.work, "aR%s_grid%d" % (ar, grid))
            _, log = run_deck(a.exe, a.deck, work, "two", 1, [("aR", str(ar)), ("grid", str(grid)),
                              ("nsteps", str(max(steps.values()))), ("dumpevery", "50")] + variables(a))
            snaps = {s[0]: s for s in dumpcompare.read_dump(os.path.join(work, "two_spheres.dump"))}
            ok = check_ledger(log, 1e-10) and ok
            for tau in a.tau:
                ratio, pair = pair_ratio(snaps[steps[tau]], ar, *two_sphere_constants(a.deck))
                table[(ar, tau, grid)] = ratio
                ok = ok and pair <= 1e-12
    for ar in a.aR:
        for tau in a.tau:
            exact = ref["%g" % ar]["%g" % tau]["extrapolated"]
            cells = []
            for grid in a.grids:
                err = table[(ar, tau, grid)] / exact - 1
                good = abs(err) <= (a.tol if grid >= 16 else a.coarse_tol)
                ok = ok and good
                cells.append("grid %d %.4f (%+.1f %%%s)" % (grid, table[(ar, tau, grid)], 100 * err, "" if good else " FAIL"))
            fine = [table[(ar, tau, g)] for g in a.grids if g >= 16]
            change = (max(fine) - min(fine)) / min(fine) if len(fine) > 1 else 0.0
            ok = ok and change <= a.change_tol
            print("a/R = %-4g alpha t/R^2 = %-4g reference %.4f: %s; change over grids >= 16: %.1f %%%s" % (
                ar, tau, exact, ", ".join(cells), 100 * change, "" if change <= a.change_tol else " FAIL"))
    return ok


def case_ranks(a):
    """Per-atom values under mpirun -np 2, 4 against np 1, and the ledger of each."""
    ok, ref = True, None
    for np_ in a.np:
        work = os.path.join(a.work, "np%d" % np_)
        _, log = run_deck(a.exe, a.deck, work, "np%d" % np_, np_, variables(a))
        dump = os.path.join(work, a.dump)
        ok = check_ledger(log, 1e-10, closed=not a.open) and ok
        if ref is None:
            ref = dump
            snaps = dumpcompare.read_dump(dump)
            t0, t1 = column(snaps[0], "f_heat[1]"), column(snaps[-1], "f_heat[1]")
            moved = max(abs(t1[i] - t0[i]) for i in t0)
            print("np %d: %d atoms, largest mean-temperature change %.4g K" % (np_, len(t0), moved))
            ok = ok and moved > 1.0
            continue
        rc = dumpcompare.main([dump, ref, "--default-tol", "%g" % a.tol])
        print("np %d vs np %d: %s" % (np_, a.np[0], "match" if rc == 0 else "MISMATCH"))
        ok = ok and rc == 0
    return ok


def case_energy(a):
    _, log = run_deck(a.exe, a.deck, a.work, "energy", a.np[0], variables(a))
    rows = thermo_rows(log)
    spread0 = rows[1]["cT"] - rows[1]["cTmin"]
    spread1 = rows[-1]["cT"] - rows[-1]["cTmin"]
    print("np %d: hottest-coldest particle %.6g K after insertion, %.6g K at the end"
          % (a.np[0], spread0, spread1))
    return check_ledger(log, a.tol) and spread1 < spread0


def case_discharge(a):
    """Particles inserted and lost while exchanging heat: the ledger imbalance stays <= tol."""
    _, log = run_deck(a.exe, a.deck, a.work, "discharge", a.np[0], variables(a))
    rows = thermo_rows(log)
    atoms = [r["Atoms"] for r in rows]
    removed = rows[-1]["heat[3]"]
    imbalance = max(abs(r["heat[6]"]) for r in rows)
    # Heat really crossed contacts: particles whose mean temperature left 300 K / 400 K.
    mixed = sum(1 for snap in dumpcompare.read_dump(os.path.join(a.work, "discharge.dump"))
                for t in column(snap, "f_heat[1]").values() if 300.01 < t < 399.99)
    print("np %d: atoms %s; removed %.6g J; max |relative imbalance| %.3g; %d particle-snapshots "
          "between 300 and 400 K" % (a.np[0], atoms, removed, imbalance, mixed))
    return imbalance <= a.tol and removed > 0 and max(atoms) > atoms[-1] and mixed > 0


def case_heatgran(a):
    """contact_model liggghts (resolved, small Biot) against fix heat/gran (lumped)."""
    _, _ = run_deck(a.exe, a.ref_deck, os.path.join(a.work, "heatgran"), "heatgran", 1, variables(a))
    _, log = run_deck(a.exe, a.deck, os.path.join(a.work, "ibd"), "ibd", 1,
                      variables(a) + [("model", "liggghts"), ("area", "overlap"), ("scheme", "implicit")])
    ref = dumpcompare.read_dump(os.path.join(a.work, "heatgran", "heatgran.dump"))
    new = dumpcompare.read_dump(os.path.join(a.work, "ibd", "lattice.dump"))
    t0 = column(ref[0], "f_Temp")
    spread = max(t0.values()) - min(t0.values())
    ok = check_ledger(log, 1e-10) and len(ref) == len(new)
    for r, n in zip(ref, new):
        tr, tn = column(r, "f_Temp"), column(n, "f_heat[1]")
        worst = max(abs(tn[i] - tr[i]) / abs(tr[i] - 0.0) for i in tr)
        worst_spread = max(abs(tn[i] - tr[i]) for i in tr) / spread
        change = max(abs(tr[i] - t0[i]) for i in tr) / spread
        print("step %d: max |T_ibd - T_heatgran| / T = %.3g, / initial spread = %.3g; "
              "largest change since start = %.3g of the spread" % (r[0], worst, worst_spread, change))
        ok = ok and worst_spread <= a.tol
    return ok and change > 0.2


def with_none(deck, work):
    """A copy of `deck` whose ibd/superquadric fix says contact_model none explicitly."""
    text = open(deck).read()
    text, n = re.subn(r"(ibd/superquadric )", r"\1contact_model none ", text, count=1)
    assert n == 1, "no ibd/superquadric fix in " + deck
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "in.none")
    open(path, "w").write(text)
    return path


def case_none(a):
    """contact_model none (explicit) gives the default (no contact code at all) bit for bit."""
    d_def = os.path.join(a.work, "default")
    d_none = os.path.join(a.work, "none")
    run_deck(a.exe, a.deck, d_def, "default", 1, variables(a))
    run_deck(a.exe, with_none(a.deck, d_none), d_none, "none", 1, variables(a))
    rc = dumpcompare.main([os.path.join(d_none, a.dump), os.path.join(d_def, a.dump), "--default-tol", "0"])
    return rc == 0


def case_restart(a):
    """Run N + write_restart (np N) + read_restart + run N equals run 2N bit for bit."""
    run_deck(a.exe, a.deck, a.work, "full", 1, variables(a) + [("phase", "full")])
    run_deck(a.exe, a.deck, a.work, "first", a.np[0], variables(a) + [("phase", "first")])
    run_deck(a.exe, a.deck, a.work, "second", 1, variables(a) + [("phase", "second")])
    full = dumpcompare.read_dump(os.path.join(a.work, "restart_full.dump"))
    second = dumpcompare.read_dump(os.path.join(a.work, "restart_second.dump"))
    fails = dumpcompare.compare(second, full, {}, (0.0, 0.0), last=True)
    print("\n".join(fails[:10]) or "step %d: %d atoms x %d columns equal bit for bit"
          % (full[-1][0], len(full[-1][2]), len(full[-1][1])))
    # Without the contact records the ages would restart: check the run is sensitive to that.
    t_mid, t_end = column(full[1], "f_heat[1]"), column(full[-1], "f_heat[1]")
    moved = max(abs(t_end[i] - t_mid[i]) for i in t_mid)
    print("largest change of a mean temperature in the second half: %.4g K" % moved)
    return not fails and moved > 0.1


def case_chain(a):
    """Chain between a 400 K and a 300 K wall: equal temperature steps between neighbours."""
    _, log = run_deck(a.exe, a.deck, a.work, "chain", a.np[0], variables(a))
    _, cols, rows = dumpcompare.read_dump(os.path.join(a.work, "wall_chain.dump"))[-1]
    rows = sorted(rows, key=lambda r: r[cols.index("x")])
    t = [r[cols.index("f_heat[1]")] for r in rows]
    steps = [t[k] - t[k + 1] for k in range(len(t) - 1)]
    mean = sum(steps) / len(steps)
    spread = max(abs(s - mean) for s in steps) / mean
    sym = abs(t[0] + t[-1] - 700.0) / 100.0
    net = max(abs(r[cols.index("f_heat[6]")]) for r in rows)
    print("mean temperatures along x: %s K" % ", ".join("%.6f" % v for v in t))
    print("steps between neighbours: %s K, max deviation from their mean %.3g; wall to first particle "
          "%.4f K; (T_1 + T_N - 700)/100 = %.3g; largest net particle rate %.3g W"
          % (", ".join("%.6f" % v for v in steps), spread, 400.0 - t[0], sym, net))
    ok_ledger = max(abs(r["heat[6]"]) for r in thermo_rows(log)) <= 1e-10
    return spread <= a.tol and sym <= 1e-6 and ok_ledger and len(t) >= 4


def case_floor(a):
    """Bed heated from a 400 K floor: ledger closes, temperature falls with height, plot runs."""
    _, log = run_deck(a.exe, a.deck, a.work, "floor", a.np[0], variables(a))
    rows = thermo_rows(log)
    imbalance = max(abs(r["heat[6]"]) for r in rows)
    added = rows[-1]["heat[2]"]
    _, cols, last = dumpcompare.read_dump(os.path.join(a.work, "floor_bed.dump"))[-1]
    zt = sorted((r[cols.index("z")], r[cols.index("f_heat[1]")]) for r in last)
    low = [t for z, t in zt if z < zt[0][0] + 0.5e-3]
    high = [t for z, t in zt if z > zt[-1][0] - 0.5e-3]
    print("%d particles; heat added through the floor %.4g J, max |imbalance| %.3g; bottom layer "
          "%.2f K, top %.2f K" % (len(zt), added, imbalance, sum(low) / len(low), sum(high) / len(high)))
    plot = subprocess.call([sys.executable, os.path.join(HERE, "..", "..", "post", "floor_profile.py"),
                            a.work, "--out", a.work])
    return (imbalance <= 1e-10 and added > 0 and min(low) > max(high) and max(t for _, t in zt) < 400
            and plot == 0 and os.path.getsize(os.path.join(a.work, "floor_profile.png")) > 0
            and os.path.exists(os.path.join(a.work, "floor_bed.pvd")))


def main():
    p = deck_arguments()
    p.add_argument("case", choices=["static", "convergence", "ranks", "energy", "discharge", "heatgran", "none", "restart", "chain", "floor"])
    p.add_argument("--ref-deck")
    p.add_argument("--aR", type=float, nargs="+", default=[0.05, 0.1, 0.2])
    p.add_argument("--np", type=int, nargs="+", default=[1])
    p.add_argument("--grids", type=int, nargs="+", default=[8, 16, 24])
    p.add_argument("--tau", type=float, nargs="+", default=[0.03, 0.3, 1.0], help="alpha t / R^2")
    p.add_argument("--reference", default=os.path.join(HERE, "contact_reference.json"))
    p.add_argument("--coarse-tol", type=float, default=0.10)
    p.add_argument("--change-tol", type=float, default=0.03)
    p.add_argument("--tol", type=float)
    p.add_argument("--dump", default="lattice.dump")
    p.add_argument("--var", action="append", default=[])
    p.add_argument("--open", action="store_true", help="ranks: heat enters through walls")
    a = p.parse_args()
    defaults = {"static": 0.25, "convergence": 0.05, "ranks": 1e-12, "energy": 1e-10, "discharge": 1e-10, "heatgran": 0.02, "none": 0, "restart": 0, "chain": 0.01, "floor": 0}
    a.tol = defaults[a.case] if a.tol is None else a.tol
    ok = globals()["case_" + a.case](a)
    print("PASS" if ok else "FAIL")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
