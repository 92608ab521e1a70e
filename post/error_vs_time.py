#!/usr/bin/python3
"""Error against run time for one particle, and the cheapest setting that meets a tolerance.

Particle mode (the ibd-solo vocabulary; see docs/accuracy.md):

  /usr/bin/python3 post/error_vs_time.py --shape a,b,c,m[,n2] --k K --rho RHO --cp CP
      [--init T0] --bc PATCH:... [--bc ...] --t-end T [--dt DT] [--tol TOL]
      [--grids 8,12,16,24,32] [--ref-grids 16,24,32,48] [--quantities mean_T,center_T,surface_T]

  builds a reference (TR-BDF2 on --ref-grids, Richardson extrapolation at the observed order, with
  an estimated uncertainty), runs every scheme of ibd-solo over --grids and three steps (DT, DT/4,
  DT/16; explicit schemes at their own stable step), writes CSV + PNG (error against wall time)
  and prints the cheapest (grid, scheme, dt) whose error plus the reference's uncertainty is
  within --tol (kelvin, on every --quantities entry), then re-runs it to confirm.

Without --shape: the fixed two-case sweep of docs/integrators.md (unit sphere and m = 4,
1:1:0.5 body), as before:

Case 1 "sphere": unit sphere, T0 = 1, surface 0, t = 0.14, error against the series solution
(max_abs_err / l2_err over the cells, as ibd-solo --reference sphere reports them).
Case 2 "sq4": superquadric m = 4, a:b:c = 1:1:0.5, same conditions, t = 0.05. No series
exists; the reference is a grid-converged TR-BDF2 solution (Richardson extrapolation, p = 2, of
grids 32 and 48 at a small dt) of two scalars: max_abs_err = |centre_T - ref|, l2_err =
|mean_T - ref| (documented in docs/integrators.md).

Forward Euler is run to the end on grids where that is cheap; elsewhere its wall time is
estimated as (measured time per step, from a short run in the same sweep) x (steps needed), and
its error is taken from the most time-accurate run of the same grid; such rows have
estimated=1.

usage: /usr/bin/python3 post/error_vs_time.py [--quick] [--solo PATH] [--out DIR] [--threads N]
                                               [--replot CSV]
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time

SCHEMES = ["euler", "euler-fct", "rkl2", "implicit", "implicit-be", "trbdf2", "auto"]
EXPLICIT_FULL = ["euler", "euler-fct"]  # run at their own stable step, estimated when long
MAX_SWEEPS = 30000        # explicit runs estimated to need more kernel sweeps are skipped
EULER_FULL_STEPS = 30000  # forward Euler runs up to this many steps, beyond: estimated
EULER_PROBE_STEPS = 300

# The project's own build, whatever the working directory (README: `build/`).
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_SOLO = os.path.join(REPO, "build", "src_fix_ibd", "ibd-solo")


def solo(exe, args, threads):
    cmd = [exe] + args + ["--threads", str(threads), "--json"]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def case_args(case, grid, scheme, dt, t_end, precision="double"):
    shape = "1,1,1,2" if case == "sphere" else "1,1,0.5,4"
    a = ["--shape", shape, "--grid", str(grid), "--init", "1", "--bc", "all:dirichlet:0",
         "--t-end", repr(t_end), "--scheme", scheme, "--precision", precision]
    if dt is not None:
        a += ["--dt", repr(dt)]
    if case == "sphere":
        a += ["--reference", "sphere"]
    return a


def rkl2_sweeps(dt, dt_stable, steps):
    ratio = dt / dt_stable
    cap = 1000
    nsub = max(1, math.ceil(ratio / ((cap * cap + cap - 2) / 4)))
    r = ratio / nsub
    s = 2 if r <= 1 else max(2, math.ceil((math.sqrt(9 + 16 * r) - 1) / 2 - 1e-12))
    return steps * nsub * s


class Sweep:
    def __init__(self, exe, threads, out_rows):
        self.exe, self.threads, self.rows = exe, threads, out_rows
        self.refs = {}

    def errors(self, case, res):
        if case == "sphere":
            return res["max_abs_err"], res["l2_err"]
        ref_c, ref_m = self.refs["sq4"]
        return abs(res["center_T"] - ref_c), abs(res["mean_T"] - ref_m)

    def add(self, case, scheme, grid, dt, res, estimated=0, wall=None, err=None, steps=None,
            sweeps=None):
        e = err if err is not None else self.errors(case, res)
        row = dict(case=case, scheme=scheme, grid=grid, dt=dt,
                   steps=steps if steps is not None else res["steps"],
                   sweeps=sweeps if sweeps is not None else res["sweeps"],
                   wall_s=wall if wall is not None else res["wall_s"],
                   max_abs_err=e[0], l2_err=e[1], precision=res.get("precision", "double"),
                   estimated=estimated,
                   energy_rel_drift=res.get("energy_rel_drift", float("nan")))
        self.rows.append(row)
        print("  %-6s %-12s %-6s grid %3d dt %-10.4g steps %-9d sweeps %-10d wall %8.3f s  "
              "max %.3e  l2 %.3e%s" % (case, scheme, row["precision"], grid, dt, row["steps"], row["sweeps"],
                                         row["wall_s"], e[0], e[1],
                                         "  (estimated)" if estimated else ""), flush=True)

    def run(self, case, grid, scheme, dt, t_end, precision="double"):
        return solo(self.exe, case_args(case, grid, scheme, dt, t_end, precision), self.threads)

    def euler(self, case, grid, t_end, best_err, scheme="euler"):
        dt_stable = self.run(case, grid, scheme, None, 1e-30)["dt_stable"]
        # ten Gershgorin steps: the scheme sub-cycles them at its own limit, which `dt` reports
        h = self.run(case, grid, scheme, None, 10 * dt_stable)["dt"]
        need = math.ceil(t_end / h * (1 - 1e-12))
        if need <= EULER_FULL_STEPS:
            res = self.run(case, grid, scheme, None, t_end)
            self.add(case, scheme, grid, res["dt"], res)
            return
        short = self.run(case, grid, scheme, None, EULER_PROBE_STEPS * h)
        per_step = short["wall_s"] / short["steps"]
        self.add(case, scheme, grid, h, short, estimated=1, wall=per_step * need,
                 err=best_err, steps=need, sweeps=short["sweeps"] / short["steps"] * need)

    def grid(self, case, grid, t_end, plan):
        dt_stable = self.run(case, grid, "euler", None, 1e-30)["dt_stable"]
        best = None
        for entry in plan:
            scheme, nsteps = entry[0], entry[1]
            precision = entry[2] if len(entry) > 2 else "double"
            for n in nsteps:
                dt = t_end / n
                if scheme == "rkl2" and rkl2_sweeps(dt, dt_stable, n) > MAX_SWEEPS:
                    print("  %-6s rkl2 grid %d dt %.4g skipped (> %d sweeps)" %
                          (case, grid, dt, MAX_SWEEPS))
                    continue
                res = self.run(case, grid, scheme, dt, t_end, precision)
                self.add(case, scheme, grid, dt, res)
                if scheme == "trbdf2" and precision == "double" and (best is None or dt < best[0]):
                    best = (dt, self.errors(case, res))
        for scheme in EXPLICIT_FULL:
            self.euler(case, grid, t_end, best[1] if best else (float("nan"), float("nan")),
                       scheme)


def reference_sq4(exe, threads, t_end, grids):
    vals = []
    for g in grids:
        r = solo(exe, case_args("sq4", g, "trbdf2", t_end / 100, t_end), threads)
        vals.append((g, r["center_T"], r["mean_T"]))
    (g1, c1, m1), (g2, c2, m2) = vals
    f = (g2 / g1) ** 2
    ref = ((f * c2 - c1) / (f - 1), (f * m2 - m1) / (f - 1))
    print("sq4 reference (Richardson %d/%d): centre %.8f mean %.8f" % (g1, g2, ref[0], ref[1]))
    return ref


def pareto_front(pts):
    """Points sorted by time (first entry) that beat every faster point in error (second)."""
    front, best = [], float("inf")
    for p in sorted(pts):
        if p[1] < best:
            front.append(p)
            best = p[1]
    return front


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cases = sorted({r["case"] for r in rows})
    fig, axes = plt.subplots(1, len(cases), figsize=(6.5 * len(cases), 5), squeeze=False)
    for ax, case in zip(axes[0], cases):
        for scheme, prec in [(x, "double") for x in SCHEMES] + [("trbdf2", "float"),
                                                                 ("rkl2", "float")]:
            pts = sorted((r["wall_s"], r["max_abs_err"], r["estimated"]) for r in rows
                         if r["case"] == case and r["scheme"] == scheme and
                         r["precision"] == prec and r["max_abs_err"] > 0)
            if not pts:
                continue
            front = pareto_front(pts)
            line, = ax.loglog([p[0] for p in front], [p[1] for p in front], "--" if prec == "float" else "-",
                             label=scheme + (" (float)" if prec == "float" else ""))
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o", ms=4,
                      color=line.get_color())
            est = [p for p in pts if p[2]]
            if est:
                ax.loglog([p[0] for p in est], [p[1] for p in est], "x", ms=12,
                          color=line.get_color())
        ax.set_xlabel("wall time, s (x: estimated; lines: each scheme's Pareto front)")
        ax.set_ylabel("max abs error")
        ax.set_title({"sphere": "sphere cooling, t = 0.14 (series reference)",
                      "sq4": "m = 4, 1:1:0.5, t = 0.05 (grid-converged reference)"}[case])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def legacy_main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="smoke test: grids 8 and 12 only")
    ap.add_argument("--solo", default=DEFAULT_SOLO)
    ap.add_argument("--out", default="post/out")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--replot", metavar="CSV", help="only redraw the PNG from an existing CSV")
    a = ap.parse_args(argv)
    if a.replot:
        rows = list(csv.DictReader(open(a.replot)))
        for r in rows:
            for k in ("wall_s", "max_abs_err"):
                r[k] = float(r[k])
            r["estimated"] = int(r["estimated"])
        plot(rows, a.replot[:-4] + ".png")
        return 0
    os.makedirs(a.out, exist_ok=True)
    rows = []
    sw = Sweep(a.solo, a.threads, rows)
    start = time.time()
    if a.quick:
        grids = {"sphere": [8, 12], "sq4": [8]}
        sw.refs["sq4"] = reference_sq4(a.solo, a.threads, 0.05, [12, 16])
    else:
        grids = {"sphere": [8, 12, 16, 24, 32, 48], "sq4": [8, 16, 24, 32]}
        sw.refs["sq4"] = reference_sq4(a.solo, a.threads, 0.05, [32, 48])
    for case, t_end in (("sphere", 0.14), ("sq4", 0.05)):
        for g in grids[case]:
            small = g <= 16
            plan = [("trbdf2", [14, 56] + ([224] if small else [])),
                    ("implicit-be", [56, 560] if g <= 32 else [56]),
                    ("implicit", [56, 224] if g <= 32 else []),
                    ("rkl2", [14, 56] if g <= 24 else [14]),
                    ("auto", [56] if g <= 32 else []),
                    ("trbdf2", [14] if g in (8, 16, 32) else [], "float"),
                    ("rkl2", [14] if g in (8, 16, 32) else [], "float")]
            print("%s grid %d (%.0f s so far)" % (case, g, time.time() - start), flush=True)
            sw.grid(case, g, t_end, plan)
    name = "error_vs_time_quick" if a.quick else "error_vs_time"
    with open(os.path.join(a.out, name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    plot(rows, os.path.join(a.out, name + ".png"))
    print("wrote %s/%s.csv and .png in %.0f s" % (a.out, name, time.time() - start))


# ----------------------------------------------------------------------------------------------
# Particle mode: any shape, material and boundary, in ibd-solo's vocabulary (docs/accuracy.md).

QUANTITIES = ("mean_T", "center_T", "surface_T")
STEP_DIVISORS = (1, 4, 16)      # the intervals swept: DT, DT/4, DT/16
CELL_SWEEP_CAP = 3e8            # explicit work (cells x sweeps) beyond which a run is estimated
                                # (euler, euler-fct) or skipped (rkl2)
FINE_GRID_CELLS = 16 ** 3       # above this, fewer steps per scheme (cost of the sweep)
REPEAT_BELOW_S = 1.0            # shorter runs are repeated 3x and the least wall time kept
EXPLICIT = ("euler", "euler-fct")


def solo_schemes(exe):
    """The scheme names the binary knows, read off its own error message for an unknown one."""
    r = subprocess.run([exe, "--shape", "1,1,1,2", "--grid", "4", "--init", "1", "--t-end", "0",
                        "--scheme", "?"], capture_output=True, text=True)
    m = re.search(r"is not one of (\S+)", r.stderr)
    if not m:
        sys.exit("ERROR: --solo %s: cannot read its scheme list (%s)" % (exe, r.stderr.strip()))
    return m.group(1).split("|")


class Particle:
    """One particle case; runs ibd-solo on it at a (grid, scheme, interval)."""

    def __init__(self, a):
        self.exe, self.threads, self.t_end = a.solo, a.threads, a.t_end
        self.base = ["--shape", a.shape, "--k", repr(a.k), "--rho", repr(a.rho), "--cp", repr(a.cp),
                     "--init", repr(a.init)]
        for bc in a.bc:
            self.base += ["--bc", bc]
        if a.corner_width is not None:
            self.base += ["--corner-width", repr(a.corner_width)]
        self.check_arguments()
        self.series = is_series_sphere(a.shape, a.bc)
        self.data_range = data_range(a.init, a.bc)

    def check_arguments(self):
        """ibd-solo judges --shape, --bc, the material and --init itself (one place): a zero-time
        run on the smallest grid; its ERROR line, naming the argument, ends this script (exit 2)."""
        r = subprocess.run([self.exe] + self.args(4, "trbdf2", None, t_end=0.0), capture_output=True, text=True)
        if r.returncode != 0:
            why = [x for x in r.stderr.splitlines() if x.startswith("ERROR")] or [r.stderr.strip()]
            print(why[0], file=sys.stderr)
            sys.exit(2)

    def args(self, grid, scheme, dt, t_end=None, extra=()):
        a = self.base + ["--grid", str(grid), "--scheme", scheme,
                         "--t-end", repr(self.t_end if t_end is None else t_end)]
        if dt is not None:
            a += ["--dt", repr(dt)]
        return a + list(extra)

    def command(self, grid, scheme, dt):
        return " ".join(["ibd-solo"] + self.args(grid, scheme, dt) + ["--json"])

    def run(self, grid, scheme, dt, t_end=None, extra=()):
        """ibd-solo's JSON, or None (with the reason printed) when it stops with an error."""
        args = self.args(grid, scheme, dt, t_end, extra)
        try:
            res = solo(self.exe, args, self.threads)
            for _ in range(2):  # short runs: least of three wall times (the machine is shared)
                if res["wall_s"] >= REPEAT_BELOW_S:
                    break
                res["wall_s"] = min(res["wall_s"], solo(self.exe, args, self.threads)["wall_s"])
        except subprocess.CalledProcessError as e:
            why = [x for x in (e.stderr or "").splitlines() if x.startswith("ERROR")] or [str(e)]
            print("  grid %3d %-12s dt %-10s stopped: %s" % (grid, scheme, dt, why[0]))
            return None
        return res


