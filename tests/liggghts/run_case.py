#!/usr/bin/python3
"""Runs liggghts-ibd decks for the ctests of tests/liggghts and checks their numbers.

  run_case.py solo     --exe E --solo S --deck D --work W [--bc PATCH:TYPE:VALUES]
  run_case.py ranks    --exe E --deck D --work W --np 1 2 4 [--data F] [--ref R] [--regenerate]
  run_case.py ledger   --exe E --deck D --work W --np N [--tol 1e-10] [--static] [--dump F --ref R [--regenerate]]
  run_case.py restart  --exe E --deck D --work W [--data F] [--np N (ranks writing the restart)]
  run_case.py bad      --exe E --deck D --work W --common DIR
  run_case.py vtk      --exe E --deck D --work W --data F --np N
  run_case.py float    --exe E --solo S --deck D --work W
  run_case.py schemes  --exe E --solo S --deck D --work W
  run_case.py economy  --exe E --deck D --work W   (in.quiescent_bed: skip / skip_tolerance / lumped_biot)
  run_case.py generation --exe E --deck D --work W  (in.generation_bed: heat generated inside)
Every deck runs with -log (errors are read from the log file, docs/liggghts.md) and OMP_NUM_THREADS=1.
"""
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
import dumpcompare  # noqa: E402
from liggghts_io import deck_arguments, deck_constants, run_deck, thermo_rows  # noqa: E402  (re-exported for the other deck tests)

ENV = dict(os.environ, OMP_NUM_THREADS="1")


def solo_twin(deck, bc=None):
    """The ibd-solo arguments of the deck's own header (`# Matches: ibd-solo ARGS`, continued by
    trailing backslashes): the same particle, material, boundary, run time and step. bc replaces
    the header's --bc ("none": adiabatic, no --bc)."""
    lines = open(deck).read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("# Matches: ibd-solo "))
    text = lines[start][len("# Matches: ibd-solo "):]
    while text.rstrip().endswith("\\"):
        start += 1
        text = text.rstrip()[:-1] + " " + lines[start].lstrip("# ")
    args = text.split()
    if bc is not None:
        k = args.index("--bc")
        args[k:k + 2] = [] if bc == "none" else ["--bc", bc]
    return args


def solo_json(a, *extra, bc=None):
    """ibd-solo's JSON for the deck's twin (one thread), with extra arguments."""
    cmd = [a.solo] + solo_twin(a.deck, bc) + ["--json", "--threads", "1"] + list(extra)
    return json.loads(subprocess.check_output(cmd, env=ENV))


def case_solo(a):
    run_deck(a.exe, a.deck, a.work, "single", 1, [v.split("=", 1) for v in a.var])
    ref = solo_json(a, *a.solo_arg, bc=a.bc)
    snap = dumpcompare.read_dump(os.path.join(a.work, "single.dump"))[-1]
    step, cols, rows = snap
    names = ["mean_T", "min_T", "max_T", "center_T", "surface_T", "heat_rate_W"]
    worst = 0.0
    for k, name in enumerate(names):
        got, want = rows[0][cols.index("f_heat[%d]" % (k + 1))], ref[name]
        rel = abs(got - want) / max(abs(want), 1e-300)
        worst = max(worst, rel)
        print("%-12s liggghts-ibd %.17g  ibd-solo %.17g  rel %.3g" % (name, got, want, rel))
    energy = thermo_rows(os.path.join(a.work, "log.single"))[-1]["heat"]
    rel_e = abs(energy - ref["energy_J"]) / abs(ref["energy_J"])
    print("energy_J     liggghts-ibd %.17g  ibd-solo %.17g  rel %.3g" % (energy, ref["energy_J"], rel_e))
    if worst > 1e-10 or rel_e > 1e-10 or step != deck_constants(a.deck)["nsteps"]:  # the run ended
        print("FAIL: single particle differs from ibd-solo by %.3g (> 1e-10)" % max(worst, rel_e))
        return 1
    print("PASS: single particle matches ibd-solo to %.3g relative" % max(worst, rel_e))
    return 0


