#!/usr/bin/python3
"""Mixed superquadric beds for the ctests of tests/sqhost (label sqhost), reduced sizes.

  run_sq_beds.py energy --exe liggghts-ibd-sq --deck in.sq_mixed_bed --work W [--tol 1e-10] [--np 2]
      Settling bed of 12 mixed superquadrics poured with odd ids at 400 K, even at 300 K, in
      adiabatic wall/gran walls: the stored heat of the first run (contacts open, close, move)
      is constant to tol relative, and heat really moved (hottest-coldest spread falls by > 1 K).
  run_sq_beds.py twin --exe liggghts-ibd-sq --exe-sphere liggghts-ibd --deck in.sq_mixed_bed
                      --deck-sphere in.sq_mixed_bed_spheres --work W
      The bed heated from the floor on both hosts: heat flows in (> 0), the ledger closes
      (|f_heat[6]| <= 1e-10), 300 K < mean T < 400 K, the lowest quarter of the bed is warmer than
      the highest; VTK of shapes and fields written; post/sq_mixed_bed.py makes its plot.
Reuses post/liggghts_io.py (run_deck: -log, OMP_NUM_THREADS=1; thermo_blocks).
"""
import glob
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "post"))
from liggghts_io import deck_arguments, read_dump, run_deck, snapshot_columns, thermo_blocks  # noqa: E402

SMALL = [("nper", "4"), ("nsettle", "20000"), ("settlethermo", "1000")]


def case_energy(a):
    _, log = run_deck(a.exe, a.deck, a.work, "energy", a.np, SMALL + [("hotcold", "1"), ("nheat", "0")])
    rows = [r for r in thermo_blocks(log)[0] if r["Atoms"] > 0]
    e0 = rows[0]["heat"]
    drift = max(abs(r["heat"] - e0) / e0 for r in rows)
    added = max(abs(r["heat[2]"]) for r in rows)
    s0, s1 = rows[0]["Tmax"] - rows[0]["Tmin"], rows[-1]["Tmax"] - rows[-1]["Tmin"]
    print("%d atoms, %d thermo rows: stored heat %.17g J, max relative drift %.3g (tol %g), |added| <= %.3g J; "
          "kinetic energy %.3g -> %.3g J; hottest-coldest %.6g K -> %.6g K"
          % (rows[0]["Atoms"], len(rows), e0, drift, a.tol, added, max(r["KinEng"] for r in rows),
             rows[-1]["KinEng"], s0, s1))
    return drift <= a.tol and s1 < s0 - 1.0


def run_twin(exe, deck, work, tag):
    _, log = run_deck(exe, deck, work, tag, 1, SMALL + [("nheat", "300"), ("vtkevery", "300")])
    rows = thermo_blocks(log)[-1]
    name = os.path.basename(deck)[3:]
    final = snapshot_columns(read_dump(os.path.join(work, name + ".dump"))[-1])
    z, temp = final["z"], final["f_heat[1]"]
    import numpy as np
    low = temp[z <= np.percentile(z, 25)].mean()
    high = temp[z >= np.percentile(z, 75)].mean()
    mean = 300.0 * rows[-1]["heat"] / rows[0]["heat"]
    imbalance = max(abs(r["heat[6]"]) for r in rows)
    vtk = glob.glob(os.path.join(work, name + "_*.vt*")) + glob.glob(os.path.join(work, name + "_*.vtk"))
    ok = rows[-1]["heat[2]"] > 0 and imbalance <= 1e-10 and 300 < mean < 400 and low > high and \
        os.path.exists(os.path.join(work, name + ".pvd")) and len(vtk) > 0
    print("%s: %d atoms, heat in %.6g J, |imbalance| <= %.3g, mean T %.4f K, lowest quarter %.3f K, "
          "highest quarter %.3f K, %d VTK files  %s" % (tag, len(z), rows[-1]["heat[2]"], imbalance, mean, low, high,
                                                         len(vtk), "ok" if ok else "FAIL"))
    return ok


def case_twin(a):
    sq_dir, sph_dir = os.path.join(a.work, "sq"), os.path.join(a.work, "sphere")
    ok = run_twin(a.exe, a.deck, sq_dir, "sq")
    ok = run_twin(a.exe_sphere, a.deck_sphere, sph_dir, "sphere") and ok
    if a.exe.endswith("-sq"):
        shapes = [f for f in glob.glob(os.path.join(sq_dir, "sq_mixed_bed_shapes_*.vtk")) if "boundingBox" not in f]
        text = open(sorted(shapes)[-1], errors="replace").read() if shapes else ""
        has = all(k in text for k in ("shapex", "shapez", "blockiness1", "TENSOR"))  # quat1..4 as rotation tensor
        print("superquadric shape VTK: %d files, shape, blockiness and orientation (tensor) fields %s" % (len(shapes), has))
        ok = ok and has
    rc = subprocess.call([sys.executable, os.path.join(ROOT, "post", "sq_mixed_bed.py"), sq_dir, sph_dir,
                          "--out", a.work])
    ok = ok and rc == 0 and os.path.exists(os.path.join(a.work, "sq_mixed_bed.png"))
    return ok


def main():
    p = deck_arguments()
    p.add_argument("case", choices=["energy", "twin"])
    p.add_argument("--exe-sphere")
    p.add_argument("--deck-sphere")
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--np", type=int, default=1)
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    ok = case_energy(a) if a.case == "energy" else case_twin(a)
    print("PASS" if ok else "FAIL")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
