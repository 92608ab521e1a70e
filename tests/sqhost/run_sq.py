#!/usr/bin/env python3
"""Smoke test of liggghts-ibd-sq on the superquadric LIGGGHTS host (label sqhost).

Runs liggghts_inputs/in.sq_collision (two superquadrics colliding head-on, the lower one's surface
held at 400 K by fix ibd/superquadric) and checks:
  - the run ends (rc 0, 'Loop time' in the log, last thermo row at step nsteps);
  - the host really is superquadric (dumped shapez = 0.004 m, bounding radius >= c);
  - the particles collided and bounced (vz of the lower one < 0, of the upper one > 0 at the end);
  - the DEM mass is rho V of the superquadric (10 digits), the fix's stored heat at T0 is m cp T0;
  - every output of the fix is finite: per-atom f_heat[1..6] and thermo f_heat, f_heat[2], f_heat[4];
  - hot particle: 300 < mean T < 400, max T <= 400, heat rate > 0; the other (adiabatic, no
    contact model) stays at 300 K with zero heat rate; the ledger imbalance is round-off.
  - with --model M (contact_model M): the other particle took heat through the contact
    (its maximum > 300.001 K: the dump's 6 digits do not resolve the mean), its minimum stays
    >= 300 K, and the ledger still closes.
Usage: run_sq.py --exe liggghts-ibd-sq --deck in.sq_collision --work DIR [--np 2]
"""
import math
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
from liggghts_io import atoms_by_id, deck_arguments, read_dump, run_deck, thermo_blocks  # noqa: E402


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def main():
    p = deck_arguments()
    p.add_argument("--nsteps", type=int, default=4000)
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--model", default="none")
    a = p.parse_args()
    a.work = os.path.abspath(a.work)
    # with np 2 the two particles sit on different ranks (subdomains split at z = 0.05)
    t0 = time.time()
    rc, log = run_deck(a.exe, os.path.abspath(a.deck), a.work, "sq_collision", a.np,
                       [("nsteps", a.nsteps), ("model", a.model)], check=False, mpiexec=a.mpiexec)
    print("wall time: %.2f s" % (time.time() - t0))
    text = open(log).read() if os.path.exists(log) else ""
    if rc != 0 or "Loop time" not in text:
        print(text[-3000:])
        fail("rc %d, run did not finish" % rc)

    rows = thermo_blocks(log)[-1]
    if not rows or int(rows[-1]["Step"]) != a.nsteps:
        fail("last thermo row is not step %d" % a.nsteps)
    for r in rows:
        for k in ("heat", "heat[2]", "heat[4]", "KinEng", "rke"):
            if k in r and not math.isfinite(r[k]):
                fail("thermo %s not finite at step %d" % (k, r["Step"]))
    first, last = rows[0], rows[-1]
    print("thermo: stored %.6g -> %.6g J, added %.6g J, imbalance %.3g J" %
          (first["heat"], last["heat"], last["heat[2]"], last["heat[4]"]))
    if not last["heat"] > first["heat"] or not last["heat[2]"] > 0:
        fail("the hot surface put no heat in")
    if abs(last["heat[4]"]) > 1e-10 * max(abs(last["heat"]), 1.0):
        fail("ledger imbalance %.3g J" % last["heat[4]"])
    # DEM mass of the superquadric host = rho V of |x/a|^4 + |y/b|^4 + |z/c|^4 <= 1
    # (V = 8 abc G(1+1/n)^3 / G(1+3/n)); a sphere of the bounding radius would be 2.8 times heavier.
    vol = 8 * math.gamma(1.25) ** 3 / math.gamma(1.75) * 0.002 * 0.002 * 0.004
    mass = first["KinEng"] / 0.1 ** 2          # two atoms at |vz| = 0.1 m/s: KE = m v^2
    print("mass %.10g kg, rho V %.10g kg (rel %.2g); stored at T0 %.10g J, 2 m cp T0 %.10g J (rel %.2g)"
          % (mass, 2500 * vol, mass / (2500 * vol) - 1, first["heat"], 2 * mass * 1000 * 300,
             first["heat"] / (2 * mass * 1000 * 300) - 1))
    if abs(mass / (2500 * vol) - 1) > 1e-8:
        fail("DEM mass is not the superquadric's")
    if abs(first["heat"] / (2 * mass * 1000 * 300) - 1) > 1e-4:
        fail("stored heat at T0 is not m cp T0")

    atoms = atoms_by_id(read_dump(os.path.join(a.work, "sq_collision.dump"))[-1])
    if sorted(atoms) != [1, 2]:
        fail("atoms in the last snapshot: %s" % sorted(atoms))
    for i, rec in atoms.items():
        for k, v in rec.items():
            if not math.isfinite(v):
                fail("atom %d: %s = %r" % (i, k, v))
        print("atom %d: z %.6g vz %+.4g radius %.4g shapez %.4g  T mean %.6g min %.6g max %.6g "
              "centre %.6g surface %.6g  heat rate %.4g W" %
              (i, rec["z"], rec["vz"], rec["radius"], rec["shapez"], rec["f_heat[1]"],
               rec["f_heat[2]"], rec["f_heat[3]"], rec["f_heat[4]"], rec["f_heat[5]"],
               rec["f_heat[6]"]))
        if abs(rec["shapez"] - 0.004) > 1e-12 or rec["radius"] < 0.004 - 1e-12:
            fail("atom %d: shapez %g radius %g: not a superquadric atom" % (i, rec["shapez"],
                                                                          rec["radius"]))
    hot, cold = atoms[1], atoms[2]
    if not (hot["vz"] < 0 < cold["vz"]):
        fail("no collision: vz %g, %g" % (hot["vz"], cold["vz"]))
    if not (300 < hot["f_heat[1]"] < 400 and hot["f_heat[3]"] <= 400 + 1e-9
            and hot["f_heat[6]"] > 0):
        fail("hot particle out of range")
    if a.model != "none":  # heat came in through the superquadric contact during the collision
        # (the dump has 6 digits: the mean rises by less than that, the contact patch by more)
        if not (cold["f_heat[3]"] > 300.001 and cold["f_heat[2]"] >= 300 - 1e-9 and cold["f_heat[3]"] < 400):
            fail("contact heat: upper particle mean %.17g min %.17g max %.17g" %
                 (cold["f_heat[1]"], cold["f_heat[2]"], cold["f_heat[3]"]))
        print("contact_model %s: upper particle mean T %.9g K (was 300), max %.6g K"
              % (a.model, cold["f_heat[1]"], cold["f_heat[3]"]))
        print("PASS")
        return
    for k in ("f_heat[1]", "f_heat[2]", "f_heat[3]", "f_heat[4]", "f_heat[5]"):
        if abs(cold[k] - 300) > 1e-9:
            fail("adiabatic particle: %s = %.17g" % (k, cold[k]))
    if cold["f_heat[6]"] != 0:
        fail("adiabatic particle: heat rate %g" % cold["f_heat[6]"])
    print("PASS")


if __name__ == "__main__":
    main()
