// Contact point of two superquadrics at rest, on the superquadric host:
// the point fix ibd/superquadric uses (ibd::lig::sq::pair_contact, the host's own algorithm in
// tag order) lies on both surfaces, seen through the fix's body frames (atom quaternion ->
// ibd::rotate_inverse -> ibd::Shape::implicit), to 1e-6 of the particle size, and agrees with
// the point the pair style keeps in its contact history (compute pair/gran/local contactPoint).
// Also: LIGGGHTS' quaternion convention is ibd::Quaternion's; contact heat flows hot -> cold.
#include <gtest/gtest.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "atom.h"
#include "compute.h"
#include "error.h"
#include "fix.h"
#include "fix_wall_gran.h"
#include "primitive_wall.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "superquadric.h"
#include "embedded_liggghts.hpp"
#include "liggghts/fix_args.hpp"
#include "liggghts/ibd_liggghts.hpp"
#include "liggghts/sq_atoms.hpp"

namespace {

struct Body {
    double a, b, c, m;
    ibd::Quaternion q;  // (w, x, y, z), set with `set atom N quat_direct w x y z`
    double n2 = 0;      // LIGGGHTS' second blockiness exponent (x, y); 0: n2 = m
};

struct Case {
    const char* name;
    Body one, two;
    ibd::Vec3 direction;  // centre 2 = s * direction, s found so that the overlap is `overlap`
    double overlap;       // relative to the size (smallest semi-axis of the two)
};

// gtest prints the parameter into the ctest name: the case name only.
void PrintTo(const Case& k, std::ostream* os) { *os << k.name; }

double size_of(const Case& k) { return std::min({k.one.a, k.one.b, k.one.c, k.two.a, k.two.b, k.two.c}); }

ibd::Quaternion normalised(ibd::Quaternion q) {
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= n;
    return q;
}

// Radial distance of a world point from the surface of atom i, in the fix's body frame:
// a point p with implicit value F lies on the ray through the surface point p F^(-1/m).
double surface_distance(LAMMPS_NS::Atom* atom, int i, const ibd::Vec3& world) {
    ibd::Shape shape;
    EXPECT_EQ(ibd::lig::sq::atom_shape(atom, i, shape), "");
    const ibd::Vec3 rel{world[0] - atom->x[i][0], world[1] - atom->x[i][1], world[2] - atom->x[i][2]};
    const ibd::Vec3 p = ibd::rotate_inverse(ibd::lig::sq::atom_quaternion(atom, i), rel);
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return r * std::fabs(1 - std::pow(shape.implicit(p), -1 / shape.m));
}

std::string num(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

// The box (4 cm cube, fixed walls), neighbour list with skin `skin` and one-type superquadric
// materials (Hertz, k = 2 W/(m K), c_p = 1000 J/(kg K)) that the pair and wall tests share.
std::vector<std::string> sq_box(const std::string& skin) {
    return {"units si", "atom_style superquadric", "atom_modify map array", "boundary f f f", "newton off",
            "communicate single vel yes", "region box block -0.02 0.02 -0.02 0.02 -0.02 0.02 units box",
            "create_box 1 box", "neighbor " + skin + " bin", "neigh_modify delay 0",
            "fix m1 all property/global youngsModulus peratomtype 1e7",
            "fix m2 all property/global poissonsRatio peratomtype 0.3",
            "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
            "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
            "fix m5 all property/global thermalConductivity peratomtype 2.",
            "fix m6 all property/global thermalCapacity peratomtype 1000.",
            "pair_style gran model hertz tangential history surface superquadric", "pair_coeff * *",
            "timestep 1e-6"};
}

class SqContact : public ::testing::TestWithParam<Case> {
protected:
    void SetUp() override {
        lmp = ibd::test::quiet_liggghts();
    }
    void TearDown() override { delete lmp; }
    void cmd(const std::string& line) { lmp->input->one(line.c_str()); }
    void set_body(int id, const Body& b) {
        cmd("set atom " + std::to_string(id) + " shape " + num(b.a) + " " + num(b.b) + " " + num(b.c) +
            " blockiness " + num(b.m) + " " + num(b.n2 > 0 ? b.n2 : b.m) + " density 2500");
        const ibd::Quaternion q = normalised(b.q);
        cmd("set atom " + std::to_string(id) + " quat_direct " + num(q[0]) + " " + num(q[1]) + " " + num(q[2]) +
            " " + num(q[3]));
    }
    LAMMPS_NS::LAMMPS* lmp = nullptr;
};

// The parser with shapes from the atoms (set by the fix on atom_style superquadric): no `shape`
// needed; `shape`, `shape_units`, `orientation` refused with a message naming the keyword.
TEST(SqArgs, ShapesFromAtoms) {
    ibd::lig::FixConfig cfg;
    cfg.shapes_from_atoms = true;
    EXPECT_EQ(ibd::lig::parse_fix_args({"grid", "6", "initial_temperature", "300", "contact_model", "liggghts"}, 3, cfg), "");
    EXPECT_TRUE(cfg.shapes.empty());
    for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
             {"shape", "1", "1", "1", "1", "2"}, {"shape_units", "radius"}, {"orientation", "random", "5"}}) {
        ibd::lig::FixConfig c;
        c.shapes_from_atoms = true;
        std::vector<std::string> args{"grid", "6", "initial_temperature", "300"};
        args.insert(args.end(), extra.begin(), extra.end());
        const std::string err = ibd::lig::parse_fix_args(args, 3, c);
        EXPECT_NE(err.find("keyword '" + extra.front() + "' is not allowed with atom_style superquadric"),
                  std::string::npos) << err;
    }
    ibd::lig::FixConfig debian;  // Debian's host: shape still required
    EXPECT_NE(ibd::lig::parse_fix_args({"grid", "6", "initial_temperature", "300"}, 3, debian).find("'shape' is required"),
              std::string::npos);
}

