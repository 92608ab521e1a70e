#!/usr/bin/env bash
# The main job: install the Debian packages, build, run the demo decks and the report scenes,
# leave VTK files and plots in out/.
#   out/bed/fields.pvd            internal fields of a mixed-superquadric bed heated from its floor
#   out/bed/particles_*.vtk       its particles with per-atom temperatures
#   out/bed/floor_profile.png     temperature against height over time (post/floor_profile.py)
#   out/demo/fields.pvd           internal temperature fields of every particle (ParaView)
#   out/demo/particles_*.vtk      the particles with their per-atom temperature columns
#   out/demo/demo.png             heights and inside temperatures over time (post/plot_demo.py)
#   out/scenes/report_scenes.png  the report's three single-particle scenes (post/report_scenes.py)
#   out/scenes/sphere.vts         one particle's internal field from ibd-solo
set -euo pipefail
cd "$(dirname "$0")"
if [[ $(id -u) -eq 0 ]]; then bash .ci/install-deps.sh; else echo "not root: skipping package installation"; fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
mkdir -p out/bed out/demo out/scenes
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-$(nproc)}
echo "== main deck: a bed of mixed superquadrics heated from its floor (liggghts_inputs/in.demo_heated_bed)"
(cd liggghts_inputs && ../build/src_fix_ibd/liggghts/liggghts-ibd -in in.demo_heated_bed \
    -var out ../out/bed -log ../out/bed/log.bed > ../out/bed/screen.txt)
/usr/bin/python3 post/floor_profile.py out/bed --out out/bed
echo "== demo deck: particles falling through a hot band (liggghts_inputs/in.demo_hot_band)"
(cd liggghts_inputs && ../build/src_fix_ibd/liggghts/liggghts-ibd -in in.demo_hot_band \
    -var out ../out/demo -log ../out/demo/log.demo > ../out/demo/screen.txt)
/usr/bin/python3 post/plot_demo.py out/demo
echo "== report scenes (single particles, ibd-solo)"
/usr/bin/python3 post/report_scenes.py --solo build/src_fix_ibd/ibd-solo --grid 16 --out out/scenes
build/src_fix_ibd/ibd-solo --shape 1,1,1,2 --grid 16 --init 1 --t-end 0.05 --bc all:dirichlet:0 \
    --scheme euler-fct --vtk out/scenes/sphere.vts
echo "done: out/bed/floor_profile.png, out/bed/fields.pvd, out/demo/demo.png, out/scenes/report_scenes.png"