def case_ranks(a):
    variables = [("datafile", a.data)] if a.data else []
    dumps, energies = {}, {}
    for n in a.np:
        work = os.path.join(a.work, "np%d" % n)
        _, log = run_deck(a.exe, a.deck, work, "np%d" % n, n, variables)
        dumps[n] = dumpcompare.read_dump(os.path.join(work, a.dump))
        energies[n] = [r["heat"] for r in thermo_rows(log)]
    base = a.np[0]
    status = 0
    for n in a.np[1:]:
        fails = dumpcompare.compare(dumps[n], dumps[base], {}, (1e-12, 0.0))
        worst = max(dumpcompare.max_rel_diff(dumps[n], dumps[base], c)
                    for c in dumps[base][0][1] if c.startswith("f_"))
        de = max(abs(x - y) / abs(y) for x, y in zip(energies[n], energies[base]))
        print("np %d vs np %d: %d atoms per snapshot, max per-atom rel diff %.3g, stored energy rel %.3g"
              % (n, base, len(dumps[n][-1][2]), worst, de))
        if fails or de > 1e-12 or len(energies[n]) != len(energies[base]):
            print("\n".join(fails[:20]))
            status = 1
    if a.ref:
        if a.regenerate:
            return dumpcompare.main([os.path.join(a.work, "np%d" % base, a.dump), a.ref, "--regenerate"])
        rc = dumpcompare.main([os.path.join(a.work, "np%d" % base, a.dump), a.ref, "--default-tol", "1e-10",
                               "--tol", "f_heat[6]=1e-8:1e-12"])
        status = status or rc
    print("PASS" if status == 0 else "FAIL")
    return status


def case_ledger(a):
    _, log = run_deck(a.exe, a.deck, a.work, "np%d" % a.np[0], a.np[0])
    rows = thermo_rows(log)
    worst = max(abs(r["heat[6]"]) for r in rows)
    last = rows[-1]
    print("%d thermo rows, np %d: max |imbalance| / scale = %.3g; final stored %.6g J, inserted %.6g J,"
          " boundary %.6g J, removed %.6g J, atoms %d"
          % (len(rows), a.np[0], worst, last["heat[1]"], last["heat[5]"], last["heat[2]"], last["heat[3]"],
             last["Atoms"]))
    inserted_more = max(r["heat[5]"] for r in rows) > rows[1]["heat[5]"] if len(rows) > 1 else False
    # --static: nothing inserted or removed, so the stored heat changes only by what crossed the
    # particles' boundaries (surfaces, walls).
    moved = abs(last["heat[1]"] - rows[0]["heat[1]"]) > 1e-6 * abs(rows[0]["heat[1]"])
    flowed = moved if a.static else last["heat[3]"] > 0 and inserted_more
    if worst > a.tol or not flowed:
        print("FAIL: ledger not closed to %g, or the run had no %s"
              % (a.tol, "change of stored heat" if a.static else "insertions/removals"))
        return 1
    print("PASS: energy ledger closed to %.3g (<= %g)" % (worst, a.tol))
    if a.ref:
        dump = os.path.join(a.work, a.dump)
        if a.regenerate:
            return dumpcompare.main([dump, a.ref, "--regenerate"])
        return dumpcompare.main([dump, a.ref, "--default-tol", "1e-10", "--tol", "z=1e-8:1e-12",
                                 "--tol", "f_heat[6]=1e-8:1e-12"])
    return 0


