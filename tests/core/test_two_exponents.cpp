// Superquadrics with two exponents, (|x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 = 1 (the LIGGGHTS
// convention, n1 = Shape::m of z, n2 = Shape::n2 of the x-y cross-section): the mapping of
// docs/method.md section 1 against quadratures of the exact surface that do not use it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "ibd/geometry.hpp"
#include "ibd/metric.hpp"
#include "ibd/solver.hpp"
#include "geometry_checks.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

const Shape kShapes[] = {{1.0, 0.7, 0.5, 2, 4}, {0.6, 1.0, 0.8, 6, 3}, {1.0, 0.5, 0.9, 3, 8}};

std::string name(const Shape& s) {
    return "n1=" + std::to_string(s.m) + " n2=" + std::to_string(s.n2) + " a,b,c=" + std::to_string(s.a) +
           "," + std::to_string(s.b) + "," + std::to_string(s.c);
}

// Tanh-sinh quadrature of f over [lo, hi]: converges exponentially for integrands with algebraic
// singularities at the ends (the surface meets z = 0 like (1 - r)^(1/n1), the angular
// parametrisation below has powers of sin and cos). f(x, hi - x) gets the distance to hi
// computed without cancellation.
double tanh_sinh(double lo, double hi, const std::function<double(double, double)>& f, double step = 1.0 / 32) {
    const double half = 0.5 * (hi - lo);
    double sum = 0;
    for (int k = -int(4.5 / step); k <= int(4.5 / step); ++k) {
        const double u = 0.5 * M_PI * std::sinh(k * step);
        const double e = std::exp(-2.0 * std::fabs(u));
        const double complement = 2.0 * e / (1.0 + e);  // 1 - |tanh u|
        const double weight = 0.5 * M_PI * std::cosh(k * step) * 4.0 * e / ((1.0 + e) * (1.0 + e));
        if (weight < 1e-300) continue;
        const double from_lo = k < 0 ? half * complement : half * (2.0 - complement);
        const double to_hi = k > 0 ? half * complement : half * (2.0 - complement);
        sum += weight * f(lo + from_lo, to_hi);
    }
    return sum * half * step;
}

// Brute-force volume: 8 times the integral of the height z(x, y) over the quarter cross-section.
double integrated_volume(const Shape& s) {
    const double p = s.m / s.n2;
    return 8.0 * tanh_sinh(0.0, s.a, [&](double x, double) {
               const double ymax = s.b * std::pow(1.0 - std::pow(x / s.a, s.n2), 1.0 / s.n2);
               return tanh_sinh(0.0, ymax, [&](double y, double) {
                   const double r = std::pow(x / s.a, s.n2) + std::pow(y / s.b, s.n2);
                   return s.c * std::pow(std::max(0.0, 1.0 - std::pow(r, p)), 1.0 / s.m);
               });
           });
}

// Surface area from the usual angular parametrisation of one octant (eps_i = 2/n_i):
// x = a C^e1(eta) C^e2(om), y = b C^e1(eta) S^e2(om), z = c S^e1(eta); |x_eta x x_om| in closed form.
double integrated_area(const Shape& s) {
    const double e1 = 2.0 / s.m, e2 = 2.0 / s.n2;
    return 8.0 * tanh_sinh(0.0, 0.5 * M_PI, [&](double eta, double eta_to_end) {
               const double se = std::sin(eta), ce = std::sin(eta_to_end);
               return tanh_sinh(0.0, 0.5 * M_PI, [&](double om, double om_to_end) {
                   const double so = std::sin(om), co = std::sin(om_to_end);
                   const double nx = s.b * s.c * e1 * e2 * std::pow(se, e1 - 1) * std::pow(ce, e1 + 1) *
                                     std::pow(so, e2 - 1) * co;
                   const double ny = s.a * s.c * e1 * e2 * std::pow(se, e1 - 1) * std::pow(ce, e1 + 1) *
                                     std::pow(co, e2 - 1) * so;
                   const double nz = s.a * s.b * e1 * e2 * std::pow(ce, 2 * e1 - 1) * se *
                                     (std::pow(co, e2 + 1) * std::pow(so, e2 - 1) +
                                      std::pow(so, e2 + 1) * std::pow(co, e2 - 1));
                   return std::sqrt(nx * nx + ny * ny + nz * nz);
               });
           });
}

