#!/usr/bin/python3
"""fix ibd/superquadric with backend opencl against backend cpu on a deck.

  fix_backend.py --exe LIGGGHTS_IBD --deck in.poured_bed --work DIR [--tol 1e-10] [--np N]
                 [--scheme euler|rkl2|euler-fct|auto] [--dump poured.dump] [--ledger-tol 1e-10]
                 [--traffic-max X]
  fix_backend.py --exe LIGGGHTS_IBD --deck in.contact_restart --work DIR --restart [--tol 1e-12]

Default mode: runs the deck twice (-var backend cpu|opencl, -var scheme SCHEME on both), compares
the per-atom dump (--dump, written by the deck into its `out` directory) with dumpcompare.py
(relative tolerance --tol), checks that both ledgers close (max |f_heat[6]| over the thermo rows
<= --ledger-tol) and that the opencl log has the engine's end-of-run traffic line.

--restart: the cross-backend restart of a deck with phases full / first / second (see
in.contact_restart): run 2N without a restart on backend cpu, then run N and write_restart with
one backend and read it and run N with the other, both ways; the restarted dump at step 2N must
equal the uninterrupted one to --tol.

Exits 0 on a match, 1 on a mismatch, 77 (skipped) when no OpenCL platform is present.
"""
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "post"))
sys.path.insert(0, os.path.join(HERE, "..", "liggghts"))
import dumpcompare  # noqa: E402
from liggghts_io import deck_arguments, run_deck, thermo_rows  # noqa: E402

SKIP = 77


def run(a, work, tag, variables):
    """Runs the deck; returns (exit status, log text)."""
    rc, log = run_deck(a.exe, a.deck, work, tag, a.np, variables, check=False,
                       cwd=os.path.dirname(a.deck))
    with open(log, errors="replace") as f:
        return rc, f.read()


def no_platform(rc, log):
    return rc != 0 and "no OpenCL platform" in log


def worst_imbalance(log_path):
    rows = thermo_rows(log_path)
    return max((abs(r["heat[6]"]) for r in rows if "heat[6]" in r), default=float("nan"))


def compare_backends(a):
    logs = {}
    for backend in ("cpu", "opencl"):
        work = os.path.join(a.work, backend)
        extra = [("bopts", a.bopts)] if backend == "opencl" and a.bopts else []
        rc, logs[backend] = run(a, work, "fix", [("backend", backend), ("scheme", a.scheme)] + extra)
        if backend == "opencl" and no_platform(rc, logs[backend]):
            print("SKIP: no OpenCL platform")
            return SKIP
        if rc != 0:
            print("FAIL: backend %s exited %d:\n%s" % (backend, rc, logs[backend][-2000:]))
            return 1
    dumps = [os.path.join(a.work, b, a.dump) for b in ("opencl", "cpu")]
    cmp = dumpcompare.main([dumps[0], dumps[1], "--default-tol", "%g" % a.tol])
    print("%s: backend opencl vs cpu (scheme %s, np %d, rel tol %g): %s"
          % (os.path.basename(a.deck), a.scheme, a.np, a.tol, "match" if cmp == 0 else "MISMATCH"))
    fails = 0 if cmp == 0 else 1
    for backend in ("cpu", "opencl"):
        worst = worst_imbalance(os.path.join(a.work, backend, "log.fix"))
        print("backend %s: max |f_heat[6]| (ledger imbalance / largest term) %.3g" % (backend, worst))
        if not worst <= a.ledger_tol:
            print("FAIL: the ledger of backend %s is open beyond %g" % (backend, a.ledger_tol))
            fails += 1
    # The end-of-run traffic line of a pool engine: bytes per thermal step and their ratio to the
    # fields advanced on the device (resident: the statistics of the stepped particles come down,
    # the slots written on the host go up, fields come back only where the host reads them: about
    # 0.03-0.05 on the poured bed at grid 6; 2 when every field went up and down each thermal step;
    # 0 when the host advances every particle, e.g. `auto` choosing implicit schemes).
    # --traffic-max bounds it.
    traffic = re.findall(r"host<->device per thermal step over \d+ thermal steps, (\S+) x the fields",
                         logs["opencl"])
    print("host<->device traffic per run, x the fields advanced: %s" % ", ".join(traffic))
    if not traffic or not all(0 <= float(x) < 10 for x in traffic):
        print("FAIL: no end-of-run traffic line of backend opencl in the log")
        fails += 1
    elif not all(float(x) <= a.traffic_max for x in traffic):
        print("FAIL: host<->device traffic above %g x the fields advanced" % a.traffic_max)
        fails += 1
    print("fix backend: %d passed, %d failed" % ((1, 0) if fails == 0 else (0, 1)))
    return 0 if fails == 0 else 1


def restart_across_backends(a):
    """Writes the restart with one backend and continues with the other, both ways."""
    full_dir = os.path.join(a.work, "full")
    rc, log = run(a, full_dir, "full", [("phase", "full"), ("backend", "cpu")])
    if rc != 0:
        print("FAIL: the uninterrupted run exited %d:\n%s" % (rc, log[-2000:]))
        return 1
    full = dumpcompare.read_dump(os.path.join(full_dir, "restart_full.dump"))
    fails = 0
    for first, second in (("cpu", "opencl"), ("opencl", "cpu")):
        work = os.path.join(a.work, "%s_then_%s" % (first, second))
        for phase, backend in (("first", first), ("second", second)):
            rc, log = run(a, work, phase, [("phase", phase), ("backend", backend)])
            if no_platform(rc, log):
                print("SKIP: no OpenCL platform")
                return SKIP
            if rc != 0:
                print("FAIL: phase %s with backend %s exited %d:\n%s" % (phase, backend, rc, log[-2000:]))
                return 1
        restarted = dumpcompare.read_dump(os.path.join(work, "restart_second.dump"))
        bad = dumpcompare.compare(restarted, full, {}, (a.tol, 0.0), last=True)
        worst = worst_imbalance(os.path.join(work, "log.second"))
        print("restart written with backend %s, read with %s: step %d, %d atoms, %s (rel tol %g); "
              "ledger max |f_heat[6]| %.3g" % (first, second, restarted[-1][0], len(restarted[-1][2]),
                                               "match" if not bad else "MISMATCH", a.tol, worst))
        if bad or not worst <= a.ledger_tol:
            print("\n".join(bad[:10]))
            fails += 1
    print("fix backend restart: %d passed, %d failed" % (2 - fails, fails))
    return 0 if fails == 0 else 1


def main():
    p = deck_arguments()
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--ledger-tol", type=float, default=1e-10)
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--scheme", default="euler")
    p.add_argument("--dump", default="poured.dump")
    p.add_argument("--restart", action="store_true")
    p.add_argument("--bopts", default="", help="-var bopts for the opencl run (decks that take it)")
    p.add_argument("--traffic-max", type=float, default=10.0,
                   help="largest allowed ratio of the traffic line (bytes / fields advanced)")
    a = p.parse_args()
    a.deck, a.exe = os.path.abspath(a.deck), os.path.abspath(a.exe)
    return restart_across_backends(a) if a.restart else compare_backends(a)


if __name__ == "__main__":
    sys.exit(main())
