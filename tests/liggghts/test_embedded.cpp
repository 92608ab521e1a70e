// LIGGGHTS embedded through ibd_register_styles(): the fix runs from commands given one by one,
// and ghost atoms carry the same per-atom columns as their owners (forward communication).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <string>

#include "atom.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "liggghts/ibd_liggghts.hpp"

namespace {

const char* kDeck[] = {
    "units si", "atom_style granular", "atom_modify map array", "boundary p p p", "newton off",
    "communicate single vel yes", "region box block 0 0.01 0 0.01 0 0.01 units box",
    "create_box 1 box", "neighbor 0.001 bin",
    "fix m1 all property/global youngsModulus peratomtype 5.e6",
    "fix m2 all property/global poissonsRatio peratomtype 0.45",
    "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3",
    "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
    "fix m5 all property/global thermalConductivity peratomtype 2.",
    "fix m6 all property/global thermalCapacity peratomtype 1000.",
    "pair_style gran model hertz tangential history", "pair_coeff * *", "timestep 1e-4",
    // Two particles near the periodic faces: each has periodic ghost images.
    "create_atoms 1 single 0.0015 0.005 0.005 units box",
    "create_atoms 1 single 0.0085 0.005 0.005 units box",
    "set atom 1 diameter 0.002 density 2500", "set atom 2 diameter 0.002 density 2500",
    "variable T0 atom 300+50*id",
    "fix heat all ibd/superquadric grid 6 shape 1 1e-3 1e-3 1e-3 2 initial_temperature v_T0 "
    "every 2 convection 100 280",
    "run 20",
};

}  // namespace

TEST(Embedded, GhostsCarryOwnerColumns) {
    char arg0[] = "test", a1[] = "-log", a2[] = "none", a3[] = "-echo", a4[] = "none";
    char* argv[] = {arg0, a1, a2, a3, a4};
    auto* lmp = new LAMMPS_NS::LAMMPS(5, argv, MPI_COMM_WORLD);
    ibd::lig::ibd_register_styles(lmp);
    for (const char* line : kDeck) lmp->input->one(line);

    LAMMPS_NS::Fix* fix = lmp->modify->fix[lmp->modify->find_fix("heat")];
    LAMMPS_NS::Atom* atom = lmp->atom;
    ASSERT_EQ(atom->nlocal, 2);
    ASSERT_GT(atom->nghost, 0);
    for (int i = 0; i < atom->nlocal; ++i) {
        EXPECT_LT(fix->array_atom[i][0], 300 + 50 * atom->tag[i]);  // cooled towards 280 K
        EXPECT_GT(fix->array_atom[i][0], 280);
    }
    for (int g = atom->nlocal; g < atom->nlocal + atom->nghost; ++g) {
        const int owner = atom->map(atom->tag[g]);
        ASSERT_GE(owner, 0);
        for (int k = 0; k < 6; ++k) EXPECT_EQ(fix->array_atom[g][k], fix->array_atom[owner][k]);
    }
    delete lmp;
}