TEST(SqQuaternion, LiggghtsConventionIsTheFixs) {
    // Superquadric::local2global (what the host's contact code uses) equals ibd::rotate.
    double q[4] = {0.3, -0.5, 0.7, 0.2}, shape[3] = {1, 2, 3}, blk[2] = {4, 4}, x[3] = {0, 0, 0};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= n;
    Superquadric s(x, q, shape, blk);
    const double v[3] = {0.2, -1.1, 0.7};
    double host[3];
    s.local2global(v, host);  // centre 0: the rotation alone
    const ibd::Vec3 ours = ibd::rotate({q[0], q[1], q[2], q[3]}, {v[0], v[1], v[2]});
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(host[d], ours[d], 1e-15);
}

TEST_P(SqContact, PointOnBothSurfacesAndAsThePairStyle) {
    const Case k = GetParam();
    std::vector<std::string> lines = sq_box("0.002");
    lines.insert(lines.end(), {"create_atoms 1 single 0 0 0 units box", "create_atoms 1 single 0.01 0 0 units box"});
    for (const std::string& line : lines) cmd(line);
    set_body(1, k.one);
    set_body(2, k.two);
    LAMMPS_NS::Atom* atom = lmp->atom;
    const int i1 = atom->map(1), i2 = atom->map(2);
    ASSERT_GE(i1, 0);
    ASSERT_GE(i2, 0);
    const double size = size_of(k), target = k.overlap * size;

    // Place atom 2 along `direction` at the distance where the superquadric overlap is `target`.
    double lo = 0.2 * size, hi = 0.012;  // lo: deep overlap, hi: apart
    auto overlap_at = [&](double s) {
        for (int d = 0; d < 3; ++d) atom->x[i2][d] = s * k.direction[d];
        const ibd::lig::sq::Contact c = ibd::lig::sq::pair_contact(atom, lmp->error, i1, i2);
        return c.touching ? c.overlap : -1.0;
    };
    for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
        const double mid = 0.5 * (lo + hi);
        (overlap_at(mid) > target ? lo : hi) = mid;
    }
    const double s = lo;
    const double got_overlap = overlap_at(s);
    ASSERT_GT(got_overlap, 0);
    EXPECT_NEAR(got_overlap / target, 1, 1e-3);
    cmd("set atom 2 x " + num(s * k.direction[0]) + " y " + num(s * k.direction[1]) + " z " +
        num(s * k.direction[2]));

    // The pair style's contact point (its history), after a few steps at rest with contact heat.
    cmd("compute cpl all pair/gran/local id contactPoint");
    cmd("variable T0 atom 300+100*(id==1)");
    cmd("fix heat all ibd/superquadric grid 6 initial_temperature v_T0 contact_model liggghts every 1");
    cmd("run 20");
    LAMMPS_NS::Compute* cpl = lmp->modify->compute[lmp->modify->find_compute("cpl")];
    cpl->compute_local();
    ASSERT_EQ(cpl->size_local_rows, 1);
    const double* row = cpl->array_local[0];
    const ibd::Vec3 pair_point{row[3], row[4], row[5]};

    const ibd::lig::sq::Contact c = ibd::lig::sq::pair_contact(atom, lmp->error, atom->map(1), atom->map(2));
    ASSERT_TRUE(c.touching);
    double diff = 0;
    for (int d = 0; d < 3; ++d) diff = std::max(diff, std::fabs(c.point[d] - pair_point[d]));
    const double d1 = surface_distance(atom, atom->map(1), c.point), d2 = surface_distance(atom, atom->map(2), c.point);
    const double s1 = surface_distance(atom, atom->map(1), c.surface1), s2 = surface_distance(atom, atom->map(2), c.surface2);
    std::printf("[%s] size %.3g m, overlap %.6g (target %.3g) of size; contact point - pair style's: %.3g of size; "
                "distance to surface 1: %.3g, 2: %.3g of size; surface points 1: %.3g, 2: %.3g of size\n",
                k.name, size, got_overlap / size, k.overlap, diff / size, d1 / size, d2 / size, s1 / size, s2 / size);
    EXPECT_LT(diff, 1e-6 * size);
    // The same algorithm with the sides swapped (a pair style that lists the pair as (2, 1)).
    const ibd::lig::sq::Contact r = ibd::lig::sq::pair_contact(atom, lmp->error, atom->map(2), atom->map(1));
    double swapped = 0;
    for (int d = 0; d < 3; ++d) swapped = std::max(swapped, std::fabs(r.point[d] - pair_point[d]));
    std::printf("[%s] swapped order - pair style's: %.3g of size; overlap swapped/own - 1: %.3g\n", k.name,
                swapped / size, r.overlap / c.overlap - 1);
    EXPECT_LT(swapped, 1e-6 * size);
    // Sensitivity of the frame check: with the inverse rotation the point is far off surface 1.
    {
        double* q = atom->quaternion[atom->map(1)];
        for (int d = 1; d < 4; ++d) q[d] = -q[d];
        const double wrong = surface_distance(atom, atom->map(1), c.point);
        for (int d = 1; d < 4; ++d) q[d] = -q[d];
        std::printf("[%s] distance to surface 1 with the conjugate quaternion: %.3g of size\n", k.name, wrong / size);
        EXPECT_GT(wrong, 1e-3 * size);
    }
    EXPECT_LT(d1, std::max(1e-6, k.overlap) * size);
    EXPECT_LT(d2, std::max(1e-6, k.overlap) * size);
    EXPECT_LT(s1, 1e-9 * size);
    EXPECT_LT(s2, 1e-9 * size);

    // Heat flows from the hot (1) to the cold (2) particle through that contact; none is lost.
    LAMMPS_NS::Fix* fix = lmp->modify->fix[lmp->modify->find_fix("heat")];
    const int h = atom->map(1), o = atom->map(2);
    std::printf("[%s] after 20 steps: mean T %.9g / %.9g K, rates %.4g / %.4g W, ledger imbalance %.3g (rel)\n",
                k.name, fix->array_atom[h][0], fix->array_atom[o][0], fix->array_atom[h][5], fix->array_atom[o][5],
                fix->compute_vector(5));
    EXPECT_LT(fix->array_atom[h][0], 400);
    EXPECT_GT(fix->array_atom[o][0], 300);
    EXPECT_LT(fix->array_atom[h][5], 0);
    EXPECT_NEAR(fix->array_atom[h][5], -fix->array_atom[o][5], 1e-12 * std::fabs(fix->array_atom[o][5]));
    EXPECT_LT(std::fabs(fix->compute_vector(5)), 1e-12);
}

