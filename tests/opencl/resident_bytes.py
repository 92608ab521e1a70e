#!/usr/bin/python3
"""One particle store: the fix's resident bytes per particle (f_ID[10]) on in.scaling.

  resident_bytes.py --exe LIGGGHTS_IBD --deck in.scaling --work DIR [--n 3] [--grid 32]

Runs the deck (float, n^3 particles) with backend cpu and, where an OpenCL platform exists,
backend opencl; each must report f_heat[10] between the field N^3 sizeof(float) and 1.05 of it
(the field is held once, in the fix's pool slot, plus small per-particle tables). Exits 0 on
success, 1 on failure.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "post"))
from liggghts_io import deck_arguments, last_thermo, run_deck  # noqa: E402


def main():
    p = deck_arguments()
    p.add_argument("--n", type=int, default=3)
    p.add_argument("--grid", type=int, default=32)
    a = p.parse_args()
    field = a.grid ** 3 * 4  # float
    failed = 0
    for backend in ("cpu", "opencl"):
        work = os.path.join(a.work, backend)
        rc, log = run_deck(a.exe, a.deck, work, "scaling", 1,
                           [("n", a.n), ("grid", a.grid), ("nsteps", 2), ("backend", backend)],
                           check=False, cwd=os.path.dirname(a.deck))
        text = open(log, errors="replace").read() if os.path.exists(log) else ""
        if rc != 0 and backend == "opencl" and "no OpenCL platform" in text:
            print("backend opencl: no OpenCL platform, not checked")
            continue
        if rc != 0:
            print("FAIL: backend %s exited %d:\n%s" % (backend, rc, text[-2000:]))
            failed += 1
            continue
        per = float(last_thermo(log)["heat[10]"][-1])
        ok = field <= per <= 1.05 * field
        print("backend %s: f_heat[10] = %.0f B per particle = %.4f x the field (%d B): %s"
              % (backend, per, per / field, field, "ok" if ok else "FAIL (must be within 1.05)"))
        failed += 0 if ok else 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
