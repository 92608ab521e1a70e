// Observed orders: in time against a tiny-dt reference of the same spatial discretisation
// (so the spatial error cancels), and in space for sphere cooling against the series.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "ibd_test.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

constexpr int kGrid = 8;
constexpr double kTend = 0.05;

// Unit sphere, surface at 0, smooth initial field 1 - r^2 (consistent with the boundary).
std::unique_ptr<ParticleSolver> smooth_sphere() {
    auto s = make_solver(Shape{1, 1, 1, 2}, kGrid, Material{}, test::dirichlet_all(kGrid, 0));
    s->set_field([](const Vec3& x) { return 1.0 - (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); });
    return s;
}

const std::vector<double>& reference_field() {
    static const std::vector<double> ref = [] {
        auto s = smooth_sphere();
        EXPECT_TRUE(test::run(*s, "rkl2", kTend, 4000));
        return test::field(*s);
    }();
    return ref;
}

double error_with(const std::string& scheme, long steps) {
    auto s = smooth_sphere();
    EXPECT_TRUE(test::run(*s, scheme, kTend, steps));
    return test::max_diff(test::field(*s), reference_field());
}

struct OrderCase {
    std::string scheme;
    std::vector<long> steps;  // doubling
    double min_order;
};

class TemporalOrder : public ::testing::TestWithParam<OrderCase> {};

TEST_P(TemporalOrder, ObservedOrderInTime) {
    const OrderCase& c = GetParam();
    std::vector<double> err;
    for (long n : c.steps) err.push_back(error_with(c.scheme, n));
    for (std::size_t i = 1; i < err.size(); ++i) {
        const double order = std::log2(err[i - 1] / err[i]);
        std::printf("%s steps %ld -> %ld: error %.3e -> %.3e, order %.3f\n", c.scheme.c_str(),
                    c.steps[i - 1], c.steps[i], err[i - 1], err[i], order);
        EXPECT_GE(order, c.min_order) << c.scheme;
    }
}

// Euler's step must stay below its own limit (about 7.6e-5 s here, kTend / 660) so that each
// call is one forward-Euler step of the requested size.
INSTANTIATE_TEST_SUITE_P(
    Schemes, TemporalOrder,
    ::testing::Values(OrderCase{"rkl2", {10, 20, 40}, 1.8}, OrderCase{"implicit", {10, 20, 40}, 1.8},
                      OrderCase{"trbdf2", {10, 20, 40}, 1.8},
                      OrderCase{"implicit-be", {10, 20, 40}, 0.9},
                      OrderCase{"euler", {800, 1600, 3200}, 0.9}),
    [](const auto& info) {
        std::string n = info.param.scheme;
        for (char& ch : n)
            if (ch == '-') ch = '_';
        return n;
    });

// Sphere cooling (R = alpha = 1, T0 = 1, surface 0) at t = 0.14 with TR-BDF2, dt = 0.01.
double sphere_cooling_error(int n) {
    auto s = make_solver(Shape{1, 1, 1, 2}, n, Material{}, test::dirichlet_all(n, 0));
    s->fill(1);
    EXPECT_TRUE(test::run(*s, "trbdf2", 0.14, 14));
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    return test::sphere_max_error(*s, 0.14, 1.0);
}

TEST(SpatialOrder, SphereCooling16To32) {
    const double e16 = sphere_cooling_error(16), e32 = sphere_cooling_error(32);
    const double order = std::log2(e16 / e32);
    std::printf("sphere cooling max_abs_err: grid 16 %.4e, grid 32 %.4e, order %.3f\n", e16, e32,
                order);
    EXPECT_GE(order, 1.8);
    EXPECT_LE(e32, 1.5e-3);
}


// Sphere (R = k = alpha = rho c_p = 1) heated by a uniform surface flux q = 1 from T = 0: after
// the transients (the slowest decays as exp(-20.19 t)) the field is the mean plus
// q R / k (r^2 / (2 R^2) - 3/10) (Carslaw & Jaeger 9.3). The flux faces' cross terms read the
// second-order one-sided gradients next to the boundary (docs/method.md section 2.3).
// Measured: 8.3e-3, 1.35e-3, 3.2e-4 (orders 2.63, 2.09; the cube-edge cells keep first-order
// gradients, ibd_second_order_gradient); with first-order one-sided differences everywhere the
// cells at the cube edges ran hot by at least 9e-3, 4.3e-3, 1.6e-3 (order ~1.2).
double sphere_flux_error(int n) {
    const Boundary bc = Boundary::from_rules(n, {{PatchSelector::All, PatchBc::neumann(1.0)}});
    auto s = make_solver(Shape{1, 1, 1, 2}, n, Material{}, bc);
    s->fill(0);
    EXPECT_TRUE(test::run(*s, "trbdf2", 1.0, 20));
    double mean = 0, volume = 0;
    for (std::size_t c = 0; c < s->cells(); ++c) {
        mean += s->value(c) * s->metric().volume()[c];
        volume += s->metric().volume()[c];
    }
    mean /= volume;
    double m = 0;
    for (std::size_t c = 0; c < s->cells(); ++c) {
        const Vec3 x = s->cell_position(c);
        const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        m = std::max(m, std::fabs(s->value(c) - mean - (0.5 * r2 - 0.3)));
    }
    return m;
}

TEST(SpatialOrder, SphereSurfaceFlux8To16To32) {
    const double e8 = sphere_flux_error(8), e16 = sphere_flux_error(16), e32 = sphere_flux_error(32);
    std::printf("sphere under uniform surface flux, max |T - mean - exact profile|: grid 8 %.4e, "
                "16 %.4e, 32 %.4e, orders %.3f %.3f\n", e8, e16, e32, std::log2(e8 / e16),
                std::log2(e16 / e32));
    EXPECT_GE(std::log2(e16 / e32), 1.8);
}

}  // namespace
}  // namespace ibd
