#!/usr/bin/python3
"""dumpcompare.py must catch a perturbed value, a missing atom and honour per-column tolerances."""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dumpcompare  # noqa: E402

ref = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference", "ballistic.dump")
lines = open(ref).read().splitlines()
atom = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS")) + 1
words = lines[atom].split()
words[2] = repr(float(words[2]) * (1 + 1e-9))  # f_heat[1] of the first atom, first snapshot
perturbed = lines[:atom] + [" ".join(words)] + lines[atom + 1:]
dropped = lines[:atom] + lines[atom + 1:]
dropped[3] = str(int(dropped[3]) - 1)  # NUMBER OF ATOMS of the first snapshot

checks = []
with tempfile.TemporaryDirectory() as d:
    p, q = os.path.join(d, "p.dump"), os.path.join(d, "q.dump")
    open(p, "w").write("\n".join(perturbed) + "\n")
    open(q, "w").write("\n".join(dropped) + "\n")
    checks.append(("identical passes at tol 0", dumpcompare.main([ref, ref]), 0))
    checks.append(("1e-9 change fails at 1e-12", dumpcompare.main([p, ref, "--default-tol", "1e-12"]), 1))
    checks.append(("1e-9 change passes at 1e-8", dumpcompare.main([p, ref, "--default-tol", "1e-8"]), 0))
    checks.append(("column tolerance applies", dumpcompare.main(
        [p, ref, "--default-tol", "0", "--tol", "f_heat[1]=1e-8"]), 0))
    checks.append(("missing atom fails", dumpcompare.main([q, ref, "--default-tol", "1"]), 1))
bad = [c for c in checks if c[1] != c[2]]
for name, got, want in checks:
    print("%-32s exit %d (want %d)" % (name, got, want))
print("FAIL" if bad else "PASS")
sys.exit(1 if bad else 0)
