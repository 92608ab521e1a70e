// Geometry of the cube-to-superquadric mapping (docs/method.md section 1).
#include <gtest/gtest.h>

#include <cmath>

#include "ibd/geometry.hpp"
#include "ibd/metric.hpp"
#include "geometry_checks.hpp"

namespace ibd {
namespace {

const Shape kShapes[] = {{1, 1, 1, 2}, {2, 2, 1, 4}, {1, 1, 1, 6}, {2, 2, 1, 20},
                         {1, 0.5, 0.3, 2.5}, {4, 1, 1, 3}};

TEST(Geometry, CubeFacesLandOnTheSurface) {
    for (const Shape& s : kShapes)
        for (int d = 0; d < 3; ++d)
            for (double side : {-1.0, 1.0})
                for (double u = -1; u <= 1.0001; u += 0.125)
                    for (double v = -1; v <= 1.0001; v += 0.125) {
                        Vec3 xi{};
                        xi[d] = side;
                        xi[(d + 1) % 3] = u;
                        xi[(d + 2) % 3] = v;
                        EXPECT_NEAR(s.implicit(map_to_body(s, xi)), 1.0, 1e-13)
                            << "m=" << s.m << " face " << d << " " << side;
                    }
}

TEST(Geometry, InteriorPointsAreInside) {
    for (const Shape& s : kShapes)
        for (double t : {0.0, 0.3, 0.7, 0.99}) EXPECT_LT(s.implicit(map_to_body(s, {t, -t, 0.5 * t})), 1.0);
}

TEST(Geometry, AnalyticJacobianMatchesFiniteDifferences) {
    for (const Shape& s : kShapes)
        test::expect_jacobian_matches_finite_differences(
            s, {Vec3{0.3, -0.6, 0.2}, Vec3{0.9, 0.95, -0.7}, Vec3{-0.1, 0.0, 0.8}, Vec3{0.5, 0.5, 0.5}},
            "m=" + std::to_string(s.m));
}

TEST(Geometry, MappingIsSingularAtCubeCorners) {
    // docs/method.md section 1: at xi = (1,1,1) F = (1/3)^(1/m) [(3/2) I - (1/2) 1 1^T], rank 2.
    for (double m : {2.0, 4.0, 20.0}) {
        const Mat3 f = jacobian({1, 1, 1, m}, {1, 1, 1});
        const double scale = std::pow(1.0 / 3.0, 1.0 / m);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                EXPECT_NEAR(f[i][j], scale * ((i == j ? 1.5 : 0.0) - 0.5), 1e-12);
        EXPECT_NEAR(det(f), 0.0, 1e-12);
    }
    EXPECT_LT(det(jacobian({1, 1, 1, 2}, {0.999, 0.999, 0.999})), 1e-4);
}

TEST(Geometry, TransformedConductivityIsSymmetricPositiveDefinite) {
    for (const Shape& s : kShapes)
        for (const Vec3& xi : {Vec3{0.3, -0.6, 0.2}, Vec3{0.95, 0.9, -0.85}, Vec3{0, 0, 0}}) {
            const Mat3 k = transformed_conductivity(jacobian(s, xi), identity3());
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) EXPECT_NEAR(k[i][j], k[j][i], 1e-12 * (1 + std::fabs(k[i][j])));
            // Leading principal minors (Sylvester).
            EXPECT_GT(k[0][0], 0);
            EXPECT_GT(k[0][0] * k[1][1] - k[0][1] * k[1][0], 0);
            EXPECT_GT(det(k), 0);
        }
}

TEST(Geometry, TransformedConductivityOfAScaledIdentityMapIsK) {
    // At xi = 0 the mapping is x = s xi to first order: F = diag(a, b, c) and
    // Khat = J F^-1 K F^-T; for a = b = c = 1 that is K itself.
    Mat3 k{};
    k[0] = {2.0, 0.3, 0.1};
    k[1] = {0.3, 1.5, -0.2};
    k[2] = {0.1, -0.2, 1.0};
    const Mat3 kh = transformed_conductivity(jacobian({1, 1, 1, 4}, {0, 0, 0}), k);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(kh[i][j], k[i][j], 1e-14);
}

TEST(Geometry, ExactVolumeFormula) {
    EXPECT_NEAR((Shape{1, 1, 1, 2}.volume()), 4.0 / 3.0 * M_PI, 1e-12);
    EXPECT_NEAR((Shape{1, 2, 3, 2}.volume()), 4.0 / 3.0 * M_PI * 6, 1e-11);
    EXPECT_NEAR((Shape{1, 1, 1, 400}.volume()), 8.0, 0.02);  // box limit
}

double grid_volume_error(const Shape& s, int n) {
    const ScaledShape u = normalise(s);
    const Metric m(u.unit, n);
    return std::fabs(m.total_volume() * std::pow(u.scale, 3) - s.volume()) / s.volume();
}

TEST(Geometry, MappedGridVolumeConvergesAtSecondOrder) {
    for (const Shape& s : {Shape{1, 1, 1, 2}, Shape{2, 2, 1, 4}, Shape{1, 1, 1, 6}, Shape{2, 1, 1, 2.5}}) {
        const double e8 = grid_volume_error(s, 8), e16 = grid_volume_error(s, 16),
                     e32 = grid_volume_error(s, 32);
        const double order = std::log2(e16 / e32);
        EXPECT_LT(e32, 5e-3) << "m=" << s.m;
        EXPECT_GE(order, 1.8) << "m=" << s.m << " errors " << e8 << " " << e16 << " " << e32;
    }
}

TEST(Geometry, MappedSurfaceAreaOfTheSphereConverges) {
    const double e16 = std::fabs(Metric({1, 1, 1, 2}, 16).total_boundary_area() / (4 * M_PI) - 1);
    const double e32 = std::fabs(Metric({1, 1, 1, 2}, 32).total_boundary_area() / (4 * M_PI) - 1);
    EXPECT_LT(e32, 2e-3);
    EXPECT_GE(std::log2(e16 / e32), 1.8);
}

TEST(Geometry, InverseMappingRecoversComputationalCoordinates) {
    for (const Shape& s : kShapes)
        test::expect_inverse_mapping_recovers(s, {Vec3{0.3, -0.6, 0.2}, Vec3{0.9, 0.5, -0.7}, Vec3{-0.1, 0.0, 0.8},
                                                  Vec3{1.0, 0.3, -0.4}, Vec3{-0.2, -1.0, 0.95}, Vec3{0.0, 0.0, 0.0}},
                                              "m=" + std::to_string(s.m));
}

TEST(Geometry, SurfacePointsLocateTheirBoundaryFace) { test::expect_surface_points_locate_their_faces(Shape{2, 1, 1, 4}); }

TEST(Geometry, ShapeValidationNamesTheBadValue) {
    EXPECT_NE((Shape{0, 1, 1, 2}.validate().find("a = 0")), std::string::npos);
    EXPECT_NE((Shape{1, -1, 1, 2}.validate().find("b = -1")), std::string::npos);
    EXPECT_NE((Shape{1, 1, 1, 1.5}.validate().find("m = 1.5")), std::string::npos);
    EXPECT_TRUE((Shape{1, 1, 1, 2.5}.validate().empty()));
}

TEST(Geometry, MetricsAreSharedPerNormalisedShape) {
    MetricCache cache;
    const auto a = cache.get(normalise({2, 2, 1, 4}).unit, 8);
    const auto b = cache.get(normalise({4, 4, 2, 4}).unit, 8);  // same shape, twice the size
    const auto c = cache.get(normalise({4, 4, 2, 4}).unit, 12);
    EXPECT_EQ(a.get(), b.get());
    EXPECT_NE(a.get(), c.get());
    EXPECT_EQ(cache.size(), 2u);
}

}  // namespace
}  // namespace ibd