// A rotated elongated superquadric resting on a zplane fix wall/gran (overlap 1e-6 of its size):
// the wall contact point the fix uses is on the particle's surface (fix's body frame), it is
// the particle's lowest point (against a sampled surface), and lies `overlap` below the plane.
TEST(SqWall, DeepestPointOnSurface) {
    auto* lmp = ibd::test::quiet_liggghts();
    for (const char* line :
         {"units si", "atom_style superquadric", "atom_modify map array", "boundary f f f", "newton off",
          "communicate single vel yes", "region box block -0.02 0.02 -0.02 0.02 -0.02 0.02 units box",
          "create_box 1 box", "fix m1 all property/global youngsModulus peratomtype 1e7",
          "fix m2 all property/global poissonsRatio peratomtype 0.3",
          "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5",
          "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5",
          "pair_style gran model hertz tangential history surface superquadric", "pair_coeff * *",
          "fix floor all wall/gran model hertz tangential history surface superquadric primitive type 1 zplane 0.0",
          "create_atoms 1 single 0 0 0.005 units box",
          "set atom 1 shape 0.0006 0.0006 0.0013 blockiness 4 4 density 2500 quat_direct 0.9 0.3 -0.2 0.1"})
        lmp->input->one(line);
    LAMMPS_NS::Atom* atom = lmp->atom;
    auto* wall = static_cast<LAMMPS_NS::FixWallGran*>(lmp->modify->fix[lmp->modify->find_fix("floor")])->primitiveWall();
    const int i = atom->map(1);
    const double size = 0.0006, target = 1e-6 * size;
    double lo = 0.0, hi = 0.0015;  // centre heights: deep / apart
    for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
        const double mid = 0.5 * (lo + hi);
        atom->x[i][2] = mid;
        const ibd::lig::sq::Contact c = ibd::lig::sq::wall_contact(atom, i, wall);
        ((c.touching && c.overlap > target) ? lo : hi) = mid;
    }
    atom->x[i][2] = lo;
    const ibd::lig::sq::Contact c = ibd::lig::sq::wall_contact(atom, i, wall);
    ASSERT_TRUE(c.touching);
    // Lowest point of the surface by sampling the fix's own mapping of the six cube faces.
    ibd::Shape shape;
    ASSERT_EQ(ibd::lig::sq::atom_shape(atom, i, shape), "");
    const ibd::Quaternion q = ibd::lig::sq::atom_quaternion(atom, i);
    double lowest = 1e300;
    const int n = 120;
    for (int face = 0; face < 6; ++face)
        for (int u = 0; u <= n; ++u)
            for (int v = 0; v <= n; ++v) {
                ibd::Vec3 xi{0, 0, 0};
                xi[face / 2] = face % 2 ? 1.0 : -1.0;
                xi[(face / 2 + 1) % 3] = -1.0 + 2.0 * u / n;
                xi[(face / 2 + 2) % 3] = -1.0 + 2.0 * v / n;
                const ibd::Vec3 w = ibd::rotate(q, ibd::map_to_body(shape, xi));
                lowest = std::min(lowest, atom->x[i][2] + w[2]);
            }
    const double on = surface_distance(atom, i, c.point);
    std::printf("[wall] overlap %.4g of size; contact point: distance to the surface %.3g of size, z %.6g of size "
                "(sampled lowest surface point %.6g of size), normal (%.3g %.3g %.3g)\n", c.overlap / size, on / size,
                c.point[2] / size, lowest / size, c.normal[0], c.normal[1], c.normal[2]);
    EXPECT_NEAR(c.overlap / target, 1, 1e-3);
    EXPECT_LT(on, 1e-9 * size);
    EXPECT_NEAR(c.point[2], -c.overlap, 1e-12 * size);
    EXPECT_LE(c.point[2], lowest + 1e-12 * size);   // nothing of the surface is lower
    EXPECT_NEAR(c.point[2], lowest, 2e-3 * size);    // and the sampled minimum comes close to it
    delete lmp;
}

