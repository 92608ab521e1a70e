#!/usr/bin/python3
"""Runs the same decks with two liggghts-ibd binaries and says, per deck, whether every file the
deck writes (dumps, VTK) is byte-identical; where not, the largest relative difference between
the numbers of the two files. For "behaviour unchanged" checks of a refactoring (docs/testing.md).

  compare_binaries.py --old OLD_EXE --new NEW_EXE [--work DIR] [--decks NAME ...] [--list]

Default decks: the regression decks with reference dumps under tests/liggghts/reference
(ballistic, poured) and decks of contacts, walls, meshes, sources and tables at small settings. Exit status 0 when every file of
every deck is identical, 1 otherwise. Logs and screen output are not compared (they hold timings).
"""
import argparse
import filecmp
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "post"))
from liggghts_io import run_deck  # noqa: E402

INPUTS = os.path.join(ROOT, "liggghts_inputs")

# name: (deck, ranks, -var pairs). Paths are relative to liggghts_inputs/.
DECKS = {
    "ballistic": ("in.ballistic", 1, [("datafile", "data.ballistic")]),
    "ballistic_np2": ("in.ballistic", 2, [("datafile", "data.ballistic")]),
    "poured": ("in.poured_bed", 1, []),
    "two_spheres": ("in.two_spheres", 1, [("nsteps", "500")]),
    "contact_lattice": ("in.contact_lattice", 1, [("n", "2"), ("nsteps", "1000"), ("dumpevery", "250")]),
    "contact_pour": ("in.contact_pour", 1, [("nsteps", "5000")]),
    "wall_chain": ("in.wall_chain", 1, [("nsteps", "5000")]),
    "discharge": ("in.discharge", 1, []),
    "discharge_np2": ("in.discharge", 2, [("scheme", "rkl2")]),
    "generation_bed": ("in.generation_bed", 1, [("nsteps", "500")]),
    "heatgran_props": ("in.heatgran_props", 1, []),
    "single_tables": ("in.single_tables", 1, [("nsteps", "500")]),
    "single_tensor": ("in.single_tensor", 1, [("nsteps", "500")]),
    "impact": ("in.impact", 1, []),
    "mesh_floor": ("in.mesh_floor", 1, [("meshes", "meshes"), ("nsteps", "5000")]),
}
# Variables naming files or folders beside the decks: passed as absolute paths.
PATH_VARIABLES = ("datafile", "meshes")


def numbers(path):
    """The whitespace-separated words of a text file, as floats where they parse (else the word)."""
    words = []
    with open(path, errors="replace") as f:
        for w in f.read().split():
            try:
                words.append(float(w))
            except ValueError:
                words.append(w)
    return words


def largest_relative_difference(path_a, path_b):
    """Largest |a - b| / max(|a|, |b|) over the numbers of two text files with the same words
    in the same places; None when their layout differs (other words, other counts)."""
    a, b = numbers(path_a), numbers(path_b)
    if len(a) != len(b):
        return None
    worst = 0.0
    for x, y in zip(a, b):
        if isinstance(x, float) and isinstance(y, float):
            if x != y:
                worst = max(worst, abs(x - y) / max(abs(x), abs(y)))
        elif x != y:
            return None
    return worst


def written_files(work):
    """The files a run left in its folder, relative names, without log.* and screen.*."""
    found = []
    for folder, _, files in os.walk(work):
        for f in files:
            if not f.startswith(("log.", "screen.")):
                found.append(os.path.relpath(os.path.join(folder, f), work))
    return sorted(found)


def run_both(name, exes, work):
    """Runs one deck with each binary in WORK/NAME/{old,new}; returns their folders or None."""
    deck, ranks, variables = DECKS[name]
    resolved = [(k, os.path.join(INPUTS, v) if k in PATH_VARIABLES else v) for k, v in variables]
    folders = {}
    for side, exe in exes.items():
        folder = os.path.join(work, name, side)
        shutil.rmtree(folder, ignore_errors=True)
        rc, log = run_deck(exe, os.path.join(INPUTS, deck), folder, name, ranks, resolved, check=False)
        if rc != 0:
            print("%-16s %s binary exited with %d (see %s)" % (name, side, rc, log))
            return None
        folders[side] = folder
    return folders


def compare_deck(name, exes, work):
    """Prints one line per deck (and one per differing file); True when all files are identical."""
    folders = run_both(name, exes, work)
    if folders is None:
        return False
    old, new = written_files(folders["old"]), written_files(folders["new"])
    if old != new:
        print("%-16s FILES DIFFER: only old %s, only new %s"
              % (name, sorted(set(old) - set(new)), sorted(set(new) - set(old))))
        return False
    differing = [f for f in old if not filecmp.cmp(os.path.join(folders["old"], f),
                                                   os.path.join(folders["new"], f), shallow=False)]
    if not differing:
        print("%-16s identical: %d files (%s)" % (name, len(old), ", ".join(old[:4]) + (" ..." if len(old) > 4 else "")))
        return True
    print("%-16s DIFFERENT: %d of %d files" % (name, len(differing), len(old)))
    for f in differing:
        rel = largest_relative_difference(os.path.join(folders["old"], f), os.path.join(folders["new"], f))
        print("    %-40s %s" % (f, "layout differs" if rel is None else "largest relative difference %.3g" % rel))
    return False


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--old", help="the reference liggghts-ibd binary")
    p.add_argument("--new", help="the liggghts-ibd binary to check against it")
    p.add_argument("--work", default="compare_binaries_work", help="folder for the runs (default: %(default)s)")
    p.add_argument("--decks", nargs="+", choices=sorted(DECKS), default=list(DECKS), help="subset of the decks")
    p.add_argument("--list", action="store_true", help="print the decks and their settings, run nothing")
    a = p.parse_args(argv)
    if a.list:
        for name, (deck, ranks, variables) in DECKS.items():
            print("%-16s %s np %d %s" % (name, deck, ranks, " ".join("-var %s %s" % v for v in variables)))
        return 0
    if not a.old or not a.new:
        p.error("--old and --new are required (or --list)")
    exes = {"old": os.path.abspath(a.old), "new": os.path.abspath(a.new)}
    work = os.path.abspath(a.work)
    same = [compare_deck(name, exes, work) for name in a.decks]
    print("%d of %d decks byte-identical" % (sum(same), len(same)))
    return 0 if all(same) else 1


if __name__ == "__main__":
    sys.exit(main())
