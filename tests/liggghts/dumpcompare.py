#!/usr/bin/python3
"""Compare LIGGGHTS `dump custom` text files column by column, with per-column tolerances.

  dumpcompare.py NEW REF [--tol COL=REL[:ABS] ...] [--default-tol REL[:ABS]] [--last]
                         [--key id] [--regenerate]

A value passes when |new - ref| <= max(REL * |ref|, ABS). Atoms are matched by the key column
(id); every snapshot (or only the last, --last) must hold the same timesteps and the same atom
keys. --regenerate copies NEW over REF (for committed reference dumps) and exits 0.
Exit status 0 = match, 1 = mismatch (each failure printed), 2 = unreadable input.
"""
import argparse
import os
import shutil
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
from liggghts_io import read_dump  # noqa: E402  (shared with the post/ plots)


def parse_tol(text):
    rel, _, ab = text.partition(":")
    return float(rel), float(ab) if ab else 0.0


def compare(new, ref, tols, default, key="id", last=False):
    """Returns a list of failure messages (empty when everything matches)."""
    fails = []
    if last:
        new, ref = new[-1:], ref[-1:]
    if [s[0] for s in new] != [s[0] for s in ref]:
        return ["timesteps differ: %s vs %s" % ([s[0] for s in new], [s[0] for s in ref])]
    for (step, cols, rows), (_, rcols, rrows) in zip(new, ref):
        if cols != rcols:
            return ["step %d: columns differ: %s vs %s" % (step, cols, rcols)]
        k = cols.index(key)
        a = {int(r[k]): r for r in rows}
        b = {int(r[k]): r for r in rrows}
        if sorted(a) != sorted(b):
            fails.append("step %d: atoms differ (%d vs %d): only new %s, only ref %s" % (
                step, len(a), len(b), sorted(set(a) - set(b))[:10], sorted(set(b) - set(a))[:10]))
            continue
        for c, name in enumerate(cols):
            rel, ab = tols.get(name, default)
            for atom in sorted(a):
                x, y = a[atom][c], b[atom][c]
                if not abs(x - y) <= max(rel * abs(y), ab):
                    fails.append("step %d atom %d %s: %.17g vs %.17g (rel %.3g > %g)" % (
                        step, atom, name, x, y, abs(x - y) / max(abs(y), 1e-300), rel))
    return fails


def max_rel_diff(new, ref, column, key="id"):
    """Largest relative difference of one column over all snapshots and atoms."""
    worst = 0.0
    for (_, cols, rows), (_, _, rrows) in zip(new, ref):
        k, c = cols.index(key), cols.index(column)
        b = {int(r[k]): r[c] for r in rrows}
        for r in rows:
            y = b[int(r[k])]
            worst = max(worst, abs(r[c] - y) / max(abs(y), 1e-300))
    return worst


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("new")
    p.add_argument("ref")
    p.add_argument("--tol", action="append", default=[], help="COL=REL[:ABS]")
    p.add_argument("--default-tol", default="0", help="REL[:ABS] for other columns")
    p.add_argument("--key", default="id")
    p.add_argument("--last", action="store_true", help="compare only the last snapshot")
    p.add_argument("--regenerate", action="store_true", help="copy NEW over REF")
    a = p.parse_args(argv)
    if a.regenerate:
        shutil.copyfile(a.new, a.ref)
        print("dumpcompare: regenerated %s from %s" % (a.ref, a.new))
        return 0
    try:
        new, ref = read_dump(a.new), read_dump(a.ref)
    except (OSError, ValueError, IndexError) as e:
        print("dumpcompare: cannot read: %s" % e)
        return 2
    if not new or not ref:
        print("dumpcompare: no snapshots in %s" % (a.new if not new else a.ref))
        return 2
    tols = {}
    for t in a.tol:
        name, _, val = t.partition("=")
        tols[name] = parse_tol(val)
    fails = compare(new, ref, tols, parse_tol(a.default_tol), a.key, a.last)
    for f in fails[:50]:
        print("dumpcompare: " + f)
    if fails:
        print("dumpcompare: %d mismatches (%s vs %s)" % (len(fails), a.new, a.ref))
        return 1
    print("dumpcompare: %s matches %s (%d snapshots)" % (a.new, a.ref, len(new[-1:] if a.last else new)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