def case_generation(a):
    """in.generation_bed (docs/sources.md): a constant volumetric source in adiabatic particles
    -> every mean temperature rises by q t / (rho c_p) and f_heat[12] = stored change = f_heat[2];
    with the Arrhenius part (QR 1e6) the ledger closes on np 1 and np 2 and both agree, and on np 1
    with every scheme."""
    status = 0
    deck = deck_constants(a.deck)  # type 1 generates QA W/m^3, type 2 QB
    rho, cp, q = deck["density"], dict(enumerate(deck["thermalCapacity"], 1)), {1: deck["QA"], 2: deck["QB"]}
    _, log = run_deck(a.exe, a.deck, os.path.join(a.work, "constant"), "np1", 1)
    rows = thermo_rows(log)
    first, last = rows[0], rows[-1]
    t = (last["Step"] - first["Step"]) * deck["timestep"]
    stored = last["heat[1]"] - first["heat[1]"]
    snap = dumpcompare.read_dump(os.path.join(a.work, "constant", "generation.dump"))[-1]
    cols = snap[1]
    worst_rise = 0.0
    for atom in snap[2]:
        row = dict(zip(cols, atom))
        want = q[int(row["type"])] * t / (rho * cp[int(row["type"])])
        worst_rise = max(worst_rise, abs(row["f_heat[1]"] - 300.0 - want) / want)
    gen_err = abs(last["heat[12]"] - stored) / stored
    bnd_err = abs(last["heat[2]"] - last["heat[12]"]) / stored
    worst = max(abs(r["heat[6]"]) for r in rows)
    print("constant source: %d atoms, t = %g s, mean-T rise vs q t/(rho c_p): worst rel %.3g; "
          "generated %.10g J vs stored change %.10g J (rel %.3g), f_heat[2] - f_heat[12] rel %.3g, "
          "ledger %.3g" % (len(snap[2]), t, worst_rise, last["heat[12]"], stored, gen_err, bnd_err, worst))
    if worst_rise > 1e-9 or gen_err > 1e-10 or bnd_err > 1e-10 or worst > 1e-10:
        status = 1
    stored_np = {}
    for np_ in (1, 2):
        _, log = run_deck(a.exe, a.deck, os.path.join(a.work, "arrhenius_np%d" % np_), "np%d" % np_, np_,
                          [("QR", "1e6")])
        rows = thermo_rows(log)
        worst = max(abs(r["heat[6]"]) for r in rows)
        last = rows[-1]
        stored_np[np_] = last["heat[1]"]
        change = last["heat[1]"] - rows[0]["heat[1]"]
        print("arrhenius np %d: generated %.10g J, stored change %.10g J, ledger %.3g"
              % (np_, last["heat[12]"], change, worst))
        if worst > 1e-10 or abs(last["heat[12]"] - change) > 1e-10 * abs(change):
            status = 1
    if abs(stored_np[2] - stored_np[1]) > 1e-12 * abs(stored_np[1]):
        print("np 2 stored %.17g vs np 1 %.17g" % (stored_np[2], stored_np[1]))
        status = 1
    status |= check_variable_total(a)
    for scheme in ("euler", "euler-fct", "rkl2", "implicit", "implicit-be", "trbdf2"):  # auto above
        _, log = run_deck(a.exe, a.deck, os.path.join(a.work, "arrhenius_" + scheme), "np1", 1,
                          [("QR", "1e6"), ("scheme", scheme)])
        rows = thermo_rows(log)
        worst = max(abs(r["heat[6]"]) for r in rows)
        change = rows[-1]["heat[1]"] - rows[0]["heat[1]"]
        print("arrhenius %-11s: generated %.10g J, stored change %.10g J, ledger %.3g"
              % (scheme, rows[-1]["heat[12]"], change, worst))
        if worst > 1e-10 or abs(rows[-1]["heat[12]"] - change) > 1e-10 * abs(change):
            status = 1
    print("PASS" if status == 0 else "FAIL")
    return status


def check_variable_total(a):
    """heat_generation * total v_wsrc, wsrc = 1e-3 type (1 + step 1e-3) W: the variable is evaluated
    at every thermal step (every 10 steps, at steps 10, 20, ...), so generated heat after step S is
    sum over those steps s <= S of 1e-3 (sum of types) (1 + s 1e-3) x 0.01 s; stored change equals it."""
    work = os.path.join(a.work, "variable_total")
    _, log = run_deck(a.exe, a.deck, work, "np1", 1,
                      [("QA", "0"), ("QB", "0"), ("extra", "heat_generation * total v_wsrc")])
    types = sum(int(r[1]) for r in dumpcompare.read_dump(os.path.join(work, "generation.dump"))[-1][2])
    worst = 0.0
    rows = thermo_rows(log)
    for r in rows[1:]:
        want = sum(1e-3 * types * (1 + s * 1e-3) * 0.01 for s in range(10, int(r["Step"]) + 1, 10))
        change = r["heat[1]"] - rows[0]["heat[1]"]
        worst = max(worst, abs(r["heat[12]"] - want) / want, abs(change - want) / want, abs(r["heat[6]"]))
    print("total from an atom-style variable: generated %.12g J after step %d (sum of types %d), "
          "worst relative difference to the sum over thermal steps / stored change / ledger %.3g"
          % (rows[-1]["heat[12]"], rows[-1]["Step"], types, worst))
    return 0 if worst <= 1e-10 and len(rows) > 1 else 1


