#!/usr/bin/env python3
"""Thermal runaway map (docs/sources.md, "Runaway map"): the critical Frank-Kamenetskii parameter
delta_c of one particle against its Biot number, found by bisection on delta with ibd-solo
(zero-order Arrhenius source, Robin surface to a gas at T0), for a sphere, an m = 4
superquadric and a 3:1:1 body (m = 4), with the lumped (Semenov) prediction on the same plot.

Scales: L = 3 V / S (the sphere's radius; V, S of the particle's grid), Bi = h L / k,
delta = (E / (R T0^2)) rho Q A exp(-E / (R T0)) L^2 / k. With this L the lumped model is the
same for every shape: rho c_p V dT/dt = V q(T) - h S (T - T0) runs away above delta_c = 3 Bi / e
(Semenov, large activation energy). E / (R T0) = 200, so the large-activation-energy limit holds
to ~0.5 %. A run counts as a runaway when the hottest cell exceeds T0 by `--theta-stop` in units
of R T0^2 / E (subcritical particles stay below theta = 1.61 for the sphere, 1 lumped) within
100 slowest-mode times.

  /usr/bin/python3 post/runaway_map.py --solo build/src_fix_ibd/ibd-solo            # full map
  /usr/bin/python3 post/runaway_map.py --solo build/src_fix_ibd/ibd-solo --quick    # ctest check
"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import debian_python  # noqa: E402

GAS = 8.314462618
T0 = 300.0
E_RATIO = 200.0  # E / (R T0)
SHAPES = {"sphere": (1.0, 1.0, 1.0, 2.0), "m = 4 superquadric": (1.0, 1.0, 1.0, 4.0),
          "3:1:1 body (m = 4)": (3.0, 1.0, 1.0, 4.0)}
FK_SPHERE = 3.322  # Frank-Kamenetskii (Dirichlet surface, large activation energy), sphere


def solo(exe, shape, grid, extra):
    cmd = [exe, "--shape", ",".join("%g" % v for v in shape), "--grid", str(grid), "--k", "1",
           "--rho", "1", "--cp", "1", "--init", "%g" % T0, "--json", "--threads", "1"] + extra
    out = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    if out.returncode != 0:
        raise RuntimeError("ibd-solo failed (%d): %s\n%s" % (out.returncode, " ".join(cmd), out.stderr))
    return json.loads(out.stdout)


def length_scale(exe, shape, grid):
    d = solo(exe, shape, grid, ["--t-end", "0"])
    return 3.0 * d["volume_m3"] / d["surface_m2"]


def runs_away(exe, shape, grid, length, delta, biot, theta_stop):
    """One ibd-solo run at delta (biot None: Dirichlet surface at T0)."""
    rho_qa = delta * T0 / (E_RATIO * length ** 2) * math.exp(E_RATIO)  # k = 1
    # Slowest decay rate of the linear problem, ~ 1 / (1/(3 Bi) + 1/pi^2) / L^2 (alpha = 1).
    rate = (1.0 / (1.0 / (3.0 * biot) + 1.0 / math.pi ** 2) if biot else math.pi ** 2) / length ** 2
    t_end = 100.0 / rate
    bc = "all:dirichlet:%g" % T0 if biot is None else "all:robin:%.17g:%g" % (biot / length, T0)
    d = solo(exe, shape, grid, ["--t-end", "%.17g" % t_end, "--dt", "%.17g" % (t_end / 400),
                                "--scheme", "trbdf2", "--bc", bc,
                                "--arrhenius", "%.17g,1,%.17g" % (rho_qa, E_RATIO * GAS * T0),
                                "--stop-above", "%.17g" % (T0 * (1 + theta_stop / E_RATIO))])
    if abs(d["energy_rel_drift"]) > 1e-10:
        raise RuntimeError("ledger off: %g" % d["energy_rel_drift"])
    return d["stopped"]


def critical_delta(exe, shape, grid, biot, rel_tol, theta_stop):
    length = length_scale(exe, shape, grid)
    guess = 3 * biot / math.e if biot is not None else FK_SPHERE
    guess = min(guess, FK_SPHERE) if biot is not None else guess
    lo, hi = 0.6 * guess, 1.6 * guess
    while runs_away(exe, shape, grid, length, lo, biot, theta_stop):
        lo, hi = lo / 1.6, lo
    while not runs_away(exe, shape, grid, length, hi, biot, theta_stop):
        lo, hi = hi, hi * 1.6
    while hi / lo - 1 > rel_tol:
        mid = math.sqrt(lo * hi)
        if runs_away(exe, shape, grid, length, mid, biot, theta_stop):
            hi = mid
        else:
            lo = mid
    return math.sqrt(lo * hi)


def quick(a):
    """ctest: sphere, Dirichlet surface -> 3.322 within 2 %; Robin Bi = 0.01 -> 3 Bi / e within 3 %."""
    sphere = SHAPES["sphere"]
    dc_inf = critical_delta(a.solo, sphere, a.grid, None, 0.004, a.theta_stop)
    dc_low = critical_delta(a.solo, sphere, a.grid, 0.01, 0.004, a.theta_stop)
    semenov = 3 * 0.01 / math.e
    e_inf, e_low = dc_inf / FK_SPHERE - 1, dc_low / semenov - 1
    print("sphere grid %d: delta_c (Dirichlet) = %.4f vs %.3f (%+.2f %%); delta_c (Bi = 0.01) = %.5f vs "
          "3 Bi / e = %.5f (%+.2f %%)" % (a.grid, dc_inf, FK_SPHERE, 100 * e_inf, dc_low, semenov, 100 * e_low))
    ok = abs(e_inf) <= 0.02 and abs(e_low) <= 0.03
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


def full(a):
    debian_python.ensure()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    biots = [0.01, 0.03, 0.1, 0.3, 1, 3, 10, 100]
    rows = []
    for name, shape in SHAPES.items():
        for bi in biots + [None]:
            dc = critical_delta(a.solo, shape, a.grid, bi, a.rel_tol, a.theta_stop)
            rows.append((name, bi, dc))
            print("%-20s Bi = %-6s delta_c = %.4f  (Semenov %s)" % (
                name, "inf" if bi is None else "%g" % bi, dc, "-" if bi is None else "%.4f" % (3 * bi / math.e)),
                flush=True)
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with open(os.path.splitext(a.out)[0] + ".json", "w") as f:
        json.dump([{"shape": n, "biot": b, "delta_c": d} for n, b, d in rows], f, indent=1)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for (name, _), marker in zip(SHAPES.items(), "osd"):
        pts = [(b, d) for n, b, d in rows if n == name and b is not None]
        inf = [d for n, b, d in rows if n == name and b is None][0]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker + "-", label="%s (Bi -> inf: %.2f)" % (name, inf))
    bb = [biots[0] * 0.7, biots[-1] * 1.4]
    ax.plot(bb, [3 * b / math.e for b in bb], "k--", label="lumped (Semenov) 3 Bi / e")
    ax.axhline(FK_SPHERE, color="grey", lw=0.8, ls=":", label="sphere, Dirichlet: 3.32")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylim(0.005, 10)
    ax.set_xlabel("Biot number h L / k  (L = 3 V / S)")
    ax.set_ylabel("critical Frank-Kamenetskii delta_c")
    ax.set_title("Thermal runaway of one particle (ibd-solo, grid %d)" % a.grid)
    ax.text(0.02, 0.97, "below the curve: safe; above: the particle ignites\n"
            "lumped line above a curve: one-temperature model calls it safe,\nthe centre runs away",
            transform=ax.transAxes, va="top", fontsize=7.5)
    ax.legend(fontsize=7.5, loc="lower right")
    fig.tight_layout()
    fig.savefig(a.out, dpi=130)
    print("wrote", a.out)
    return 0


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--solo", required=True, help="ibd-solo executable")
    p.add_argument("--quick", action="store_true", help="sphere checks only (ctest)")
    p.add_argument("--grid", type=int, default=8)
    p.add_argument("--rel-tol", type=float, default=0.01, help="bisection: hi / lo - 1")
    p.add_argument("--theta-stop", type=float, default=6.0)
    p.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "img",
                                                 "runaway_map.png"))
    a = p.parse_args()
    return quick(a) if a.quick else full(a)


if __name__ == "__main__":
    sys.exit(main())