TEST(TwoExponents, QuadraturesReproduceClosedFormsOfTheEllipsoid) {
    // The reference quadratures themselves, where closed forms exist: n1 = n2 = 2.
    const Shape sphere{1, 1, 1, 2, 2}, prolate{1, 1, 2, 2, 2};
    EXPECT_NEAR(integrated_volume(sphere), 4.0 / 3.0 * M_PI, 1e-11);
    EXPECT_NEAR(integrated_area(sphere), 4.0 * M_PI, 1e-11);
    const double e = std::sqrt(1.0 - 1.0 / 4.0);  // prolate spheroid, a = 1, c = 2
    EXPECT_NEAR(integrated_area(prolate), 2 * M_PI * (1 + 2 / e * std::asin(e)), 1e-10);
}

TEST(TwoExponents, ClosedFormVolumeMatchesABruteForceIntegral) {
    for (const Shape& s : kShapes) {
        const double brute = integrated_volume(s);
        std::printf("%s: volume closed form %.15f, integral %.15f\n", name(s).c_str(), s.volume(), brute);
        EXPECT_NEAR(s.volume(), brute, 1e-11 * brute) << name(s);
    }
    // The one-exponent formula is the n1 = n2 case.
    EXPECT_NEAR((Shape{1, 2, 3, 4, 4 * (1 + 1e-12)}.volume()), (Shape{1, 2, 3, 4}.volume()), 1e-10);
}

TEST(TwoExponents, CubeFacesLandOnTheSurface) {
    for (const Shape& s : kShapes)
        for (int d = 0; d < 3; ++d)
            for (double side : {-1.0, 1.0})
                for (double u = -1; u <= 1.0001; u += 1.0 / 16)
                    for (double v = -1; v <= 1.0001; v += 1.0 / 16) {
                        Vec3 xi{};
                        xi[d] = side;
                        xi[(d + 1) % 3] = u;
                        xi[(d + 2) % 3] = v;
                        ASSERT_NEAR(s.implicit(map_to_body(s, xi)), 1.0, 1e-12)
                            << name(s) << " face " << d << " " << side << " at " << u << " " << v;
                    }
}

TEST(TwoExponents, InteriorIsInsideAndTheMappingIsOrientedEverywhereButOnTheEdges) {
    // det F > 0 on the closed cube except its 12 edges, where two faces meet on a smooth surface
    // (rank-deficient there for one exponent too; the metric never samples an edge).
    const int n = 24;
    for (const Shape& s : kShapes)
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j)
                for (int k = 0; k <= n; ++k) {
                    const Vec3 xi{-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n, -1.0 + 2.0 * k / n};
                    const int on_faces = (i % n == 0) + (j % n == 0) + (k % n == 0);
                    if (on_faces >= 2) continue;
                    ASSERT_GT(det(jacobian(s, xi)), 1e-4 * s.a * s.b * s.c) << name(s) << " i,j,k " << i << j << k;
                    if (on_faces == 0) ASSERT_LT(s.implicit(map_to_body(s, xi)), 1.0) << name(s);
                }
}

TEST(TwoExponents, AnalyticJacobianMatchesFiniteDifferences) {
    for (const Shape& s : kShapes)
        test::expect_jacobian_matches_finite_differences(
            s, {Vec3{0.3, -0.6, 0.2}, Vec3{0.9, 0.95, -0.7}, Vec3{-0.1, 0.0, 0.8}, Vec3{0.5, 0.5, 0.5},
                Vec3{0.0, 0.0, 0.4}, Vec3{1e-3, -2e-3, -0.9}, Vec3{0.7, -0.4, 0.0}, Vec3{0.6, 0.8, 1e-3},
                Vec3{0.2, 0.3, 0.999}, Vec3{0.99, -0.2, 0.3}},
            name(s));
}

