// LIGGGHTS embedded through ibd_register_styles(): the fix runs from commands given one by one,
// and ghost atoms carry the same per-atom columns as their owners (forward communication).
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <string>
#include <vector>

#include "atom.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "embedded_liggghts.hpp"
#include "liggghts/ibd_liggghts.hpp"

namespace {

std::vector<std::string> deck() {
    std::vector<std::string> lines = ibd::test::one_type_granular_box("p p p", "0 0.01 0 0.01 0 0.01");
    lines.insert(lines.end(), {
        "timestep 1e-4",
        // Two particles near the periodic faces: each has periodic ghost images.
        "create_atoms 1 single 0.0015 0.005 0.005 units box",
        "create_atoms 1 single 0.0085 0.005 0.005 units box",
        "set atom 1 diameter 0.002 density 2500", "set atom 2 diameter 0.002 density 2500",
        "variable T0 atom 300+50*id",
        "fix heat all ibd/superquadric grid 6 shape 1 1e-3 1e-3 1e-3 2 initial_temperature v_T0 "
        "every 2 convection 100 280",
        "run 20"});
    return lines;
}

}  // namespace

TEST(Embedded, GhostsCarryOwnerColumns) {
    auto* lmp = ibd::test::quiet_liggghts();
    ibd::test::run_lines(lmp, deck());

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