def data_range(init, bcs):
    """(lo, hi) that every exact temperature stays in (maximum principle: initial value, Dirichlet
    values, Robin fluid temperatures), or None where a Neumann flux drives the particle."""
    temps = [init]
    for bc in bcs:
        kind = bc.split(":")
        if kind[1] == "neumann":
            return None
        temps.append(float(kind[2] if kind[1] == "dirichlet" else kind[3]))
    return min(temps), max(temps)


def is_series_sphere(shape, bcs):
    """a = b = c, m = 2 and one `all` Dirichlet/Robin rule: ibd-solo --reference sphere applies."""
    v = shape.split(",")
    return (len(v) == 4 and float(v[0]) == float(v[1]) == float(v[2]) and float(v[3]) == 2 and
            len(bcs) == 1 and bcs[0].split(":")[:2] in (["all", "dirichlet"], ["all", "robin"]))


# --- Richardson extrapolation over grids (h = 1/N: the grids are the same cube, refined) ---

def observed_order(h, f):
    """p with (f1-f2)/(f2-f3) = (h1^p-h2^p)/(h2^p-h3^p) for three grids, coarse to fine; None
    where the differences change sign or no p in [0.2, 6] fits (not in the asymptotic range)."""
    d1, d2 = f[0] - f[1], f[1] - f[2]
    if d1 * d2 <= 0:
        return None
    ratio = d1 / d2

    def g(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p) - ratio
    lo, hi = 0.2, 6.0
    if g(lo) * g(hi) > 0:
        return None
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def extrapolate(h_coarse, f_coarse, h_fine, f_fine, p):
    return f_fine + (f_fine - f_coarse) * h_fine ** p / (h_coarse ** p - h_fine ** p)