// A rotated superquadric with two exponents resting on a heated floor (overlap 1e-6 of its size),
// once as a primitive zplane with wall_temperature and once as a two-triangle mesh with
// `temperature`: the fix's contact is the deepest point beyond the triangle's plane, as for the
// primitive, so both runs give the same per-atom columns and the same wall heat.
std::vector<double> floor_run(bool mesh) {
    const std::string stl = "/tmp/ibd_sq_floor_" + std::to_string(getpid()) + ".stl";
    if (mesh) {
        std::FILE* f = std::fopen(stl.c_str(), "w");
        std::fprintf(f, "solid floor\n"
                        " facet normal 0 0 1\n  outer loop\n   vertex -0.01 -0.01 0\n   vertex 0.01 -0.01 0\n"
                        "   vertex 0.01 0.01 0\n  endloop\n endfacet\n"
                        " facet normal 0 0 1\n  outer loop\n   vertex -0.01 -0.01 0\n   vertex 0.01 0.01 0\n"
                        "   vertex -0.01 0.01 0\n  endloop\n endfacet\nendsolid floor\n");
        std::fclose(f);
    }
    // Not `-screen none`: reading an STL mesh prints to the screen (a null one crashes LIGGGHTS 3.8).
    char arg0[] = "test", a1[] = "-log", a2[] = "none", a3[] = "-echo", a4[] = "none", a5[] = "-screen",
         a6[] = "/dev/null";
    char* argv[] = {arg0, a1, a2, a3, a4, a5, a6};
    auto* lmp = new LAMMPS_NS::LAMMPS(7, argv, MPI_COMM_WORLD);
    ibd::lig::ibd_register_styles(lmp);
    const std::string wall = mesh ? "fix floormesh all mesh/surface file " + stl + " type 1 temperature 400"
                                  : "fix floor all wall/gran model hertz tangential history surface superquadric "
                                    "primitive type 1 zplane 0.0";
    const std::string mesh_wall = "fix floor all wall/gran model hertz tangential history surface superquadric "
                                  "mesh n_meshes 1 meshes floormesh";
    const std::string thermal = std::string("fix heat all ibd/superquadric grid 6 initial_temperature 300 ") +
                                "contact_model slab_pointsource every 1" + (mesh ? "" : " wall_temperature floor 400");
    std::vector<std::string> lines = sq_box("0.001");
    lines.insert(lines.end(), {"create_atoms 1 single 0.001 0.002 0.0 units box",
                               "set atom 1 shape 0.0006 0.0005 0.0012 blockiness 6 3 density 2500 quat_direct 0.9 0.3 -0.2 0.1"});
    for (const std::string& l : lines) lmp->input->one(l.c_str());
    LAMMPS_NS::Atom* atom = lmp->atom;
    // Lowest point of the fix's mapped surface: put it 1e-6 of the size below the plane.
    ibd::Shape shape;
    EXPECT_EQ(ibd::lig::sq::atom_shape(atom, 0, shape), "");
    const ibd::Quaternion q = ibd::lig::sq::atom_quaternion(atom, 0);
    double lowest = 1e300;
    for (int face = 0; face < 6; ++face)
        for (int u = 0; u <= 200; ++u)
            for (int v = 0; v <= 200; ++v) {
                ibd::Vec3 xi{0, 0, 0};
                xi[face / 2] = face % 2 ? 1.0 : -1.0;
                xi[(face / 2 + 1) % 3] = -1.0 + 2.0 * u / 200;
                xi[(face / 2 + 2) % 3] = -1.0 + 2.0 * v / 200;
                lowest = std::min(lowest, ibd::rotate(q, ibd::map_to_body(shape, xi))[2]);
            }
    lmp->input->one(("set atom 1 z " + num(-lowest - 1e-6 * 0.0005)).c_str());
    lmp->input->one(wall.c_str());
    if (mesh) lmp->input->one(mesh_wall.c_str());
    lmp->input->one(thermal.c_str());
    lmp->input->one("run 20");
    LAMMPS_NS::Fix* fix = lmp->modify->fix[lmp->modify->find_fix("heat")];
    std::vector<double> out(fix->array_atom[0], fix->array_atom[0] + 6);
    out.push_back(fix->compute_vector(13));  // f_ID[14]: heat in through wall 0, the floor
    out.push_back(fix->compute_vector(5));
    delete lmp;
    if (mesh) std::remove(stl.c_str());
    return out;
}