def case_restart(a):
    common = [("datafile", a.data)]
    run_deck(a.exe, a.deck, a.work, "full", 1, common + [("phase", "full")])
    run_deck(a.exe, a.deck, a.work, "first", a.np[0], common + [("phase", "first")])
    run_deck(a.exe, a.deck, a.work, "second", 1, common + [("phase", "second")])
    full = dumpcompare.read_dump(os.path.join(a.work, "restart_full.dump"))
    second = dumpcompare.read_dump(os.path.join(a.work, "restart_second.dump"))
    fails = dumpcompare.compare(second, full, {}, (0.0, 0.0), last=True)
    lf, ls = thermo_rows(os.path.join(a.work, "log.full"))[-1], thermo_rows(os.path.join(a.work, "log.second"))[-1]
    print("step %d: %d atoms; full-run ledger %s; restarted %s" % (
        full[-1][0], len(full[-1][2]), [lf["heat[%d]" % k] for k in (1, 3, 6)], [ls["heat[%d]" % k] for k in (1, 3, 6)]))
    if fails or abs(ls["heat[3]"] - lf["heat[3]"]) > 1e-12 * abs(lf["heat[3]"]) or abs(ls["heat[6]"]) > 1e-10:
        print("\n".join(fails[:20]) or "FAIL: ledger after restart differs")
        return 1
    print("PASS: run N + restart + run N equals run 2N bit for bit (%d values)" % (
        len(full[-1][2]) * len(full[-1][1])))
    # The same restart file read by a fix with another grid must stop with an error.
    rc, log = run_deck(a.exe, a.deck, a.work, "wronggrid", 1, common + [("phase", "second"), ("grid", "8")],
                       check=False)
    errors = [l for l in open(log, errors="replace") if l.startswith("ERROR")]
    print("grid 8 on a grid 6 restart: rc %d, %s" % (rc, errors[0].strip() if errors else "no ERROR"))
    if rc <= 0 or rc > 128 or not errors or "restart data does not match grid 8" not in errors[0]:
        print("FAIL: a grid mismatch after read_restart must give an ERROR")
        return 1
    return 0


def case_vtk(a):
    run_deck(a.exe, a.deck, a.work, "vtk", a.np[0], [("datafile", a.data)])
    pvd = open(os.path.join(a.work, "fields.pvd")).read()
    files = re.findall(r'file="([^"]+)"', pvd)
    steps = sorted(set(re.findall(r'timestep="([^"]+)"', pvd)))
    missing = [f for f in files if not os.path.getsize(os.path.join(a.work, f))]
    blocks = 0
    for f in files:
        if f.endswith(".vtm"):
            blocks += len(re.findall(r"<DataSet ", open(os.path.join(a.work, f), errors="replace").read()))
        else:
            blocks += 1
    print("fields.pvd: %d files at %d times, %d particle grids" % (len(files), len(steps), blocks))
    if missing or len(steps) != 3 or blocks != 3 * 8:
        print("FAIL: expected 3 times x 8 particles, all files present")
        return 1
    return check_vtk_placement(a.work, files)


def check_vtk_placement(work, files):
    """Each grid sits on its particle: centroid at the atom position (points are float32, so to
    1e-4 radii), inside 2 radii, with the
    particle's temperature range (needs VTK's python module; skipped without it)."""
    try:
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError:
        print("PASS (python vtk missing: placement not checked)")
        return 0
    snaps = {s[0]: s for s in dumpcompare.read_dump(os.path.join(work, "vtk.dump"))}
    worst = 0.0
    for f in files:
        step = int(f.split("_")[1])
        _, cols, rows = snaps[step]
        reader = vtk.vtkXMLGenericDataObjectReader()
        reader.SetFileName(os.path.join(work, f))
        reader.Update()
        data = reader.GetOutput()
        grids = [data.GetBlock(i) for i in range(data.GetNumberOfBlocks())] if f.endswith(".vtm") else [data]
        for g in grids:
            pts = vtk_to_numpy(g.GetPoints().GetData())
            t = vtk_to_numpy(g.GetCellData().GetArray("temperature"))
            centre = pts.mean(axis=0)
            r = min(rows, key=lambda r: sum((r[1 + k] - centre[k]) ** 2 for k in range(3)))
            off = sum((r[1 + k] - centre[k]) ** 2 for k in range(3)) ** 0.5 / r[4]
            reach = max(((p - r[1:4]) ** 2).sum() ** 0.5 for p in pts) / r[4]
            worst = max(worst, off)
            if off > 1e-4 or reach > 2.0 or t.min() < r[5] - 1e-9 or t.max() > r[6] + 1e-9:
                print("FAIL: %s: grid off its particle by %.3g radii, reach %.3g radii, T %g..%g vs %g..%g"
                      % (f, off, reach, t.min(), t.max(), r[5], r[6]))
                return 1
    print("PASS: every grid is centred on its particle (worst offset %.2g radii)" % worst)
    return 0


