#!/usr/bin/python3
"""Runs liggghts-ibd decks for the ctests of tests/liggghts and checks their numbers.

  run_case.py solo     --exe E --solo S --deck D --work W
  run_case.py ranks    --exe E --deck D --work W --np 1 2 4 [--data F] [--ref R] [--regenerate]
  run_case.py ledger   --exe E --deck D --work W --np N [--tol 1e-10]
  run_case.py restart  --exe E --deck D --work W [--data F]
  run_case.py bad      --exe E --deck D --work W --common DIR
Every deck runs with -log (errors are read from the log file, LIGGGHTS.md) and OMP_NUM_THREADS=1.
"""
import argparse
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dumpcompare  # noqa: E402

ENV = dict(os.environ, OMP_NUM_THREADS="1")


def run_deck(exe, deck, work, tag, np_=1, variables=(), check=True):
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "log." + tag)
    cmd = []
    if np_ > 1 or os.environ.get("IBD_TEST_MPIRUN"):
        cmd = ["mpirun", "-np", str(np_)]
        if os.geteuid() == 0:
            cmd.append("--allow-run-as-root")
        if np_ > 2:
            cmd.append("--oversubscribe")
    cmd += [exe, "-in", deck, "-log", log, "-echo", "none", "-var", "out", work]
    for name, value in variables:
        cmd += ["-var", name, value]
    with open(os.path.join(work, "screen." + tag), "w") as screen:
        rc = subprocess.call(cmd, stdout=screen, stderr=subprocess.STDOUT, env=ENV, cwd=work)
    if check and rc != 0:
        print("FAIL: %s exited with %d; see %s" % (" ".join(cmd), rc, log))
        print(open(log).read()[-3000:] if os.path.exists(log) else "(no log)")
        sys.exit(1)
    return rc, log


def thermo_rows(log):
    """Thermo tables of a log: list of dicts, one per row."""
    rows, header = [], None
    for line in open(log, errors="replace"):
        w = line.split()
        if w and w[0] == "Step":
            header = w
        elif header and w and re.fullmatch(r"-?\d+", w[0]) and len(w) == len(header):
            rows.append(dict(zip(header, map(float, w))))
        elif line.startswith("Loop time"):
            header = None
    return rows


def case_solo(a):
    run_deck(a.exe, a.deck, a.work, "single")
    solo = [a.solo, "--shape", "1e-3,0.8e-3,0.6e-3,4", "--grid", "8", "--k", "2", "--rho", "2500",
            "--cp", "1000", "--init", "400", "--t-end", "0.2", "--dt", "1e-3",
            "--bc", "all:dirichlet:300", "--json", "--threads", "1"]
    ref = json.loads(subprocess.check_output(solo, env=ENV))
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
    if worst > 1e-10 or rel_e > 1e-10 or step != 2000:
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
    if worst > a.tol or last["heat[3]"] <= 0 or not inserted_more:
        print("FAIL: ledger not closed to %g, or the run had no insertions/removals" % a.tol)
        return 1
    print("PASS: energy ledger closed to %.3g (<= %g)" % (worst, a.tol))
    return 0


def case_restart(a):
    common = [("datafile", a.data)]
    run_deck(a.exe, a.deck, a.work, "full", 1, common + [("phase", "full")])
    run_deck(a.exe, a.deck, a.work, "first", 1, common + [("phase", "first")])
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
    return 0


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
    p = argparse.ArgumentParser()
    p.add_argument("case", choices=["solo", "ranks", "ledger", "restart", "bad"])
    p.add_argument("--exe", required=True)
    p.add_argument("--solo")
    p.add_argument("--deck", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--data")
    p.add_argument("--dump", default="ballistic.dump")
    p.add_argument("--ref")
    p.add_argument("--regenerate", action="store_true")
    p.add_argument("--common")
    p.add_argument("--np", type=int, nargs="+", default=[1])
    p.add_argument("--tol", type=float, default=1e-10)
    a = p.parse_args()
    a.work = os.path.abspath(a.work)
    return {"solo": case_solo, "ranks": case_ranks, "ledger": case_ledger, "restart": case_restart,
            "bad": case_bad}[a.case](a)


if __name__ == "__main__":
    sys.exit(main())
