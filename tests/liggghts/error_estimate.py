#!/usr/bin/python3
"""error_estimate of fix ibd/superquadric on a deck (docs/accuracy.md, "The estimate inside the fix").

  error_estimate.py EXE --deck tests/liggghts/decks/in.error_estimate --data liggghts_inputs/data.ballistic --work DIR

Runs the deck without the keyword (np 1) and with `error_estimate every 2 sample 4` on np 1 and
np 2. Checks: the per-atom dumps with and without the keyword are equal bit for bit (the estimate
works on copies); the four estimate entries f_heat[14..17] are the same bits on np 1 and np 2,
finite and > 0 (max >= mean) once estimated; the log has the end-of-run line.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dumpcompare  # noqa: E402  (puts post/ on the path)
from liggghts_io import run_deck, thermo_rows  # noqa: E402

ENTRIES = ["heat[14]", "heat[15]", "heat[16]", "heat[17]"]  # thermo headers drop "f_"


def raw_thermo(log):
    """Thermo rows as the printed words (bit-for-bit comparison of %.17g values)."""
    return thermo_rows(log, value=str)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("exe")
    p.add_argument("--deck", required=True)
    p.add_argument("--data", required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    a.exe, a.deck = os.path.abspath(a.exe), os.path.abspath(a.deck)
    common = [("datafile", os.path.abspath(a.data))]
    runs = {}
    for tag, np_, ee in [("off", 1, "0"), ("np1", 1, "2"), ("np2", 2, "2")]:
        work = os.path.join(a.work, tag)
        _, log = run_deck(a.exe, a.deck, work, tag, np_, common + [("ee", ee), ("es", "4")])
        runs[tag] = (dumpcompare.read_dump(os.path.join(work, "estimate.dump")), log)
    status = 0
    off, on = runs["off"][0], runs["np1"][0]
    fails = dumpcompare.compare(on, off, {}, (0.0, 0.0))
    print("per-atom dumps with and without error_estimate: %d snapshots, %s"
          % (len(on), "bit for bit" if not fails else "DIFFER"))
    if fails or len(on) != len(off):
        print("\n".join(fails[:10]))
        status = 1
    t1, t2 = raw_thermo(runs["np1"][1]), raw_thermo(runs["np2"][1])
    if len(t1) != len(t2) or not t1:
        print("FAIL: thermo rows %d (np 1) vs %d (np 2)" % (len(t1), len(t2)))
        return 1
    for r1, r2 in zip(t1, t2):
        words1, words2 = [r1[k] for k in ENTRIES], [r2[k] for k in ENTRIES]
        print("step %s: np1 %s | np2 %s" % (r1["Step"], " ".join(words1), " ".join(words2)))
        if words1 != words2:
            print("FAIL: estimates differ between np 1 and np 2")
            status = 1
        if int(r1["Step"]) > 0:
            v = [float(x) for x in words1]
            if not all(math.isfinite(x) and x > 0 for x in v) or v[0] < v[1] or v[2] < v[3]:
                print("FAIL: estimates not finite, positive, max >= mean")
                status = 1
    for tag in ("np1", "np2"):
        lines = [l for l in open(runs[tag][1]) if "error_estimate (every 2 thermal steps, sample 4)" in l]
        print("%s log: %s" % (tag, lines[-1].strip() if lines else "NO error_estimate LINE"))
        if not lines:
            status = 1
    if any("error_estimate" in l for l in open(runs["off"][1]) if l.startswith("fix ibd/superquadric")):
        print("FAIL: a log line without the keyword")
        status = 1
    print("PASS" if status == 0 else "FAIL")
    return status


if __name__ == "__main__":
    sys.exit(main())
