#!/usr/bin/python3
"""Damaged and mismatched restart files through liggghts-ibd (liggghts_inputs/in.restart_damage).

  restart_damage.py --exe E --deck D --work W

Writes one restart file (np 1; 8 spheres with open contacts), then reads it back: unchanged (must
run), with records of chosen atoms damaged in the file (a contact count of 1e7, a cleared body
flag, NaN in the ledger, a shortened field, a huge length, one bit flip), and with the fix
re-specified (grid, shape, precision, contact model). Each damaged or mismatched read must end
in an ERROR that names the atom id and the fault, never a signal or a sanitizer report.
The per-atom records are found in the file by their format tag (restart_record.hpp).
"""
import math
import os
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
from liggghts_io import deck_arguments, run_deck  # noqa: E402

FORMAT_TAG = 466616322.0  # record::kFormat
HEADER = 17               # record::kHeader
AVEC = 17                 # atom_style granular: length, x, tag, type, mask, image, v, radius, rmass, density, omega
GRID = 6                  # the deck's default grid
CELLS = GRID ** 3
SANITIZER_MARKS = ("AddressSanitizer", "LeakSanitizer", "runtime error:", "Segmentation fault", "signal ")


def d_at(data, pos):
    return struct.unpack_from("<d", data, pos)[0]


def whole(v, lo, hi):
    return math.isfinite(v) and v == math.floor(v) and lo <= v <= hi


def owning_atom(data, rec):
    """(tag) of the atom record that holds our record at byte offset rec: its start is found by
    walking forward over the extra records of the fixes stored before ours."""
    for j in range(0, 4096):
        start = rec - 8 * (AVEC + j)
        if start < 0:
            break
        if not whole(d_at(data, start), AVEC + HEADER, 1e7):
            continue
        tag = struct.unpack_from("<q", data, start + 32)[0]
        if not 1 <= tag <= 10 ** 6:
            continue
        q = start + 8 * AVEC
        while q < rec and whole(d_at(data, q), 1, 1e7):
            q += 8 * int(d_at(data, q))
        if q == rec:
            return tag
    raise RuntimeError("no atom record around offset %d" % rec)


def records(data):
    """{atom tag: byte offset of its fix ibd/superquadric record}."""
    out, pos, tag_bytes = {}, 0, struct.pack("<d", FORMAT_TAG)
    while True:
        pos = data.find(tag_bytes, pos)
        if pos < 0:
            return out
        rec = pos - 8
        if rec >= 0 and whole(d_at(data, rec), HEADER, 1e7):
            out[owning_atom(data, rec)] = rec
        pos += 8


def set_entry(data, rec, k, value):
    struct.pack_into("<d", data, rec + 8 * k, value)


def flip_bit(data, rec, k, bit):
    (u,) = struct.unpack_from("<Q", data, rec + 8 * k)
    struct.pack_into("<Q", data, rec + 8 * k, u ^ (1 << bit))


LEDGER = HEADER + CELLS          # initial_J, boundary_J, source_J
CONTACTS = HEADER + CELLS + 4    # contact count, then the records

# name, {atom tag: edit(data, rec)}, extra deck variables, ranks reading, expected text
CASES = [
    ("contact_count_1e7", {5: lambda d, r: set_entry(d, r, CONTACTS, 1e7)}, [], 1,
     "atom 5: restart data fails its checksum (damaged restart file)"),
    ("body_flag_cleared", {2: lambda d, r: set_entry(d, r, 2, 0.0)}, [], 1,
     "atom 2: restart data fails its checksum"),
    ("ledger_nan", {7: lambda d, r: set_entry(d, r, LEDGER + 1, float("nan"))}, [], 1,
     "atom 7: restart data fails its checksum"),
    ("field_shortened", {4: lambda d, r: set_entry(d, r, 0, d_at(d, r) - 10)}, [], 1,
     "atom 4: restart data fails its checksum"),
    ("length_1e7", {6: lambda d, r: set_entry(d, r, 0, 1e7)}, [], 1,
     "atom 6: restart data has length 1e+07, not a whole number in [17, "),
    ("one_bit_flip", {8: lambda d, r: flip_bit(d, r, HEADER + 100, 3)}, [], 1,
     "atom 8: restart data fails its checksum"),
    ("two_atoms_np2", {6: lambda d, r: set_entry(d, r, LEDGER, float("inf")),
                       3: lambda d, r: flip_bit(d, r, 12, 60)}, [], 2,
     "atom 3: restart data fails its checksum"),
    ("grid_changed", {}, [("grid", "8")], 1,
     "atom 1: restart data does not match grid 8 (written with grid 6; re-specify the fix"),
    ("shape_changed", {}, [("c", "0.9")], 1,
     "atom 1: restart data does not match this atom's shape a b c n1 n2 = 0.001 0.001 0.0009"),
    ("precision_changed", {}, [("precision", "float")], 1,
     "atom 1: restart data does not match precision float (written with precision double)"),
    ("contact_model_changed", {}, [("model", "none")], 1,
     "atom 1: restart data does not match contact_model none (written with contact_model slab_pointsource)"),
]


def sanitizer_report(work, tag):
    for name in ("screen." + tag, "log." + tag):
        path = os.path.join(work, name)
        if os.path.exists(path):
            text = open(path, errors="replace").read()
            for mark in SANITIZER_MARKS:
                if mark in text:
                    return "%s in %s" % (mark, path)
    return ""


def main():
    p = deck_arguments()
    a = p.parse_args()
    work = os.path.abspath(a.work)
    a.exe, a.deck = os.path.abspath(a.exe), os.path.abspath(a.deck)
    run_deck(a.exe, a.deck, work, "first", 1, [("phase", "first")])
    restart = os.path.join(work, "damage.restart")
    clean = bytearray(open(restart, "rb").read())
    found = records(clean)
    print("restart file: %d bytes, fix records of atoms %s" % (len(clean), sorted(found)))
    fails = []
    if sorted(found) != list(range(1, 9)):
        fails.append("expected the records of atoms 1..8")
    rc, _ = run_deck(a.exe, a.deck, work, "clean", 1, [("phase", "second")], check=False)
    report = sanitizer_report(work, "clean")
    print("%-22s rc %d %s" % ("unchanged", rc, report))
    if rc != 0 or report:
        fails.append("the unchanged restart file must read and run")
    for name, edits, variables, ranks, expect in CASES:
        if fails and not found:
            break
        data = bytearray(clean)
        for tag, edit in edits.items():
            edit(data, found[tag])
        open(restart, "wb").write(data)
        rc, log = run_deck(a.exe, a.deck, work, name, ranks, [("phase", "second")] + variables, check=False)
        text = "".join(open(f, errors="replace").read() for f in (os.path.join(work, "screen." + name), log)
                       if os.path.exists(f))
        errors = [l for l in text.splitlines() if l.startswith("ERROR")]
        report = sanitizer_report(work, name)
        print("%-22s rc %d; %s %s" % (name, rc, errors[0] if errors else "no ERROR line", report))
        if not 0 < rc <= 128 or report:
            fails.append("%s: crashed or a sanitizer report (rc %d) %s" % (name, rc, report))
        elif not errors or expect not in errors[0]:
            fails.append("%s: expected an ERROR containing '%s'" % (name, expect))
    open(restart, "wb").write(clean)
    print("\n".join("FAIL: " + f for f in fails) if fails else "PASS: %d damaged or mismatched restarts, "
          "each an ERROR naming the atom" % len(CASES))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
