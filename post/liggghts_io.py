"""Running LIGGGHTS decks and reading what they write: the one home of the deck command line,
the thermo tables of a log and `dump custom` snapshots (used by the post/ plots and every deck
test under tests/). numpy is needed only by the dump readers and `last_thermo`."""
import argparse
import os
import re
import subprocess
import sys

_INTEGER = re.compile(r"-?\d+")


# ---- running a deck ------------------------------------------------------------------------

def mpirun_prefix(ranks, mpiexec="mpirun"):
    """`mpirun -np N` with the flags a root shell and an oversubscribed 2-core machine need."""
    if ranks <= 1:
        return []
    cmd = [mpiexec, "-np", str(ranks)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    if ranks > 2:
        cmd.append("--oversubscribe")
    return cmd


def deck_command(exe, deck, log, ranks=1, variables=(), mpiexec="mpirun"):
    """The command line of one deck run: errors go to the -log file (docs/liggghts.md)."""
    cmd = mpirun_prefix(ranks, mpiexec) + [exe, "-in", deck, "-log", log, "-echo", "none"]
    for name, value in variables:
        cmd += ["-var", name, str(value)]
    return cmd


def deck_arguments(**parser_options):
    """The argument parser of a deck test, with the three arguments every one takes: --exe (the
    liggghts-ibd binary), --deck and --work (the folder for the run), all required."""
    p = argparse.ArgumentParser(**parser_options)
    p.add_argument("--exe", required=True, help="the liggghts-ibd binary")
    p.add_argument("--deck", required=True, help="the LIGGGHTS input deck")
    p.add_argument("--work", required=True, help="the folder the runs write to")
    return p


def run_deck(exe, deck, work, tag, np_=1, variables=(), check=True, cwd=None, threads="1", mpiexec="mpirun"):
    """Runs `deck` with `-var out WORK` and the given variables, screen to WORK/screen.TAG and log
    to WORK/log.TAG, OMP_NUM_THREADS=threads (None: inherited). With check, a non-zero exit
    prints the end of the log and exits 1. Returns (exit status, log path)."""
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "log." + tag)
    cmd = deck_command(exe, deck, log, np_, [("out", work)] + list(variables), mpiexec)
    env = dict(os.environ)
    if threads is not None:
        env["OMP_NUM_THREADS"] = str(threads)
    with open(os.path.join(work, "screen." + tag), "w") as screen:
        rc = subprocess.call(cmd, stdout=screen, stderr=subprocess.STDOUT, env=env, cwd=cwd or work)
    if check and rc != 0:
        print("FAIL: %s exited with %d; see %s" % (" ".join(cmd), rc, log))
        print(open(log, errors="replace").read()[-3000:] if os.path.exists(log) else "(no log)")
        sys.exit(1)
    return rc, log


def log_errors(log):
    """The `ERROR` lines of a log (empty when the file is missing)."""
    if not os.path.exists(log):
        return []
    return [l for l in open(log, errors="replace").read().splitlines() if l.startswith("ERROR")]


# ---- a deck's own constants -----------------------------------------------------------------

def _number(word):
    try:
        return float(word)
    except ValueError:
        return None


def deck_constants(deck):
    """The numbers a deck sets itself, for the tests that check against them (so that the
    expectation moves with the deck instead of being copied into a runner):
      - `variable NAME index|equal NUMBER`: {NAME: NUMBER} (expressions are left out);
      - `fix ID all property/global NAME peratomtype V1 V2 ...`: {NAME: [V1, V2, ...]} (per type);
      - `set ... density RHO`: {"density": RHO} (the last such line); `timestep DT`: {"timestep": DT};
      - `# expect NAME = NUMBER` header lines: {NAME: NUMBER}, for what the deck does not state as
        a number of its own (e.g. a temperature difference set by an atom-style formula)."""
    found = {}
    for line in open(deck, errors="replace"):
        w = line.split()
        if len(w) >= 5 and w[:2] == ["#", "expect"] and w[3] == "=" and _number(w[4]) is not None:
            found[w[2]] = _number(w[4])
        elif len(w) == 4 and w[0] == "variable" and w[2] in ("index", "equal") and _number(w[3]) is not None:
            found.setdefault(w[1], _number(w[3]))  # index: the first definition wins, as in LIGGGHTS
        elif len(w) >= 6 and w[0] == "fix" and w[3] == "property/global" and w[5] == "peratomtype":
            found[w[4]] = [_number(v) for v in w[6:]]
        elif len(w) == 2 and w[0] == "timestep" and _number(w[1]) is not None:
            found["timestep"] = _number(w[1])
        elif w and w[0] == "set" and "density" in w[:-1]:
            found["density"] = _number(w[w.index("density") + 1])
    return found


# ---- thermo tables -------------------------------------------------------------------------

def thermo_blocks(log, value=float):
    """The thermo tables of a log, one per `run`: a list of blocks, each a list of
    {column: value} rows (a row starts with its integer step and has one value per column).
    value=str keeps the printed words (bit-for-bit comparisons of %.17g output)."""
    blocks, head = [], None
    for line in open(log, errors="replace"):
        w = line.split()
        if w and w[0] == "Step":
            head = w
            blocks.append([])
        elif line.startswith("Loop time"):
            head = None
        elif head and w and len(w) == len(head) and _INTEGER.fullmatch(w[0]):
            try:
                blocks[-1].append(dict(zip(head, map(value, w))))
            except ValueError:
                pass
    return blocks


def thermo_rows(log, value=float):
    """Every thermo row of a log, all runs in order."""
    return [row for block in thermo_blocks(log, value) for row in block]


def last_thermo(log):
    """Columns of the last non-empty thermo table of a log: {name: numpy array}."""
    import numpy as np
    rows = [b for b in thermo_blocks(log) if b][-1]
    return {name: np.array([r[name] for r in rows]) for name in rows[0]}


def max_abs(rows, column):
    """Largest |value| of a thermo column over the rows that have it (0 when none do)."""
    return max((abs(r[column]) for r in rows if column in r), default=0.0)


# ---- dump custom ---------------------------------------------------------------------------

def read_dump(path):
    """List of (timestep, columns, rows) per snapshot; rows are numpy float arrays."""
    import numpy as np
    snaps = []
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            natoms = int(lines[i + 3])
            j = i + 4
            while not lines[j].startswith("ITEM: ATOMS"):
                j += 1
            cols = lines[j].split()[2:]
            rows = [np.array([float(v) for v in lines[j + 1 + k].split()]) for k in range(natoms)]
            snaps.append((step, cols, rows))
            i = j + 1 + natoms
        else:
            i += 1
    return snaps


def snapshot_columns(snapshot):
    """{column name: numpy array over atoms} of one snapshot from read_dump."""
    import numpy as np
    _, cols, rows = snapshot
    table = np.array(rows).reshape(len(rows), len(cols))
    return {c: table[:, k] for k, c in enumerate(cols)}


def atoms_by_id(snapshot):
    """{atom id: {column: value}} of one snapshot from read_dump."""
    _, cols, rows = snapshot
    k = cols.index("id")
    return {int(r[k]): dict(zip(cols, map(float, r))) for r in rows}


def local_dump_entries(path):
    """Number of entries in the last snapshot of a `dump local` file (None when there is none)."""
    if not os.path.exists(path):
        return None
    lines = open(path).read().splitlines()
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: NUMBER OF ENTRIES")]
    return int(lines[starts[-1] + 1]) if starts else None