def linear_quadratic_limit(h, f):
    """R of f = R + c1 h + c2 h^2 through three grids: the alternative model of a mixed-order error."""
    import numpy as np
    return float(np.linalg.solve(np.array([[1.0, x, x * x] for x in h]), np.array(f))[0])


def richardson(grids, values, time_error):
    """Reference of one quantity: (value, uncertainty, observed order or None, how).

    With three or more grids: extrapolation of the two finest at the order observed on the three
    finest; the uncertainty is the largest difference to the other defensible limits (formal
    order 2; R + c1 h + c2 h^2 through the three finest) plus the time error of the reference
    runs. With two grids: order 2, uncertainty the whole correction."""
    h = [1.0 / g for g in grids]
    f = list(values)
    if len(f) < 2:
        raise SystemExit("ERROR: --ref-grids needs at least two grids")
    if max(f) - min(f) <= 1e-12 * max(1.0, abs(f[-1])):  # e.g. surface_T under Dirichlet data
        return f[-1], 0.0, None, "the same on every grid"
    if len(f) == 2:
        r = extrapolate(h[0], f[0], h[1], f[1], 2.0)
        return r, abs(r - f[1]) + time_error, None, "order 2, two grids"
    p = observed_order(h[-3:], f[-3:])
    alternatives = [extrapolate(h[-2], f[-2], h[-1], f[-1], 2.0), linear_quadratic_limit(h[-3:], f[-3:])]
    if p is None:
        alternatives.append(extrapolate(h[-2], f[-2], h[-1], f[-1], 1.0))
        r = alternatives[0]
        how = "not monotone: order 2 assumed"
    else:
        r = extrapolate(h[-2], f[-2], h[-1], f[-1], p)
        how = "observed order %.2f" % p
    return r, max(abs(r - x) for x in alternatives) + time_error, p, how


