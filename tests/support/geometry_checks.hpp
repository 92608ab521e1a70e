// Checks of the cube-to-superquadric mapping (docs/method.md section 1) that the one- and the
// two-exponent geometry tests run on their own shapes.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <string>

#include "ibd/geometry.hpp"
#include "ibd/metric.hpp"

namespace ibd::test {

// The analytic Jacobian of map_to_body at each point equals central differences (step 1e-6)
// to 1e-7 (1 + |entry|).
inline void expect_jacobian_matches_finite_differences(const Shape& s, std::initializer_list<Vec3> points,
                                                       const std::string& label) {
    const double eps = 1e-6;
    for (const Vec3& xi : points) {
        const Mat3 f = jacobian(s, xi);
        for (int j = 0; j < 3; ++j) {
            Vec3 lo = xi, hi = xi;
            lo[j] -= eps;
            hi[j] += eps;
            const Vec3 a = map_to_body(s, lo), b = map_to_body(s, hi);
            for (int i = 0; i < 3; ++i)
                EXPECT_NEAR(f[i][j], (b[i] - a[i]) / (2 * eps), 1e-7 * (1 + std::fabs(f[i][j])))
                    << label << " dx" << i << "/dxi" << j << " at " << xi[0] << " " << xi[1] << " " << xi[2];
        }
    }
}

// map_from_body(map_to_body(xi)) = xi to 1e-9, with a Newton residual below 1e-12.
inline void expect_inverse_mapping_recovers(const Shape& s, std::initializer_list<Vec3> points,
                                            const std::string& label) {
    for (const Vec3& xi : points) {
        double res = 1;
        const Vec3 back = map_from_body(s, map_to_body(s, xi), &res);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], xi[i], 1e-9) << label;
        EXPECT_LT(res, 1e-12) << label;
    }
}

// The centre of boundary face (d, side, pe, pf) of a grid-12 metric, scaled to the body, is
// located on that very face, for a spread of faces on every side.
inline void expect_surface_points_locate_their_faces(const Shape& s) {
    const ScaledShape u = normalise(s);
    const Metric m(u.unit, 12);
    for (int d = 0; d < 3; ++d)
        for (int side = 0; side < 2; ++side)
            for (int pe : {0, 5, 11})
                for (int pf : {1, 6, 10}) {
                    Vec3 x = m.boundary_face_centre(d, side, pe, pf);
                    for (double& v : x) v *= u.scale;
                    const SurfaceLocation loc = locate_surface(m, u.scale, x);
                    EXPECT_EQ(loc.d, d);
                    EXPECT_EQ(loc.side, side);
                    EXPECT_EQ(loc.pe, pe);
                    EXPECT_EQ(loc.pf, pf);
                }
}

}  // namespace ibd::test