TEST(TwoExponents, MappingIsSingularAtCubeCorners) {
    for (const Shape& s : kShapes) EXPECT_NEAR(det(jacobian(s, {1, -1, 1})), 0.0, 1e-12) << name(s);
}

TEST(TwoExponents, ApproachesTheOneExponentMapAsN2TendsToN1) {
    // The construction is the one-exponent map at n1 = n2, not only by the separate code path.
    for (double m : {2.0, 3.0, 4.5}) {
        const Shape one{1, 0.8, 0.6, m}, two{1, 0.8, 0.6, m, m * (1 + 1e-9)};
        for (const Vec3& xi : {Vec3{0.3, -0.6, 0.2}, Vec3{0.9, 0.95, -0.7}, Vec3{1, 0.4, -0.3}}) {
            const Vec3 x1 = map_to_body(one, xi), x2 = map_to_body(two, xi);
            const Mat3 f1 = jacobian(one, xi), f2 = jacobian(two, xi);
            for (int i = 0; i < 3; ++i) {
                EXPECT_NEAR(x1[i], x2[i], 1e-8) << "m=" << m;
                for (int j = 0; j < 3; ++j) EXPECT_NEAR(f1[i][j], f2[i][j], 1e-8) << "m=" << m;
            }
        }
    }
}