class Reference:
    """Grid-converged values of the quantities (TR-BDF2 at a small step on --ref-grids)."""

    def __init__(self, case, grids, steps, quantities, rows):
        self.quantities, self.grids = quantities, grids
        dt = case.t_end / steps
        runs = []
        for g in grids:
            extra = ["--reference", "sphere"] if case.series else []
            res = case.run(g, "trbdf2", dt, extra=extra)
            if res is None:
                raise SystemExit("ERROR: reference run on grid %d failed" % g)
            runs.append(res)
            rows.append(make_row("reference", "trbdf2", g, dt, res))
            print("  reference grid %3d: %s  (%.2f s)" % (
                g, "  ".join("%s %.8g" % (q, res[q]) for q in quantities), res["wall_s"]), flush=True)
        # time error of the reference runs: step doubling on the coarsest grid, order 2
        half = case.run(grids[0], "trbdf2", 2 * dt)
        self.time_error = {q: abs(runs[0][q] - half[q]) / 3.0 for q in quantities}
        self.value, self.uncertainty, self.order, self.how = {}, {}, {}, {}
        for q in quantities:
            r = richardson(grids, [x[q] for x in runs], self.time_error[q])
            self.value[q], self.uncertainty[q], self.order[q], self.how[q] = r
        self.series = runs[-1] if case.series else None
        self.dt = dt

    def report(self):
        print("reference: TR-BDF2, dt %.4g, grids %s, Richardson extrapolation" %
              (self.dt, "/".join(map(str, self.grids))))
        for q in self.quantities:
            print("  %-9s = %.8g +- %.2g K  (%s; time error of the reference %.1g K)" %
                  (q, self.value[q], self.uncertainty[q], self.how[q], self.time_error[q]))
        if self.series:
            s = self.series
            print("  series solution (sphere): center_T %.8g (reference - series %+.2g K), mean_T on "
                  "grid %d %.8g (%+.2g K)" % (s["ref_center_T"], self.value["center_T"] - s["ref_center_T"],
                                             self.grids[-1], s["ref_mean_T"],
                                             self.value["mean_T"] - s["ref_mean_T"]))