def case_float(a):
    results = {}
    for prec in ("double", "float"):
        run_deck(a.exe, a.deck, a.work, prec, 1, [("precision", prec)])
        step, cols, rows = dumpcompare.read_dump(os.path.join(a.work, "single.dump"))[-1]
        results[prec] = rows[0][cols.index("f_heat[4]")]
    ref = solo_json(a, "--precision", "float")["center_T"]
    d_solo = abs(results["float"] - ref) / ref
    d_double = abs(results["float"] - results["double"]) / results["double"]
    print("centre T: float %.9g, ibd-solo float %.9g (rel %.3g), double %.12g (rel %.3g)" % (
        results["float"], ref, d_solo, results["double"], d_double))
    if d_solo > 1e-6 or d_double > 1e-4:
        print("FAIL")
        return 1
    print("PASS")
    return 0


def case_schemes(a):
    """Every scheme of the core table (as ibd-solo lists it) runs in the fix with the numbers of
    ibd-solo --scheme NAME on the single-particle case."""
    out = subprocess.run([a.solo, "--shape", "1,1,1,2", "--grid", "4", "--init", "1", "--t-end", "1",
                          "--scheme", "?"], capture_output=True, text=True, env=ENV)
    names = re.search(r"is not one of ([\w|-]+)", out.stdout + out.stderr).group(1).split("|")
    status = 0
    for name in names:
        run_deck(a.exe, a.deck, os.path.join(a.work, name), "single", 1, [("scheme", name)])
        ref = solo_json(a, "--scheme", name)
        _, cols, rows = dumpcompare.read_dump(os.path.join(a.work, name, "single.dump"))[-1]
        got = [rows[0][cols.index("f_heat[%d]" % k)] for k in (1, 4)]
        want = [ref["mean_T"], ref["center_T"]]
        rel = max(abs(g - w) / abs(w) for g, w in zip(got, want))
        print("%-12s mean %.12g centre %.12g  vs ibd-solo rel %.3g" % (name, got[0], got[1], rel))
        if rel > 1e-10:
            status = 1
    print("PASS: %d schemes" % len(names) if status == 0 else "FAIL")
    return status