TEST(TwoExponents, EqualExponentsAreBitForBitTheOneExponentShape) {
    const Shape one{1.0, 0.8, 0.6, 4}, same{1.0, 0.8, 0.6, 4, 4};
    EXPECT_FALSE(same.two_exponents());
    auto bits_equal = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
    EXPECT_TRUE(bits_equal(one.volume(), same.volume()));
    for (const Vec3& xi : {Vec3{0.3, -0.6, 0.2}, Vec3{0.9, 0.95, -0.7}, Vec3{1, 0.4, -0.3}}) {
        EXPECT_TRUE(bits_equal(map_to_body(one, xi), map_to_body(same, xi)));
        EXPECT_TRUE(bits_equal(jacobian(one, xi), jacobian(same, xi)));
        const Vec3 x = map_to_body(one, xi);
        EXPECT_TRUE(bits_equal(one.implicit(x), same.implicit(x)));
        EXPECT_TRUE(bits_equal(map_from_body(one, x), map_from_body(same, x)));
    }
    const Metric m1(one, 8), m2(same, 8);
    EXPECT_EQ(0, std::memcmp(m1.volume().data(), m2.volume().data(), m1.volume().size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(m1.kface<double>().data(), m2.kface<double>().data(),
                             m1.kface<double>().size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(m1.barea<double>().data(), m2.barea<double>().data(),
                             m1.barea<double>().size() * sizeof(double)));
    MetricCache cache;  // one metric for both spellings, another for a different n2
    EXPECT_EQ(cache.get(one, 8).get(), cache.get(same, 8).get());
    EXPECT_NE(cache.get(one, 8).get(), cache.get({1.0, 0.8, 0.6, 4, 3}, 8).get());
    EXPECT_EQ(cache.size(), 2u);
}

struct GridErrors {
    double e[3];  // grids 8, 16, 32
    double order() const { return std::log2(e[1] / e[2]); }
};

TEST(TwoExponents, MappedVolumeAndSurfaceConvergeAtSecondOrder) {
    for (const Shape& s : kShapes) {
        const ScaledShape u = normalise(s);
        const double volume = s.volume(), area = integrated_area(s);
        GridErrors ev{}, ea{};
        for (int g = 0; g < 3; ++g) {
            const Metric m(u.unit, 8 << g);
            ev.e[g] = std::fabs(m.total_volume() * std::pow(u.scale, 3) / volume - 1);
            ea.e[g] = std::fabs(m.total_boundary_area() * u.scale * u.scale / area - 1);
        }
        std::printf("%s: V %.12f rel err %.2e %.2e %.2e order %.2f | A %.12f rel err %.2e %.2e %.2e order %.2f\n",
                    name(s).c_str(), volume, ev.e[0], ev.e[1], ev.e[2], ev.order(), area, ea.e[0], ea.e[1],
                    ea.e[2], ea.order());
        EXPECT_LT(ev.e[2], 5e-3) << name(s);
        EXPECT_LT(ea.e[2], 5e-3) << name(s);
        EXPECT_GE(ev.order(), 1.8) << name(s);
        EXPECT_GE(ea.order(), 1.8) << name(s);
    }
}

TEST(TwoExponents, BoundaryFaceCentresLieOnTheSurface) {
    for (const Shape& s : kShapes) {
        const ScaledShape u = normalise(s);
        const Metric m(u.unit, 8);
        for (const Vec3& x : m.boundary_face_centres()) ASSERT_NEAR(u.unit.implicit(x), 1.0, 1e-12) << name(s);
    }
}

TEST(TwoExponents, InverseMappingRecoversComputationalCoordinates) {
    for (const Shape& s : kShapes)
        test::expect_inverse_mapping_recovers(s, {Vec3{0.3, -0.6, 0.2}, Vec3{0.9, 0.5, -0.7}, Vec3{-0.1, 0.0, 0.8},
                                                  Vec3{1.0, 0.3, -0.4}, Vec3{-0.2, -1.0, 0.95}, Vec3{0.0, 0.0, 0.0},
                                                  Vec3{0.0, 0.0, -1.0}, Vec3{0.95, -0.9, 0.97}},
                                              name(s));
}

TEST(TwoExponents, SurfacePointsLocateTheirBoundaryFace) { test::expect_surface_points_locate_their_faces(kShapes[1]); }

TEST(TwoExponents, ValidationNamesTheBadExponent) {
    EXPECT_NE((Shape{1, 1, 1, 4, 1.5}.validate().find("n2 = 1.5")), std::string::npos);
    EXPECT_NE((Shape{1, 1, 1, 4, -3}.validate().find("n2 = -3")), std::string::npos);
    EXPECT_NE((Shape{1, 1, 1, 1.5, 4}.validate().find("m = 1.5")), std::string::npos);
    EXPECT_TRUE((Shape{1, 1, 1, 4, 2.5}.validate().empty()));
    EXPECT_TRUE((Shape{1, 1, 1, 4, 0}.validate().empty()));  // 0: n2 = m
    EXPECT_NE(validate_sharpness("n2", 0).find("n2 = 0"), std::string::npos);
    EXPECT_THROW(make_solver(Shape{1, 1, 1, 4, 1.9}, 8, Material{}, Boundary::adiabatic(8)), std::invalid_argument);
}

TEST(TwoExponents, AdiabaticBodyConservesHeat) {
    const int n = 8;
    const Shape s{2e-3, 1.2e-3, 1e-3, 3, 8};
    auto solver = make_solver(s, n, Material{2.0, 2500, 900}, Boundary::adiabatic(n));
    solver->set_field([](const Vec3& x) { return 300 + 2e4 * x[0] + 5e7 * x[1] * x[2] + 1e5 * x[2]; });
    const double e0 = solver->energy();
    const Stats before = solver->stats();
    const double diffusion_time = 1e-6 / (2.0 / (2500 * 900));  // (1 mm)^2 / alpha
    ASSERT_TRUE(solver->advance(0.2 * diffusion_time).ok);
    const Stats after = solver->stats();
    std::printf("n1=3 n2=8 adiabatic: spread %.3f -> %.3f K, drift %.2e\n", before.max_T - before.min_T,
                after.max_T - after.min_T, solver->energy_rel_drift());
    EXPECT_LT(after.max_T - after.min_T, 0.7 * (before.max_T - before.min_T));  // the field did move
    EXPECT_LE(std::fabs(solver->energy_rel_drift()), 1e-12);
    EXPECT_LE(std::fabs(solver->energy() / e0 - 1), 1e-12);
    EXPECT_NEAR(solver->metric().total_volume() * std::pow(solver->scale(), 3), s.volume(), 2e-2 * s.volume());
}

}  // namespace
}  // namespace ibd