def make_row(role, scheme, grid, dt, res, estimated=0, wall=None, steps=None, sweeps=None):
    row = dict(role=role, scheme=scheme, grid=grid, dt=res.get("dt", dt) if scheme in EXPLICIT else dt,
               steps=res["steps"] if steps is None else steps,
               sweeps=res["sweeps"] if sweeps is None else sweeps,
               linear_iterations=res.get("linear_iterations", 0),
               wall_s=res["wall_s"] if wall is None else wall, estimated=estimated,
               energy_rel_drift=res.get("energy_rel_drift", float("nan")))
    for q in QUANTITIES + ("min_T", "max_T"):
        row[q] = res[q]
    return row


def explicit_rows(case, grid, scheme, t_end, best_time_accurate):
    """euler / euler-fct at their own stable step: run to the end when cheap, else estimated from a
    probe (time per step x steps needed; error of the grid's most time-accurate run)."""
    probe = case.run(grid, scheme, None, t_end=min(t_end, 100 * case.run(grid, scheme, None, 1e-30)["dt_stable"]))
    if probe is None:
        return []
    need = math.ceil(t_end / probe["dt"] * (1 - 1e-12))
    if need * grid ** 3 <= CELL_SWEEP_CAP:
        res = case.run(grid, scheme, None)
        return [make_row("sweep", scheme, grid, None, res)] if res else []
    if best_time_accurate is None:
        return []
    est = dict(best_time_accurate, dt=probe["dt"], energy_rel_drift=probe["energy_rel_drift"])
    return [make_row("sweep", scheme, grid, probe["dt"], est, estimated=1,
                     wall=probe["wall_s"] / probe["steps"] * need, steps=need,
                     sweeps=probe["sweeps"] / probe["steps"] * need)]


def sweep_grid(case, grid, schemes, dts):
    """Every scheme on one grid; the rows (not yet scored)."""
    fine = grid ** 3 > FINE_GRID_CELLS
    dt_stable = case.run(grid, "euler", None, 1e-30)["dt_stable"]
    rows, best = [], None
    for scheme in [s for s in schemes if s not in EXPLICIT]:
        for dt in dts[:2 if scheme == "trbdf2" else 1] if fine else dts:
            n = round(case.t_end / dt)
            if scheme == "rkl2" and rkl2_sweeps(dt, dt_stable, n) * grid ** 3 > CELL_SWEEP_CAP:
                print("  grid %3d rkl2         dt %-10.4g skipped (more than %.0e cell sweeps)" %
                      (grid, dt, CELL_SWEEP_CAP))
                continue
            res = case.run(grid, scheme, dt)
            if res is None:
                continue
            rows.append(make_row("sweep", scheme, grid, dt, res))
            if scheme == "trbdf2" and (best is None or dt < best[0]):
                best = (dt, res)
    for scheme in [s for s in schemes if s in EXPLICIT]:
        rows += explicit_rows(case, grid, scheme, case.t_end, best[1] if best else None)
    return rows