def case_economy(a):
    """in.quiescent_bed, 4 x 4 x 4: the upper 48 particles relax adiabatically, the bottom 16 stay
    in the gas. skip_tolerance TOL freezes exactly the 48 and keeps every column within TOL of
    the run without skipping (mean and stored heat to round-off); tolerance 0 changes nothing;
    lumped_biot lumps the low-Biot particles with the mean temperatures of the resolved run."""
    tol = 0.05
    n = 4  # n x n x n particles; the bottom layer (n x n) stays in the gas
    small = [("n", str(n)), ("grid", "8"), ("nheat", "100"), ("nrelax", "300"), ("ntimed", "200")]
    runs = {"no": [("skip", "no")], "tol": [("skip", "yes"), ("tol", str(tol))],
            "exact": [("skip", "yes"), ("tol", "0")], "lumped": [("skip", "yes"), ("tol", "0")]}
    last, dumps = {}, {}
    for tag, extra in runs.items():
        work = os.path.join(a.work, tag)
        variables = small + extra + ([("econ", "lumped_biot 0.1")] if tag == "lumped" else [])
        _, log = run_deck(a.exe, a.deck, work, tag, 1, variables)
        last[tag] = thermo_rows(log)[-1]
        dump = [f for f in os.listdir(work) if f.startswith("quiescent_") and f.endswith(".dump")][0]
        dumps[tag] = dumpcompare.read_dump(os.path.join(work, dump))[-1]
    fails = []
    counts = {t: (int(r["heat[7]"]), int(r["heat[8]"]), int(r["heat[9]"])) for t, r in last.items()}
    print("resolved/skipped/lumped at the end:", counts)
    total, gas = n ** 3, n * n
    want = {"no": (total, 0, 0), "tol": (gas, total - gas, 0), "exact": (total, 0, 0), "lumped": (0, total - gas, gas)}
    fails += ["%s counts %s != %s" % (t, counts[t], want[t]) for t in want if counts[t] != want[t]]
    fails += ["%s ledger %.3g" % (t, r["heat[6]"]) for t, r in last.items() if abs(r["heat[6]"]) > 1e-10]

    def column_diff(t1, t2, col):
        (_, c1, r1), (_, c2, r2) = dumps[t1], dumps[t2]
        i1, i2 = c1.index(col), c2.index(col)
        return max(abs(x[i1] - y[i2]) for x, y in zip(r1, r2))

    temps = ["f_heat[%d]" % k for k in range(1, 6)]
    d_tol = {c: column_diff("tol", "no", c) for c in temps}
    d_exact = max(column_diff("exact", "no", c) for c in temps + ["f_heat[6]"])
    rise = max(r[dumps["no"][1].index("f_heat[1]")] for r in dumps["no"][2]) - 300
    d_lumped = column_diff("lumped", "no", "f_heat[1]") / rise
    print("skip_tolerance %g vs no skip, max |diff| per column: %s" % (
        tol, ", ".join("%s %.3g" % (c, v) for c, v in d_tol.items())))
    print("tolerance 0 vs no skip: %.3g (bitwise expected); lumped vs resolved mean: %.3g of the rise %.3g K"
          % (d_exact, d_lumped, rise))
    stored = abs(last["tol"]["heat"] - last["no"]["heat"]) / last["no"]["heat"]
    if max(d_tol.values()) > tol or d_tol["f_heat[1]"] > 1e-9 or stored > 1e-12:
        fails.append("skip_tolerance: diff %s, stored heat rel %.3g" % (d_tol, stored))
    if max(d_tol.values()) < 1e-6:
        fails.append("skip_tolerance froze nothing that was moving (diff %.3g)" % max(d_tol.values()))
    if d_exact != 0:
        fails.append("tolerance 0 changed the result by %.3g" % d_exact)
    if d_lumped > 0.02:
        fails.append("lumped mean differs by %.3g of the rise" % d_lumped)
    print("FAIL: " + "; ".join(fails) if fails else "PASS")
    return 1 if fails else 0


def case_bad(a):
    text = open(a.deck).read()
    m = re.search(r"^# expect: (.+)$", text, re.M)
    expect = m.group(1).strip()
    rc, log = run_deck(a.exe, a.deck, a.work, os.path.basename(a.deck), 1, [("common", a.common)], check=False)
    content = open(log, errors="replace").read() if os.path.exists(log) else ""
    errors = [l for l in content.splitlines() if l.startswith("ERROR")]
    print("rc %d; %s" % (rc, errors[0] if errors else "no ERROR line"))
    if rc < 0 or rc > 128:
        print("FAIL: crashed (status %d)" % rc)
        return 1
    if not errors or expect not in errors[0]:
        print("FAIL: expected an ERROR: line containing '%s'" % expect)
        return 1
    print("PASS")
    return 0


def main():
    p = deck_arguments()
    p.add_argument("case", choices=["solo", "ranks", "ledger", "restart", "bad", "vtk", "float", "schemes",
                                      "economy", "generation"])
    p.add_argument("--solo")
    p.add_argument("--data")
    p.add_argument("--dump", default="ballistic.dump")
    p.add_argument("--ref")
    p.add_argument("--regenerate", action="store_true")
    p.add_argument("--common")
    p.add_argument("--bc", help="solo: replaces the deck header's ibd-solo --bc (none: adiabatic)")
    p.add_argument("--var", action="append", default=[], help="NAME=VALUE passed to the deck as -var")
    p.add_argument("--solo-arg", action="append", default=[], help="solo: an extra ibd-solo argument")
    p.add_argument("--np", type=int, nargs="+", default=[1])
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--static", action="store_true",
                   help="ledger: no insertions or removals expected; the stored heat must change")
    a = p.parse_args()
    a.work = os.path.abspath(a.work)
    return {"solo": case_solo, "ranks": case_ranks, "ledger": case_ledger, "restart": case_restart,
            "bad": case_bad, "vtk": case_vtk, "float": case_float, "schemes": case_schemes,
            "economy": case_economy, "generation": case_generation}[a.case](a)


if __name__ == "__main__":
    sys.exit(main())
