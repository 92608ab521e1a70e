// SphereBodies (liggghts/thermal_bodies.hpp) on atoms made by an embedded LIGGGHTS: the sphere
// host's bodies, orientations and pair geometry.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "atom.h"
#include "embedded_liggghts.hpp"
#include "lammps.h"
#include "liggghts/orientation.hpp"
#include "liggghts/thermal_bodies.hpp"

namespace lig = ibd::lig;

namespace {

// Two spheres of radius 1 mm whose centres are 1.9 mm apart along x (overlap 0.1 mm).
LAMMPS_NS::LAMMPS* two_spheres() {
    auto* lmp = ibd::test::quiet_liggghts();
    std::vector<std::string> lines = {"units si", "atom_style granular", "atom_modify map array", "boundary f f f",
                                      "newton off", "communicate single vel yes",
                                      "region box block 0 0.01 0 0.01 0 0.01 units box", "create_box 1 box"};
    const auto& materials = ibd::test::one_type_granular_materials();
    lines.insert(lines.end(), materials.begin(), materials.end());
    lines.insert(lines.end(), {"create_atoms 1 single 0.004 0.005 0.005 units box",
                               "create_atoms 1 single 0.0059 0.005 0.005 units box",
                               "set atom * diameter 0.002 density 2500"});
    ibd::test::run_lines(lmp, lines);
    return lmp;
}

lig::FixConfig config(const std::string& text) {
    std::istringstream in(text);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    lig::FixConfig cfg;
    EXPECT_EQ(lig::parse_fix_args(words, 2, cfg), "");
    return cfg;
}

}  // namespace

TEST(SphereBodies, BodiesFromTheShapeKeyword) {
    auto* lmp = two_spheres();
    const lig::FixConfig cfg = config("grid 4 shape 1 1e-3 1e-3 1e-3 2 initial_temperature 300");
    lig::SphereBodies bodies(lmp->atom, cfg);
    ibd::Shape s;
    ASSERT_TRUE(bodies.shape(0, s));
    EXPECT_NEAR(s.a, 1e-3, 1e-15);
    EXPECT_EQ(bodies.unshaped_type(1), 0);
    EXPECT_EQ(bodies.unshaped_type(2), 2);  // no `shape` for type 2
    EXPECT_EQ(bodies.shape_problem(0), "");
    EXPECT_TRUE(bodies.threaded_contacts());
    delete lmp;
}

// Both owners get the contact point r - delta/2 from their centre along the centre line, and the
// same area to the bit (the pair in the order of tags): Hertz pi R* delta, R* = r / 2.
TEST(SphereBodies, PairGeometryIsTheSameForBothOwners) {
    auto* lmp = two_spheres();
    const lig::FixConfig cfg = config("grid 4 shape 1 1e-3 1e-3 1e-3 2 initial_temperature 300");
    lig::SphereBodies bodies(lmp->atom, cfg);
    LAMMPS_NS::Atom* atom = lmp->atom;
    const int i = atom->map(1), j = atom->map(2);
    lig::AreaRule rule{lig::ContactArea::Hertz, atom->ntypes, {}};
    bodies.begin_pairs();
    EXPECT_TRUE(bodies.pair_touches(i, j));
    lig::Offset oi, oj;
    const double ai = bodies.pair_geometry(i, 2, j, rule, oi);
    const double aj = bodies.pair_geometry(j, 1, i, rule, oj);
    EXPECT_EQ(ai, aj);
    const double delta = 0.1e-3;
    EXPECT_NEAR(ai, M_PI * 0.5e-3 * delta, 1e-18);
    EXPECT_NEAR(oi[0], 1e-3 - 0.5 * delta, 1e-15);
    EXPECT_NEAR(oj[0], -(1e-3 - 0.5 * delta), 1e-15);
    EXPECT_NEAR(oi[1], 0, 1e-18);
    // area_correction: the area at the real overlap, a factor of it.
    lig::AreaRule corrected{lig::ContactArea::Hertz, atom->ntypes, {0.5}};
    EXPECT_NEAR(bodies.pair_geometry(i, 2, j, corrected, oi), 0.5 * ai, 1e-18);
    delete lmp;
}

// The orientation follows omega (orientation.hpp's rotation), except while lumped.
TEST(SphereBodies, OrientationIntegratedFromOmega) {
    auto* lmp = two_spheres();
    const lig::FixConfig fixed = config("grid 4 shape 1 1e-3 1e-3 1e-3 2 initial_temperature 300");
    const lig::FixConfig random = config("grid 4 shape 1 1e-3 1e-3 1e-3 2 initial_temperature 300 orientation random 9");
    LAMMPS_NS::Atom* atom = lmp->atom;
    lig::SphereBodies a(atom, fixed), b(atom, random);
    EXPECT_EQ(a.initial_orientation(0), (ibd::Quaternion{1, 0, 0, 0}));
    EXPECT_EQ(b.initial_orientation(0), lig::random_quaternion(9, atom->tag[0]));
    atom->omega[0][0] = 0, atom->omega[0][1] = 0, atom->omega[0][2] = 100;  // rad/s about z
    ibd::Quaternion q = a.initial_orientation(0);
    for (int s = 0; s < 100; ++s) a.orient(0, false, 1e-4, q);  // 1 rad
    EXPECT_NEAR(q[0], std::cos(0.5), 1e-13);
    EXPECT_NEAR(q[3], std::sin(0.5), 1e-13);
    const ibd::Quaternion held = q;
    a.orient(0, true, 1e-4, q);
    EXPECT_EQ(q, held);
    delete lmp;
}