TEST(SqWall, MeshFloorEqualsPlaneForTwoExponents) {
    const std::vector<double> plane = floor_run(false), mesh = floor_run(true);
    std::printf("[floor] plane: mean T %.12g K, rate %.6g W, wall heat %.6g J; mesh: %.12g K, %.6g W, %.6g J\n",
                plane[0], plane[5], plane[6], mesh[0], mesh[5], mesh[6]);
    EXPECT_GT(plane[6], 0);  // heat came in through the floor
    EXPECT_GT(plane[0], 300);
    for (std::size_t k = 0; k < 7; ++k) EXPECT_NEAR(mesh[k], plane[k], 1e-12 * std::fabs(plane[k])) << "column " << k;
    EXPECT_LT(std::fabs(mesh[7]), 1e-12);
}

const double kS = 0.57735026918962573;  // 1/sqrt(3)
INSTANTIATE_TEST_SUITE_P(
    Shapes, SqContact,
    ::testing::Values(
        // blocky m = 6 against blocky m = 8, both rotated; touching (overlap 1e-8 of the size)
        Case{"blocky6_blocky8", {0.002, 0.0015, 0.001, 6, {0.9, 0.1, 0.3, -0.2}},
             {0.0015, 0.0015, 0.0012, 8, {0.7, -0.4, 0.2, 0.5}}, {kS, kS, kS}, 1e-8},
        // elongated 3:1:1 (m = 2.5) against a near-sphere (m = 2, 1.5:1.5:1.4), side contact
        Case{"elongated_nearsphere", {0.001, 0.001, 0.003, 2.5, {0.8, 0.6, 0.0, 0.0}},
             {0.0015, 0.0015, 0.0014, 2, {0.95, 0.0, 0.3, 0.1}}, {0.6, 0.8, 0.0}, 1e-8},
        // the same with a real overlap (1e-3 of the size): the point is inside both, by about half of it
        Case{"elongated_nearsphere_overlap", {0.001, 0.001, 0.003, 2.5, {0.8, 0.6, 0.0, 0.0}},
             {0.0015, 0.0015, 0.0014, 2, {0.95, 0.0, 0.3, 0.1}}, {0.6, 0.8, 0.0}, 1e-3},
        // two exponents (n1 != n2): a cylinder-like body (n1 = 8 along z, round n2 = 2 section)
        // against a pillow (n1 = 2.5, square-ish n2 = 6 section), both rotated; the fix's thermal
        // body is each atom's own two-exponent shape (surface_distance uses its implicit function)
        Case{"two_exponents", {0.0012, 0.001, 0.002, 8, {0.9, 0.2, -0.3, 0.1}, 2},
             {0.0015, 0.0013, 0.001, 2.5, {0.6, -0.3, 0.5, 0.4}, 6}, {kS, -kS, kS}, 1e-8}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