def score(rows, ref, bounds):
    """Errors per quantity against the reference, and the bound a recommendation is judged by:
    max(the run's error, its grid's time-converged error) + the reference uncertainty. The floor
    keeps a run whose time error happens to cancel its grid error at t-end from looking better
    than its grid is (it would not be at other times). excursion_K: how far the cells leave the
    range of the data (bounds), a lower bound of the run's pointwise error."""
    for r in rows:
        r["excursion_K"] = max(0.0, bounds[0] - r["min_T"], r["max_T"] - bounds[1]) if bounds else 0.0
        for q in ref.quantities:
            r["err_" + q] = abs(r[q] - ref.value[q])
    floor = {}
    for r in rows:  # per grid: the measured TR-BDF2 run of the smallest step
        if r["scheme"] == "trbdf2" and not r["estimated"]:
            if r["grid"] not in floor or r["dt"] < floor[r["grid"]]["dt"]:
                floor[r["grid"]] = r
    for r in rows:
        f = floor.get(r["grid"], r)
        for q in ref.quantities:
            r["bound_" + q] = max(r["err_" + q], f["err_" + q]) + ref.uncertainty[q]
        r["err_K"] = max(r["err_" + q] for q in ref.quantities)
        r["err_bound_K"] = max(r["bound_" + q] for q in ref.quantities)


def print_row(r):
    print("  %-9s grid %3d %-12s dt %-10.4g steps %-8d wall %9.3f s  err %.3e K (bound %.2e)%s%s" % (
        r["role"], r["grid"], r["scheme"], r["dt"], r["steps"], r["wall_s"], r["err_K"],
        r["err_bound_K"], "  leaves the data range by %.2g K" % r["excursion_K"] if r["excursion_K"] else "",
        "  (estimated)" if r["estimated"] else ""), flush=True)


def recommend(rows, ref, tol, quantities):
    """The cheapest measured setting whose bound is within tol on every one of `quantities`, on a
    grid coarser than the finest reference grid (whose error the reference cannot judge), whose
    cells leave the data range by at most tol."""
    ok = [r for r in rows if not r["estimated"] and r["grid"] < ref.grids[-1] and r["excursion_K"] <= tol
          and max(r["bound_" + q] for q in quantities) <= tol]
    return min(ok, key=lambda r: r["wall_s"]) if ok else None


def grid_needed(rows, ref, tol, q):
    """Where nothing meets tol on q: about the grid that would, from its least-error grid and the
    observed order; None where tol is below the reference's own uncertainty."""
    margin = tol - ref.uncertainty[q]
    if margin <= 0:
        return None
    best = min(rows, key=lambda r: r["err_" + q])
    p = ref.order[q] or 2.0
    return math.ceil(best["grid"] * max(1.0, best["err_" + q] / margin) ** (1 / p))


def describe(r, quantities):
    return "grid %d, scheme %s, dt %.6g: error %s, wall %.3g s" % (
        r["grid"], r["scheme"], r["dt"],
        ", ".join("%s %.2g K (bound %.2g)" % (q, r["err_" + q], r["bound_" + q]) for q in quantities),
        r["wall_s"])


def confirm(case, ref, pick, quantities, tol):
    """Re-run a recommended setting with ibd-solo; the failures (empty when it meets tol)."""
    dt = None if pick["scheme"] in EXPLICIT else pick["dt"]
    print("  %s" % case.command(pick["grid"], pick["scheme"], dt))
    again = case.run(pick["grid"], pick["scheme"], dt, extra=["--reference", "sphere"] if case.series else [])
    if again is None:
        return ["re-run of grid %d %s failed" % (pick["grid"], pick["scheme"])]
    bound = max(abs(again[q] - ref.value[q]) + ref.uncertainty[q] for q in quantities)
    print("  re-run: %s; error + reference uncertainty %.3g K: %s --tol %g K (wall %.3g s)" % (
        ", ".join("%s %.8g" % (q, again[q]) for q in quantities), bound,
        "meets" if bound <= tol else "MISSES", tol, again["wall_s"]))
    failures = [] if bound <= tol else ["re-run of grid %d %s misses --tol" % (pick["grid"], pick["scheme"])]
    if case.series and "center_T" in quantities:
        print("  re-run against the series solution: center_T error %.3g K" % abs(again["center_err"]))
        if abs(again["center_err"]) > tol:
            failures.append("re-run centre misses --tol against the series")
    return failures


def recommend_and_confirm(case, ref, rows, tol):
    """Prints the recommendation for all quantities together and for each on its own, re-runs
    them; returns the pick for all quantities (or None) and the failures."""
    usable = [r for r in rows if not r["estimated"] and r["grid"] < ref.grids[-1]]
    pick = recommend(rows, ref, tol, ref.quantities)
    failures, shown = [], [pick]
    print("recommendation (--tol %g K on %s):" % (tol, ", ".join(ref.quantities)))
    if pick:
        print("  " + describe(pick, ref.quantities))
        failures += confirm(case, ref, pick, ref.quantities, tol)
    else:
        print("  no swept setting meets it (error, floored at the grid's time-converged error, plus "
              "the reference uncertainty)")
        failures.append("no recommendation")
    if len(ref.quantities) > 1:
        for q in ref.quantities:
            one = recommend(rows, ref, tol, [q])
            if one is None:
                need = grid_needed(usable, ref, tol, q) if usable else None
                print("  %s alone: none; %s" % (q, "about grid %d would (observed order)" % need if need else
                                               "--tol is below its reference uncertainty %.2g K" %
                                               ref.uncertainty[q]))
            elif any(one is r for r in shown):
                print("  %s alone: %s (above)" % (q, describe(one, [q])))
            else:
                print("  %s alone: %s" % (q, describe(one, [q])))
                failures += confirm(case, ref, one, [q], tol)
                shown.append(one)
    return pick, failures


