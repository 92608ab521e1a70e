#!/usr/bin/python3
"""Checks of the mesh-wall decks (liggghts_inputs/in.mesh_floor, in.drum; docs/drum.md).

  drum_checks.py meshplane --exe E --deck in.mesh_floor --work W [--thermal ibd|heatgran] [--tol 1e-12]
      the floor as a two-triangle mesh and as a primitive plane: per-atom dumps equal to tol
  drum_checks.py ledger    --exe E --deck in.drum --work W --np N [--var n=v ...]
      a flowing reduced drum: ledger imbalance f_heat[6] <= 1e-10 at every row, heat came in
  drum_checks.py ranks     --exe E --deck in.drum --work W --np 1 2 [--var ...]
      a reduced drum (bed frozen after settling, drum turning): per-atom dumps of np 2 equal np 1
  drum_checks.py heatgran  --exe E --deck in.drum --work W [--tol 0.02] [--var ...]
      contact_model liggghts at a/R = 1e-3 against fix heat/gran: mean temperature rise within tol
Reuses post/liggghts_io.py (run_deck, thermo_rows) and tests/liggghts/dumpcompare.py.
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "liggghts"))
import dumpcompare  # noqa: E402
from liggghts_io import deck_arguments, run_deck, snapshot_columns, thermo_rows  # noqa: E402  (post/, on the path through dumpcompare)

MESHES = os.path.join(HERE, "..", "..", "liggghts_inputs", "meshes")


def variables(a, extra=()):
    return [("meshes", MESHES)] + [tuple(v.split("=", 1)) for v in a.var] + list(extra)


def heating_rows(log, key="heat"):
    """Thermo rows of the phase with the thermal fix (the settling rows have no `key` column)."""
    return [r for r in thermo_rows(log) if key in r]


def ledger_ok(log, tol=1e-10):
    """The fix's imbalance f_heat[6], and the closure recomputed from the entries: stored -
    inserted - added + removed (added f_heat[2] includes the wall's part f_heat[14], which must
    be all of it: the deck's only fix wall/gran and no other boundary)."""
    rows = heating_rows(log)
    worst = max(abs(r["heat[6]"]) for r in rows)
    parts = ("heat", "heat[5]", "heat[2]", "heat[14]", "heat[3]")
    own = max(abs(r["heat"] - r["heat[5]"] - r["heat[2]"] + r["heat[3]"])
              / max(abs(r[k]) for k in parts) for r in rows)
    last = rows[-1]
    print("%d thermo rows: max |imbalance| / scale %.3g (f_heat[6]), %.3g (recomputed); stored %.10g J, "
          "inserted %.10g J, boundary %.3g J, wall %.6g J, removed %.3g J"
          % (len(rows), worst, own, last["heat"], last["heat[5]"], last["heat[2]"], last["heat[14]"], last["heat[3]"]))
    return worst <= tol and own <= tol, rows


def case_meshplane(a):
    dumps = {}
    for floor in ("mesh", "plane"):
        work = os.path.join(a.work, floor)
        _, log = run_deck(a.exe, a.deck, work, floor, 1, variables(a, [("floor", floor), ("thermal", a.thermal)]))
        dumps[floor] = dumpcompare.read_dump(os.path.join(work, "mesh_floor.dump"))
        if a.thermal == "ibd":
            ok, _ = ledger_ok(log)
            if not ok:
                print("FAIL: %s floor: ledger not closed" % floor)
                return 1
    tcol = "f_heat[1]" if a.thermal == "ibd" else "f_Temp[0]"
    first, last = dumps["mesh"][0], dumps["mesh"][-1]
    c0, c1 = snapshot_columns(first), snapshot_columns(last)
    rise = c1[tcol].max() - c0[tcol].min()
    drop = max(c0["z"] - c1["z"])
    worst = max(dumpcompare.max_rel_diff(dumps["mesh"], dumps["plane"], c) for c in first[1] if c.startswith("f_"))
    print("%d snapshots, %d atoms: hottest particle rose %.4g K; a particle fell by %.4g mm; mesh vs plane: "
          "max rel diff of the thermal columns %.3g" % (len(dumps["mesh"]), len(first[2]), rise, drop * 1e3, worst))
    # vz of resting particles is ~1e-15 m/s: absolute floor for it.
    fails = dumpcompare.compare(dumps["mesh"], dumps["plane"], {"vz": (a.tol, 1e-12)}, (a.tol, 0.0))
    print("\n".join(fails[:20]))
    ok = not fails and rise > 1.0 and drop > 3e-3
    print("PASS" if ok else "FAIL: mesh and plane floors differ (or nothing happened)")
    return 0 if ok else 1


def case_ledger(a):
    _, log = run_deck(a.exe, a.deck, a.work, "np%d" % a.np[0], a.np[0], variables(a))
    ok, rows = ledger_ok(log)
    moving = min(r["KinEng"] for r in rows) > 0
    warmed = rows[-1]["Tave"] > rows[0]["Tave"] + 0.1
    atoms = {r["Atoms"] for r in rows}
    print("np %d: mean T %.6g -> %.6g K, kinetic energy >= %.3g J, atoms %s"
          % (a.np[0], rows[0]["Tave"], rows[-1]["Tave"], min(r["KinEng"] for r in rows), sorted(atoms)))
    ok = ok and moving and warmed and len(atoms) == 1
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


def case_ranks(a):
    dumps, status = {}, 0
    for n in a.np:
        work = os.path.join(a.work, "np%d" % n)
        _, log = run_deck(a.exe, a.deck, work, "np%d" % n, n, variables(a))
        ok, rows = ledger_ok(log)
        status = status or (0 if ok else 1)
        dumps[n] = dumpcompare.read_dump(os.path.join(work, "drum.dump"))
    base = dumps[a.np[0]]
    c0, c1 = snapshot_columns(base[0]), snapshot_columns(base[-1])
    moved = max(c1["f_heat[1]"] - c0["f_heat[1]"])
    print("np %d: %d atoms, %d snapshots, largest mean-temperature rise %.4g K" % (
        a.np[0], len(base[-1][2]), len(base), moved))
    # Settled positions agree to round-off of coordinates near 0 (1e-20 m measured).
    tols = {c: (a.tol, 1e-15) for c in ("x", "y", "z")}
    for n in a.np[1:]:
        fails = dumpcompare.compare(dumps[n], base, tols, (a.tol, 0.0))
        worst = max(dumpcompare.max_rel_diff(dumps[n], base, c) for c in base[0][1] if c.startswith("f_"))
        print("np %d vs np %d: max rel diff of the thermal columns %.3g; %d mismatches" % (n, a.np[0], worst, len(fails)))
        print("\n".join(fails[:20]))
        status = status or (1 if fails else 0)
    if moved <= 1.0:
        status = 1
    print("PASS" if status == 0 else "FAIL")
    return status


def case_heatgran(a):
    means = {}
    for thermal in ("heatgran", "ibd"):
        work = os.path.join(a.work, thermal)
        _, log = run_deck(a.exe, a.deck, work, thermal, 1, variables(a, [("thermal", thermal)]))
        rows = heating_rows(log)
        means[thermal] = (rows[0]["Tave"], rows[-1]["Tave"])
        if thermal == "ibd" and not ledger_ok(log)[0]:
            print("FAIL: ledger")
            return 1
        snap = dumpcompare.read_dump(os.path.join(work, "drum.dump"))[-1]
        cols = snapshot_columns(snap)
        means[thermal + "_atoms"] = cols["f_Temp[0]" if thermal == "heatgran" else "f_heat[1]"]
    rise_hg = means["heatgran"][1] - means["heatgran"][0]
    rise_ibd = means["ibd"][1] - means["ibd"][0]
    rel = abs(rise_ibd - rise_hg) / rise_hg
    per_atom = max(abs(means["ibd_atoms"] - means["heatgran_atoms"])) / rise_hg
    print("mean temperature rise: heat/gran %.6g K, ibd (contact_model liggghts) %.6g K, relative difference "
          "%.3g (tolerance %g); largest per-particle difference %.3g of the mean rise"
          % (rise_hg, rise_ibd, rel, a.tol, per_atom))
    ok = rel <= a.tol and rise_hg > 1.0
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


def main():
    p = deck_arguments(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("case", choices=["meshplane", "ledger", "ranks", "heatgran"])
    p.add_argument("--np", type=int, nargs="+", default=[1])
    p.add_argument("--thermal", default="ibd", choices=["ibd", "heatgran"])
    p.add_argument("--tol", type=float)
    p.add_argument("--var", action="append", default=[], help="NAME=VALUE passed to the deck as -var")
    a = p.parse_args()
    a.work, a.deck = os.path.abspath(a.work), os.path.abspath(a.deck)
    defaults = {"meshplane": 1e-12, "ledger": 1e-10, "ranks": 1e-12, "heatgran": 0.02}
    a.tol = defaults[a.case] if a.tol is None else a.tol
    return globals()["case_" + a.case](a)


if __name__ == "__main__":
    sys.exit(main())
