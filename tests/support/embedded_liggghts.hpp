// LIGGGHTS inside a gtest (tests that link ibd_liggghts and ibd_test_mpi_main): a quiet instance
// with fix ibd/superquadric registered, and the material lines of a one-type granular deck
// (Hertz, k = 2 W/(m K), c_p = 1000 J/(kg K)) and the box around them that the embedded tests share.
#pragma once
#include <mpi.h>

#include <string>
#include <vector>

#include "input.h"
#include "lammps.h"
#include "liggghts/ibd_liggghts.hpp"

namespace ibd::test {

inline LAMMPS_NS::LAMMPS* quiet_liggghts() {
    static char arg0[] = "test", log[] = "-log", none[] = "none", echo[] = "-echo", screen[] = "-screen";
    char* argv[] = {arg0, log, none, echo, none, screen, none};
    auto* lmp = new LAMMPS_NS::LAMMPS(7, argv, MPI_COMM_WORLD);
    ibd::lig::ibd_register_styles(lmp);
    return lmp;
}

inline const std::vector<std::string>& one_type_granular_materials() {
    static const std::vector<std::string> lines = {
        "fix m1 all property/global youngsModulus peratomtype 5.e6",
        "fix m2 all property/global poissonsRatio peratomtype 0.45",
        "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3",
        "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
        "fix m5 all property/global thermalConductivity peratomtype 2.",
        "fix m6 all property/global thermalCapacity peratomtype 1000.",
        "pair_style gran model hertz tangential history",
        "pair_coeff * *"};
    return lines;
}

// The head of a one-type granular deck: box `extent` ("xlo xhi ylo yhi zlo zhi", metres) with
// `boundary` ("p p p", "f f f"), newton off, a 1 mm neighbour skin, and the materials above.
inline std::vector<std::string> one_type_granular_box(const std::string& boundary, const std::string& extent) {
    std::vector<std::string> lines = {
        "units si", "atom_style granular", "atom_modify map array", "boundary " + boundary, "newton off",
        "communicate single vel yes", "region box block " + extent + " units box", "create_box 1 box",
        "neighbor 0.001 bin"};
    const auto& materials = one_type_granular_materials();
    lines.insert(lines.end(), materials.begin(), materials.end());
    return lines;
}

inline void run_lines(LAMMPS_NS::LAMMPS* lmp, const std::vector<std::string>& lines) {
    for (const std::string& line : lines) lmp->input->one(line.c_str());
}

}  // namespace ibd::test