def plot_particle(rows, ref, tol, pick, title, path):
    """One panel per quantity: error against wall time, each scheme's Pareto front."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    qs = [q for q in ref.quantities if ref.uncertainty[q] > 0]  # not those the same on every grid
    fig, axes = plt.subplots(1, len(qs), figsize=(5.2 * len(qs), 4.8), squeeze=False)
    order = {s: i for i, s in enumerate(SCHEMES)}
    schemes = sorted({r["scheme"] for r in rows}, key=lambda s: order.get(s, 99))
    for ax, q in zip(axes[0], qs):
        for scheme in schemes:
            pts = [(r["wall_s"], r["err_" + q], r["estimated"], r["grid"]) for r in rows
                   if r["scheme"] == scheme and r["err_" + q] > 0 and r["role"] == "sweep"]
            if not pts:
                continue
            front = pareto_front(pts)
            line, = ax.loglog([p[0] for p in front], [p[1] for p in front], "-", label=scheme)
            for p in pts:
                ax.loglog(p[0], p[1], "x" if p[2] else "o", ms=9 if p[2] else 4, color=line.get_color())
            for p in front:
                ax.annotate(str(p[3]), (p[0], p[1]), fontsize=7, xytext=(3, 2), textcoords="offset points",
                            color=line.get_color())
        refs = [r for r in rows if r["role"] == "reference" and r["err_" + q] > 0]
        ax.loglog([r["wall_s"] for r in refs], [r["err_" + q] for r in refs], "s", mfc="none",
                  color="gray", label="reference runs")
        ax.axhline(tol, color="k", ls="--", lw=1, label="--tol %g K" % tol)
        low = min(ax.get_ylim()[0], 0.5 * ref.uncertainty[q])
        ax.axhspan(low, ref.uncertainty[q], color="gray", alpha=0.2, label="reference uncertainty")
        ax.set_ylim(bottom=low)
        if pick and pick["err_" + q] > 0:
            ax.loglog(pick["wall_s"], pick["err_" + q], "*", ms=15, color="gold", mec="k",
                      label="recommended")
        ax.set_xlabel("wall time, s")
        ax.set_ylabel("|%s - reference|, K" % q)
        ax.set_title("%s (%s)" % (q, ref.how[q]), fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title + "\nnumbers: grid; x: estimated (explicit at its stable step); "
                 "lines: each scheme's Pareto front", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def write_rows(rows, path):
    keys = list(rows[0].keys())
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def int_list(text):
    return sorted({int(x) for x in text.split(",")})


class ParticleArgumentParser(argparse.ArgumentParser):
    def error(self, message):
        """The project's form for bad input: `ERROR: argument ...`, exit status 2."""
        print("ERROR: " + ("argument " + message if message.startswith("--") else message), file=sys.stderr)
        sys.exit(2)


