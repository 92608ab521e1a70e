#!/usr/bin/python3
"""Stacked bar chart of fix ibd/superquadric's timing breakdown for a set of LIGGGHTS logs.

Every run of the fix ends with a table in the log (docs/performance.md, "Where the fix's time
goes"): seconds per section (min / avg / max over ranks) and the fix total. One bar per log: the
avg seconds per section, summed over the runs of that log (--run K: only the K-th run, from 0;
-1 the last); the LIGGGHTS `Loop time` of the same runs is drawn as a marker when present.

  post/timing_chart.py LOG [LOG ...] [--labels A,B,...] [--run K] [--out chart.png] [--check 0.05]

Prints the table of every log; --check TOL exits 1 when a table's sections do not add up to
its fix total within the relative tolerance TOL (or a log has no table).
"""
import argparse
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import debian_python  # noqa: E402

SECTIONS = ["Contact search", "Contact models", "Boundary conds", "Solve", "Statistics",
            "Communication", "Output", "Other"]
HEADER = re.compile(r"^Fix (\S+) ibd/superquadric timing \((\d+) thermal steps, (\d+) procs")
ROW = re.compile(r"^(.+?)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*$")
LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps")


def parse_log(path):
    """The tables of one log, in order: dicts with fix, thermal_steps, procs, rows
    {section: (min, avg, max, percent)} including "Fix total", and loop_s (the LIGGGHTS loop
    time printed after the table, or None)."""
    tables, current = [], None
    with open(path, errors="replace") as f:
        for line in f:
            line = line.rstrip("\n")
            m = HEADER.match(line)
            if m:
                current = {"fix": m.group(1), "thermal_steps": int(m.group(2)), "procs": int(m.group(3)),
                           "rows": {}, "loop_s": None}
                tables.append(current)
                continue
            m = LOOP.match(line)
            if m and tables and tables[-1]["loop_s"] is None:
                tables[-1]["loop_s"] = float(m.group(1))
                continue
            if current is None:
                continue
            m = ROW.match(line)
            if m and m.group(1) in SECTIONS + ["Fix total"]:
                current["rows"][m.group(1)] = tuple(float(m.group(k)) for k in range(2, 6))
                if m.group(1) == "Fix total":
                    current = None
    return tables


def closure(table):
    """Relative gap between the sum of the sections' avg seconds and the fix total."""
    total = table["rows"]["Fix total"][1]
    parts = sum(table["rows"][s][1] for s in SECTIONS)
    return abs(parts - total) / total if total > 0 else 0.0


def pick(tables, run):
    return tables if run is None else [tables[run]]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("logs", nargs="+")
    ap.add_argument("--labels", help="comma-separated bar labels (default: the log file names)")
    ap.add_argument("--run", type=int, help="only this run of each log (0 first, -1 last)")
    ap.add_argument("--out", default="timing_chart.png")
    ap.add_argument("--check", type=float, help="fail when sections and total differ by more than this")
    args = ap.parse_args()
    labels = args.labels.split(",") if args.labels else [os.path.basename(p) for p in args.logs]
    if len(labels) != len(args.logs):
        raise SystemExit("ERROR: --labels: %d labels for %d logs" % (len(labels), len(args.logs)))

    bars, loops, bad = [], [], False
    for path, label in zip(args.logs, labels):
        tables = parse_log(path)
        if not tables:
            print("%s: no fix ibd/superquadric timing table" % path)
            bad = True
            bars.append([0.0] * len(SECTIONS))
            loops.append(None)
            continue
        chosen = pick(tables, args.run)
        secs = [sum(t["rows"][s][1] for t in chosen) for s in SECTIONS]
        total = sum(t["rows"]["Fix total"][1] for t in chosen)
        loop = sum(t["loop_s"] for t in chosen) if all(t["loop_s"] is not None for t in chosen) else None
        gap = max(closure(t) for t in chosen)
        bars.append(secs)
        loops.append(loop)
        print("%s (%d run(s), %d thermal steps):" % (label, len(chosen), sum(t["thermal_steps"] for t in chosen)))
        for s, v in zip(SECTIONS, secs):
            print("  %-15s %10.4f s %6.2f %%" % (s, v, 100 * v / total if total > 0 else 0))
        print("  %-15s %10.4f s   (sections add up to it within %.2g; LIGGGHTS loop %s s)"
              % ("Fix total", total, gap, "%.4g" % loop if loop is not None else "-"))
        if args.check is not None and gap > args.check:
            print("FAIL: %s: sections differ from the fix total by %.3g > %g" % (path, gap, args.check))
            bad = True

    debian_python.ensure()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    data = np.array(bars)
    fig, ax = plt.subplots(figsize=(1.6 + 1.1 * len(labels), 4.5))
    bottom = np.zeros(len(labels))
    for k, s in enumerate(SECTIONS):
        ax.bar(labels, data[:, k], bottom=bottom, label=s, color=plt.cm.tab10(k))
        bottom += data[:, k]
    xs = [i for i, v in enumerate(loops) if v is not None]
    if xs:
        ax.plot(xs, [loops[i] for i in xs], "k_", markersize=28, mew=2, label="LIGGGHTS loop time")
    ax.set_ylabel("wall time (s, avg over ranks)")
    ax.set_title("fix ibd/superquadric: where the time goes")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    plt.setp(ax.get_xticklabels(), rotation=20, ha="right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print("wrote %s" % args.out)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
