// Geometry of a touching pair of spheres for contact heat (docs/contacts.md), without LIGGGHTS.
// Every function takes the pair in a fixed order (side 1 = the lower atom tag) so that both
// owners of a pair evaluate the identical floating-point expression.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "ibd/geometry.hpp"
#include "liggghts/fix_args.hpp"

namespace ibd::lig {

constexpr double kPairPi = 3.14159265358979323846;

// Contact area A (m^2) of spheres r1, r2 whose centres are d apart (overlap delta = r1 + r2 - d):
//  Hertz:   a^2 = R* delta, R* = r1 r2 / (r1 + r2) (Johnson, Contact Mechanics, eq. 4.23);
//  Overlap: the circle where the two surfaces intersect, as LIGGGHTS fix heat/gran/conduction
//           computes it (its default area mode, no area_correction):
//           A = -pi/4 (d - r1 - r2)(d + r1 - r2)(d - r1 + r2)(d + r1 + r2) / d^2  (~ 2 x Hertz).
inline double contact_area(ContactArea mode, double r1, double r2, double d) {
    if (mode == ContactArea::Hertz) return kPairPi * (r1 * r2 / (r1 + r2)) * ((r1 + r2) - d);
    return -kPairPi / 4 * ((d - r1 - r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)) / (d * d);
}

// Contact area of a sphere r overlapping a plane by delta: Hertz with R* = r, pi r delta; or the
// circle where the sphere's surface cuts the plane, pi (2 r delta - delta^2) ("overlap").
inline double wall_contact_area(ContactArea mode, double r, double delta) {
    if (mode == ContactArea::Hertz) return kPairPi * r * delta;
    return kPairPi * (2 * r * delta - delta * delta);
}

// Contact point seen from a sphere of radius r: the middle of the overlap along the centre line,
// offset (world frame) from its centre, for unit normal n towards the partner and overlap delta.
inline std::array<double, 3> contact_offset(const double* n, double r, double delta) {
    const double s = r - 0.5 * delta;
    return {s * n[0], s * n[1], s * n[2]};
}

// How contact areas are taken (contact_area, area_correction; docs/contacts.md). With
// area_correction a softened Young's modulus overlaps more than the real one under the same
// force: the area is taken at the real overlap, delta times a factor per pair of atom types
// (wall types too).
struct AreaRule {
    ContactArea mode = ContactArea::Hertz;
    int ntypes = 0;
    std::vector<double> overlap_ratio;  // ntypes x ntypes by (type_i - 1, type_j - 1); empty: none
    bool corrects() const { return !overlap_ratio.empty(); }
    double corrected_overlap(int type_i, int type_j, double delta) const {
        if (overlap_ratio.empty()) return delta;
        return delta * overlap_ratio[static_cast<std::size_t>(type_i - 1) * ntypes + (type_j - 1)];
    }
};

// v_body = R(q)^T v_world for the body-to-world quaternion q = (w, x, y, z) of the fix.
inline std::array<double, 3> to_body(const std::array<double, 4>& q, const std::array<double, 3>& v) {
    return ibd::rotate_inverse(q, v);
}

}  // namespace ibd::lig