def particle_args(argv):
    ap = ParticleArgumentParser(
        prog="error_vs_time.py", description="Error against run time for one particle (docs/accuracy.md).")
    ap.add_argument("--shape", required=True, help="a,b,c,m[,n2] as ibd-solo")
    ap.add_argument("--k", type=float, default=1.0)
    ap.add_argument("--rho", type=float, default=1.0)
    ap.add_argument("--cp", type=float, default=1.0)
    ap.add_argument("--init", type=float, default=300.0, help="initial temperature, K (default 300)")
    ap.add_argument("--bc", action="append", required=True, help="PATCH:dirichlet:T | ... as ibd-solo")
    ap.add_argument("--corner-width", type=float)
    ap.add_argument("--t-end", type=float, required=True)
    ap.add_argument("--dt", type=float, help="largest interval swept (default t-end/8); also /4, /16")
    ap.add_argument("--tol", type=float, default=0.1, help="K, on every quantity (default 0.1)")
    ap.add_argument("--grids", type=int_list, default=[8, 12, 16, 24, 32])
    ap.add_argument("--ref-grids", type=int_list, default=[16, 24, 32, 48])
    ap.add_argument("--ref-steps", type=int, default=40, help="TR-BDF2 steps of the reference runs")
    ap.add_argument("--quantities", default=",".join(QUANTITIES),
                    help="what the error is of (default all of %s)" % ",".join(QUANTITIES))
    ap.add_argument("--schemes", help="comma list (default: every scheme ibd-solo knows)")
    ap.add_argument("--solo", default=DEFAULT_SOLO)
    ap.add_argument("--out", default=os.path.join(REPO, "post", "out"))
    ap.add_argument("--name", default="error_vs_time_particle", help="CSV/PNG file name")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--check", action="store_true",
                    help="exit 1 unless the re-run recommendation meets --tol (and, with "
                         "--expect-order / a series sphere, those checks hold)")
    ap.add_argument("--expect-order", help="LO,HI: with --check, every observed order in [LO, HI]")
    # '--bc -x:...' would read as an option: glue such values to their flag first
    glued, i = [], 0
    while i < len(argv):
        if argv[i] == "--bc" and i + 1 < len(argv):
            glued.append("--bc=" + argv[i + 1])
            i += 2
        else:
            glued.append(argv[i])
            i += 1
    a = ap.parse_args(glued)
    a.quantities = [q.strip() for q in a.quantities.split(",")]
    for q in a.quantities:
        if q not in QUANTITIES:
            ap.error("--quantities: '%s' is not one of %s" % (q, ",".join(QUANTITIES)))
    if not os.path.exists(a.solo):
        ap.error("--solo: %s not found (build it: cmake --build build --target ibd-solo)" % a.solo)
    if not a.t_end > 0:
        ap.error("--t-end must be > 0")
    if a.dt is None:
        a.dt = a.t_end / 8
    if not (0 < a.dt <= a.t_end):
        ap.error("--dt must be in (0, --t-end]")
    if not a.tol > 0:
        ap.error("--tol must be > 0")
    if min(a.grids + a.ref_grids) < 4:
        ap.error("--grids / --ref-grids: a grid is at least 4")
    return a


def particle_main(argv):
    a = particle_args(argv)
    start = time.time()
    case = Particle(a)
    known = solo_schemes(a.solo)
    schemes = known if a.schemes is None else a.schemes.split(",")
    for s in schemes:
        if s not in known:
            sys.exit("ERROR: --schemes: '%s' is not one of %s" % (s, "|".join(known)))
    rows = []
    print("reference runs (grids %s, %d TR-BDF2 steps)" % ("/".join(map(str, a.ref_grids)), a.ref_steps),
          flush=True)
    ref = Reference(case, a.ref_grids, a.ref_steps, a.quantities, rows)
    ref.report()
    dts = [min(a.t_end, a.dt) / d for d in STEP_DIVISORS]
    dts = [a.t_end / max(1, round(a.t_end / dt)) for dt in dts]  # whole intervals up to t-end
    for g in a.grids:
        print("grid %d (%.0f s so far)" % (g, time.time() - start), flush=True)
        new = sweep_grid(case, g, schemes, dts)
        score(rows + new, ref, case.data_range)
        for r in new:
            print_row(r)
        rows += new
    score(rows, ref, case.data_range)
    os.makedirs(a.out, exist_ok=True)
    csv_path, png_path = (os.path.join(a.out, a.name + ext) for ext in (".csv", ".png"))
    write_rows(rows, csv_path)
    pick, failures = recommend_and_confirm(case, ref, rows, a.tol)
    if a.check:
        failures += check_reference(ref, a.expect_order)
    title = "%s, k %g, rho %g, cp %g, %s, T0 %g K, t = %g s" % (
        a.shape, a.k, a.rho, a.cp, " ".join(a.bc), a.init, a.t_end)
    plot_particle(rows, ref, a.tol, pick, title, png_path)
    print("wrote %s and %s in %.0f s" % (csv_path, png_path, time.time() - start))
    if a.check:
        for f in failures:
            print("CHECK FAILED: " + f)
        print("checks %s" % ("failed" if failures else "passed"))
        return 1 if failures else 0
    return 0


def check_reference(ref, expect_order):
    """--check: the reference itself (observed orders, and the series where one exists)."""
    failures = []
    if expect_order:
        lo, hi = (float(x) for x in expect_order.split(","))
        for q in ref.quantities:
            p = ref.order[q]
            if ref.uncertainty[q] == 0:
                continue  # the same on every grid: no order to observe
            if p is None or not lo <= p <= hi:
                failures.append("observed order of %s %s not in [%g, %g]" % (q, p, lo, hi))
    if ref.series:
        # the series centre value is exact: the reference must hold it within its uncertainty
        d = abs(ref.value["center_T"] - ref.series["ref_center_T"])
        if d > ref.uncertainty["center_T"]:
            failures.append("series centre %.8g outside reference %.8g +- %.2g" % (
                ref.series["ref_center_T"], ref.value["center_T"], ref.uncertainty["center_T"]))
    return failures


def main():
    argv = sys.argv[1:]
    if any(x == "--shape" or x.startswith("--shape=") for x in argv):
        return particle_main(argv)
    return legacy_main(argv)


if __name__ == "__main__":
    sys.exit(main())
