// SqBodies (thermal_bodies.hpp): fix ibd/superquadric on atom_style superquadric (docs/sqhost.md):
// each atom's superquadric and quaternion, contacts as the host's superquadric surface model
// finds them (sq_atoms.hpp). On Debian's host make_thermal_bodies never makes one.
#include <algorithm>
#include <string>

#include "atom.h"
#include "liggghts/contact_pairs.hpp"
#include "liggghts/thermal_bodies.hpp"
#include "tri_mesh.h"

namespace ibd::lig {

namespace {

Offset offset_from(const LAMMPS_NS::Atom* atom, int i, const sq::Contact& c) {
    Offset offset;
    for (int d = 0; d < 3; ++d) offset[d] = c.point[d] - atom->x[i][d];
    return offset;
}

// From the centre of atom i to its projection on the plane of triangle `tri` of `mesh`.
std::array<double, 3> to_triangle_plane(LAMMPS_NS::TriMesh* mesh, int tri, const double* x) {
    double n[3], node0[3];
    mesh->surfaceNorm(tri, n);
    mesh->node(tri, 0, node0);
    const double dist = n[0] * (x[0] - node0[0]) + n[1] * (x[1] - node0[1]) + n[2] * (x[2] - node0[2]);
    return {-dist * n[0], -dist * n[1], -dist * n[2]};
}

}  // namespace

bool SqBodies::shape(int i, Shape& out) const { return sq::atom_shape(atom_, i, out).empty(); }

std::string SqBodies::shape_problem(int i) const {
    Shape shape;
    return sq::atom_shape(atom_, i, shape);
}

Quaternion SqBodies::initial_orientation(int i) const { return sq::atom_quaternion(atom_, i); }

void SqBodies::orient(int i, bool, double, Quaternion& q) const { q = sq::atom_quaternion(atom_, i); }  // fix nve/superquadric's

// The host's contact point algorithm runs once per pair and step, in the order of tags
// (identical bits on both owners).
bool SqBodies::pair_touches(int i, int j) {
    const std::pair<int, int> key = atom_->tag[i] < atom_->tag[j] ? std::make_pair(i, j) : std::make_pair(j, i);
    auto it = pairs_.find(key);
    if (it == pairs_.end()) it = pairs_.emplace(key, sq::pair_contact(atom_, error_, key.first, key.second)).first;
    return it->second.touching;
}

// Area: the contact_area rule of spheres with the atoms' radii (the bounding spheres, which the
// superquadric Hertz model uses for R*) at the superquadric overlap delta_n: hertz pi R* delta_n,
// overlap the lens circle of the two spheres at centre distance r1 + r2 - delta_n.
double SqBodies::pair_geometry(int i, long tag, int j, const AreaRule& rule, Offset& offset) const {
    const std::pair<int, int> key = atom_->tag[i] < tag ? std::make_pair(i, j) : std::make_pair(j, i);
    const sq::Contact& c = pairs_.at(key);  // pair_touches kept it this step
    offset = offset_from(atom_, i, c);
    const double r1 = atom_->radius[key.first], r2 = atom_->radius[key.second];
    const double overlap = rule.corrected_overlap(atom_->type[key.first], atom_->type[key.second], c.overlap);
    return contact_area(rule.mode, r1, r2, r1 + r2 - overlap);
}

bool SqBodies::wall_touches(int i, LAMMPS_NS::PrimitiveWall* wall) const {
    return sq::wall_contact(atom_, i, wall).touching;
}

// Wall: the particle's deepest point beyond the wall plane, area of a sphere of the atom's
// radius at the superquadric's overlap (fix wall/gran's R* = r).
double SqBodies::wall_geometry(int i, LAMMPS_NS::PrimitiveWall* wall, int wall_type, const AreaRule& rule,
                               Offset& offset) const {
    const sq::Contact c = sq::wall_contact(atom_, i, wall);
    offset = offset_from(atom_, i, c);
    return wall_contact_area(rule.mode, atom_->radius[i], rule.corrected_overlap(atom_->type[i], wall_type, c.overlap));
}

// Mesh walls: the bounding sphere touches the triangle; the superquadric must reach beyond the
// triangle's plane. Contact point and area as for a primitive plane.
bool SqBodies::triangle_touches(int i, LAMMPS_NS::TriMesh* mesh, const MeshHit& hit) const {
    return sq::plane_contact(atom_, i, to_triangle_plane(mesh, hit.tri, atom_->x[i]).data()).touching;
}

double SqBodies::triangle_geometry(int i, LAMMPS_NS::TriMesh* mesh, const MeshHit& hit, int wall_type,
                                   const AreaRule& rule, Offset& offset) const {
    const sq::Contact c = sq::plane_contact(atom_, i, to_triangle_plane(mesh, hit.tri, atom_->x[i]).data());
    offset = offset_from(atom_, i, c);
    return wall_contact_area(rule.mode, atom_->radius[i], rule.corrected_overlap(atom_->type[i], wall_type, c.overlap));
}

}  // namespace ibd::lig
