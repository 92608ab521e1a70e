#!/usr/bin/python3
"""fix ibd/superquadric with backend opencl against backend cpu on the poured-bed deck.

  fix_backend.py --exe LIGGGHTS_IBD --deck in.poured_bed --work DIR [--tol 1e-10] [--np N]
                 [--scheme euler|rkl2|euler-fct]

Runs the deck twice (-var backend cpu|opencl, -var scheme SCHEME on both), compares the per-atom dumps with dumpcompare.py
(relative tolerance --tol) and exits 0 on a match, 1 on a mismatch, 77 (skipped) when no OpenCL
platform is present.
"""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "post"))
from liggghts_io import run_deck  # noqa: E402


def run(a, backend):
    """Runs the deck with `-var backend B`; returns (exit status, log text, dump path)."""
    work = os.path.join(a.work, backend)
    rc, log = run_deck(a.exe, a.deck, work, "fix", a.np, [("backend", backend), ("scheme", a.scheme)],
                       check=False, cwd=os.path.dirname(a.deck))
    with open(log, errors="replace") as f:
        return rc, f.read(), os.path.join(work, "poured.dump")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--exe", required=True)
    p.add_argument("--deck", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--scheme", default="euler")
    a = p.parse_args()
    rc, log, cpu_dump = run(a, "cpu")
    if rc != 0:
        print("FAIL: backend cpu exited %d" % rc)
        return 1
    rc, log, ocl_dump = run(a, "opencl")
    if rc != 0 and "no OpenCL platform" in log:
        print("SKIP: no OpenCL platform")
        return 77
    if rc != 0:
        print("FAIL: backend opencl exited %d:\n%s" % (rc, log[-2000:]))
        return 1
    cmp = subprocess.call([sys.executable, os.path.join(HERE, "..", "liggghts", "dumpcompare.py"),
                           ocl_dump, cpu_dump, "--default-tol", "%g" % a.tol])
    print("backend opencl vs cpu (scheme %s, np %d, rel tol %g): %s" % (a.scheme, a.np, a.tol, "match" if cmp == 0 else "MISMATCH"))
    # The end-of-run traffic line of a pool engine: bytes per thermal step and their ratio to the
    # fields advanced on the device (2 while every field goes up and down each thermal step).
    traffic = re.findall(r"host<->device per thermal step over \d+ thermal steps, (\S+) x the fields", log)
    print("host<->device traffic per run, x the fields advanced: %s" % ", ".join(traffic))
    if not traffic or not all(0 < float(x) < 10 for x in traffic):
        print("FAIL: no end-of-run traffic line of backend opencl in the log")
        cmp = 1
    print("fix backend: %d passed, %d failed" % ((1, 0) if cmp == 0 else (0, 1)))
    return 0 if cmp == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
