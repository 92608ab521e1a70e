#!/usr/bin/env python3
"""Reactive bed (liggghts_inputs/in.reactive_bed, docs/sources.md "Reactive bed"): runs the deck
resolved (lumped 0) and lumped (lumped 1) and plots the centre and surface temperatures of the
three hottest particles of each run against time, on a logarithmic axis of T - T0.

  /usr/bin/python3 post/reactive_bed.py --exe build/src_fix_ibd/liggghts/liggghts-ibd \
      [--work /tmp/reactive_bed] [--out docs/img/reactive_bed.png] [--check]

The resolved run ends at its thermal runaway: the deck's `stop_above` stops it with an ERROR
naming the atom and step once a hottest cell passes 2000 K. --check asserts the outcome (ctest).
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import debian_python  # noqa: E402

debian_python.ensure()
import numpy as np  # noqa: E402
import liggghts_io  # noqa: E402

T0 = 500.0
DT = 1e-3  # DEM timestep of the deck, s


def run(exe, work, lumped):
    """One run of the deck; the resolved one is expected to stop at its runaway (stop_above)."""
    deck = os.path.join(HERE, "..", "liggghts_inputs", "in.reactive_bed")
    rc, log = liggghts_io.run_deck(exe, deck, work, "reactive_bed_%d" % lumped, variables=[("lumped", lumped)],
                                   check=bool(lumped))
    snaps = liggghts_io.read_dump(os.path.join(work, "reactive_bed_%d.dump" % lumped))
    t = np.array([s[0] * DT for s in snaps])
    cols = [liggghts_io.snapshot_columns(s) for s in snaps]
    ids = cols[0]["id"]
    centre = np.array([c["f_heat[4]"] for c in cols])   # (time, atom)
    surface = np.array([c["f_heat[5]"] for c in cols])
    return t, ids, centre, surface, log, rc


def ledger(log):
    return liggghts_io.max_abs(liggghts_io.thermo_rows(log), "heat[6]")


def check(name, ok, text):
    print("%s %s: %s" % ("PASS" if ok else "FAIL", name, text))
    return ok


def checks(runs):
    """What the deck is for, asserted (ctest reactive_bed): the lumped bed runs to the end hot but
    safe with its ledger closed; the resolved bed stops at a thermal runaway (stop_above) named by
    atom id and step, after its hottest centre ran well above that particle's surface."""
    ok = True
    t, ids, centre, surface, log, rc = runs["lumped"]
    rise = centre[-1].max() - T0
    ok &= check("lumped", rc == 0 and t[-1] >= 5.999 and 1.0 < rise < 20.0 and
                np.allclose(centre, surface, rtol=0, atol=1e-9) and ledger(log) <= 1e-10,
                "exit %d, ends at %.3g s, hottest %.3g K above the gas, centre = surface, ledger %.3g"
                % (rc, t[-1], rise, ledger(log)))
    t, ids, centre, surface, log, rc = runs["resolved"]
    stop = [l for l in liggghts_io.log_errors(log) if "thermal runaway of atom id" in l]
    k = int(np.argmax(centre[-1]))
    gap = centre[-1, k] - surface[-1, k]
    ok &= check("resolved", rc != 0 and len(stop) == 1 and 1.0 < t[-1] < 6.0 and gap > 20.0
                and ledger(log) <= 1e-10,
                "exit %d, %s; last dump at %.3g s: hottest centre %.4g K, its surface %.4g K; ledger %.3g"
                % (rc, stop[0][:120] if stop else "no runaway message", t[-1], centre[-1, k],
                   surface[-1, k], ledger(log)))
    return ok


def plot(runs, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.6, 4.4))
    for lumped, style, name in ((0, "-", "resolved"), (1, "--", "lumped")):
        t, ids, centre, surface, log, rc = runs[name]
        # the hottest at the end, or at ignition for a run that ran away
        end = min(len(t) - 1, int(np.argmax(centre.max(axis=1) > T0 + 200)) or len(t) - 1)
        hottest = np.argsort(centre[end])[::-1][:3]
        print("%s: ledger max |f_heat[6]| %.3g; hottest ids %s; final centre %s K, surface %s K" % (
            name, ledger(log), [int(ids[k]) for k in hottest],
            ["%.4g" % centre[-1, k] for k in hottest], ["%.4g" % surface[-1, k] for k in hottest]))
        for n, k in enumerate(hottest):
            ax.plot(t, np.maximum(centre[:, k] - T0, 1e-3), style, color="C%d" % (2 * lumped),
                    label="%s, centre" % name if n == 0 else None, lw=1.2)
            ax.plot(t, np.maximum(surface[:, k] - T0, 1e-3), style, color="C%d" % (2 * lumped + 1),
                    label="%s, surface" % name if n == 0 else None, lw=0.9)
    ax.set_yscale("log")
    ax.set_ylim(0.1, 1e4)
    ax.set_xlabel("time, s")
    ax.set_ylabel("T - T0, K  (T0 = gas = initial = 500 K)")
    ax.set_title("27 reactive superquadrics, Bi = 3, delta = 2.5: three hottest particles")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=130)
    print("wrote", out)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--exe", required=True)
    p.add_argument("--work", default="/tmp/reactive_bed")
    p.add_argument("--out", default=os.path.join(HERE, "..", "docs", "img", "reactive_bed.png"))
    p.add_argument("--check", action="store_true", help="assert the outcome (ctest), no plot")
    a = p.parse_args()
    a.exe = os.path.abspath(a.exe)
    os.makedirs(a.work, exist_ok=True)
    runs = {name: run(a.exe, a.work, lumped) for lumped, name in ((0, "resolved"), (1, "lumped"))}
    if a.check:
        return 0 if checks(runs) else 1
    plot(runs, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
