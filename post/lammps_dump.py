"""Reading LIGGGHTS `dump custom` text files (shared by post/ plots and tests/liggghts)."""
import numpy as np


def read_dump(path):
    """List of (timestep, columns, rows) per snapshot; rows are numpy float arrays."""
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
    _, cols, rows = snapshot
    table = np.array(rows).reshape(len(rows), len(cols))
    return {c: table[:, k] for k, c in enumerate(cols)}
