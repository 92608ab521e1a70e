#!/usr/bin/python3
"""area_correction yes against fix heat/gran and against a stiff deck (liggghts_inputs/in.area_correction):

  area_correction.py --exe E --deck D --work W

- a sphere settled on a fixed one under gravity g = 9.81, 98.1, 981 m/s^2 (three overlaps), softened
  modulus 5e6 (youngsModulusOriginal 5e8): contact_model liggghts + contact_area overlap +
  area_correction yes gives the conductance of fix heat/gran with area_correction yes to 1e-12;
- the softened, corrected deck gives the conductance of the stiff deck (5e8, no correction) within 5 %,
  while the softened deck without the correction does not (the correction is what makes it).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "post"))
import dumpcompare  # noqa: E402
from liggghts_io import deck_arguments, run_deck  # noqa: E402


def conductance(a, tag, variables):
    work = os.path.join(a.work, tag)
    run_deck(a.exe, a.deck, work, tag, variables=variables)
    step, cols, rows = dumpcompare.read_dump(os.path.join(work, "conductance.dump"))[-1]
    return abs(rows[0][2]) / 100.0  # bottom particle: heat rate (or heatFlux) for a 100 K step


def main():
    p = deck_arguments()
    a = p.parse_args()
    ok = True
    soft = [("settle", "5000")]
    for g in ("9.81", "98.1", "981"):
        ours = conductance(a, "ibd_g" + g, soft + [("g", g)])
        theirs = conductance(a, "heatgran_g" + g, soft + [("g", g), ("thermal", "heatgran")])
        rel = abs(ours - theirs) / theirs
        print("g %-5s G = %.17g W/K (ibd) %.17g (heat/gran), rel %.1e (need 1e-12)" % (g, ours, theirs, rel))
        ok = ok and rel <= 1e-12
        if g == "9.81":
            corrected = ours
    stiff = conductance(a, "heatgran_stiff", [("Y", "5e8"), ("correction", "no"), ("dt", "2e-7"),
                                              ("settle", "20000"), ("thermal", "heatgran")])
    raw = conductance(a, "ibd_uncorrected", soft + [("correction", "no")])
    rel = abs(corrected - stiff) / stiff
    print("softened + corrected G = %.6g, stiff G = %.6g: rel %.2e (need 5e-2); softened uncorrected G = %.6g (%.2fx)"
          % (corrected, stiff, rel, raw, raw / stiff))
    ok = ok and rel <= 0.05 and raw / stiff > 2
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
