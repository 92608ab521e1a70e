// SphereBodies (thermal_bodies.hpp): thermal bodies from the `shape` keyword on any host.
#include "liggghts/thermal_bodies.hpp"

#include <cmath>

#include "atom.h"
#include "liggghts/orientation.hpp"
#include "primitive_wall.h"

namespace ibd::lig {

bool SphereBodies::shape(int i, Shape& out) const {
    return atom_shape(cfg_, atom_->type[i], atom_->radius[i], out);
}

Quaternion SphereBodies::initial_orientation(int i) const {
    return cfg_.orientation_random ? random_quaternion(cfg_.seed, atom_->tag[i]) : cfg_.q_fixed;
}

void SphereBodies::orient(int i, bool lumps, double dt, Quaternion& q) const {
    if (!lumps) rotate_by(q, atom_->omega[i], dt);
}

double SphereBodies::pair_geometry(int i, long tag, int j, const AreaRule& rule, Offset& offset) const {
    double** x = atom_->x;
    const double* r = atom_->radius;
    double n[3];
    const int i1 = tag > atom_->tag[i] ? i : j, i2 = i1 == i ? j : i;
    const double dx = x[i2][0] - x[i1][0], dy = x[i2][1] - x[i1][1], dz = x[i2][2] - x[i1][2];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double sign = i1 == i ? 1.0 : -1.0;
    n[0] = sign * dx / d, n[1] = sign * dy / d, n[2] = sign * dz / d;
    const double delta = r[i] + r[j] - d;
    offset = contact_offset(n, r[i], delta);
    // area_correction: the centre distance at which the unsoftened spheres would overlap.
    const double d_area = !rule.corrects()
                              ? d
                              : (r[i1] + r[i2]) - rule.corrected_overlap(atom_->type[i1], atom_->type[i2], (r[i1] + r[i2]) - d);
    return contact_area(rule.mode, r[i1], r[i2], d_area);
}

double SphereBodies::wall_geometry(int i, LAMMPS_NS::PrimitiveWall* wall, int wall_type, const AreaRule& rule,
                                   Offset& offset) const {
    const double r = atom_->radius[i];
    double v[3] = {0, 0, 0}, n[3];
    const double delta = -wall->resolveContact(atom_->x[i], r, v);
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int d = 0; d < 3; ++d) n[d] = v[d] / len;
    offset = contact_offset(n, r, delta);
    return wall_contact_area(rule.mode, r, rule.corrected_overlap(atom_->type[i], wall_type, delta));
}

double SphereBodies::triangle_geometry(int i, LAMMPS_NS::TriMesh*, const MeshHit& h, int wall_type,
                                       const AreaRule& rule, Offset& offset) const {
    const double r = atom_->radius[i];
    double n[3];
    const double delta = h.overlap;
    const double len = std::sqrt(h.to_wall[0] * h.to_wall[0] + h.to_wall[1] * h.to_wall[1] + h.to_wall[2] * h.to_wall[2]);
    for (int d = 0; d < 3; ++d) n[d] = h.to_wall[d] / len;
    offset = contact_offset(n, r, delta);
    return wall_contact_area(rule.mode, r, rule.corrected_overlap(atom_->type[i], wall_type, delta));
}

std::unique_ptr<ThermalBodies> make_thermal_bodies(LAMMPS_NS::Atom* atom, LAMMPS_NS::Error* error,
                                                   const FixConfig& cfg) {
    if (sq::host_has_shapes(atom)) return std::make_unique<SqBodies>(atom, error);
    return std::make_unique<SphereBodies>(atom, cfg);
}

}  // namespace ibd::lig
