#!/usr/bin/python3
"""Head-on impact (liggghts_inputs/in.impact) against Sun & Chen (1988), docs/method.md section 4.7.

  impact_check.py --exe LIGGGHTS_IBD --deck in.impact --work DIR [--v 0.5 2.0] [--tol 0.3]
                  [--grid 8 16 24] [--grid-tol 0.03]

Heat exchanged = m c_p (mean T of the cold sphere after the collision - 300 K); Sun & Chen:
Q = 0.87 dT pi a_max^2 t_c^(1/2) / (2 (rho c k)^(-1/2)) with the Hertz a_max and t_c of the
deck's spheres at the impact speed. Exit 0 when every speed and grid is within the tolerance
and, per speed, the heat changes by at most --grid-tol across the grids (the contact lasts far
less than a cell's diffusion time, so the heat is the sub-grid model's and must not depend on the
grid).
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
from liggghts_io import deck_arguments, deck_constants, read_dump, run_deck, snapshot_columns  # noqa: E402

def sun_chen(deck, v):
    """Sun & Chen's heat and the sphere mass for the deck's spheres (its own constants) at speed v."""
    c = deck_constants(deck)
    R, RHO, CP, K, DT = c["R"], c["density"], c["thermalCapacity"][0], c["thermalConductivity"][0], c["dT"]
    E, NU = c["youngsModulus"][0], c["poissonsRatio"][0]
    mass = RHO * 4.0 / 3.0 * math.pi * R ** 3
    r_eff, m_eff, e_eff = R / 2, mass / 2, E / (2 * (1 - NU * NU))
    delta_max = (15 * m_eff * v * v / (16 * e_eff * math.sqrt(r_eff))) ** 0.4
    t_c = 2.94 * delta_max / v
    a_max = math.sqrt(r_eff * delta_max)
    return 0.87 * DT * math.pi * a_max ** 2 * math.sqrt(t_c) / (2 / math.sqrt(RHO * CP * K)), mass


def main():
    p = deck_arguments()
    p.add_argument("--v", type=float, nargs="+", default=[0.5, 2.0])
    p.add_argument("--tol", type=float, default=0.3)
    p.add_argument("--grid", type=int, nargs="+", default=[8])
    p.add_argument("--grid-tol", type=float, default=0.03)
    a = p.parse_args()
    ok = True
    for v in a.v:
        ratios = []
        for grid in a.grid:
            work = os.path.join(a.work, "v%g_grid%d" % (v, grid))
            rc, _ = run_deck(a.exe, a.deck, work, "impact", 1, [("v", v), ("grid", grid)], check=False,
                             cwd=os.path.dirname(a.deck))
            if rc != 0:
                print("FAIL: v = %g grid %d: liggghts-ibd exited %d" % (v, grid, rc))
                return 1
            snaps = read_dump(os.path.join(work, "impact.dump"))
            first, last = snapshot_columns(snaps[0]), snapshot_columns(snaps[-1])
            cold = list(last["id"]).index(2)
            expected, mass = sun_chen(a.deck, v)
            exchanged = mass * deck_constants(a.deck)["thermalCapacity"][0] * (last["f_heat[1]"][cold] - first["f_heat[1]"][cold])
            separating = last["vx"][cold] > 0 and abs(last["f_heat[6]"][cold]) == 0.0
            ratios.append(exchanged / expected)
            print("v = %g m/s grid %d: exchanged %.4e J, Sun & Chen %.4e J, ratio %.3f, rebound vx %.4f" %
                  (v, grid, exchanged, expected, ratios[-1], last["vx"][cold]))
            ok &= separating and abs(ratios[-1] - 1) <= a.tol
        change = max(ratios) / min(ratios) - 1
        print("v = %g m/s: change across grids %s: %.2f %%" % (v, a.grid, 100 * change))
        ok &= change <= a.grid_tol
    print("impact: %d passed, %d failed" % ((1, 0) if ok else (0, 1)))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
