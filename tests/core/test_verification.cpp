// Verification against analytic solutions (docs/method.md section 4) and the report's three scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ibd/reference.hpp"
#include "ibd/solver.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

struct Errors {
    double max_abs = 0, l2 = 0, centre = 0, mean = 0;
};

// Errors of a solved field against the sphere series (T0 = 1, surface/fluid at 0).
Errors sphere_errors(const ParticleSolver& s, double t, double biot, bool robin) {
    auto exact = [&](double r) {
        return robin ? reference::sphere_robin(r, t, 1, 1, biot) : reference::sphere_dirichlet(r, t, 1, 1);
    };
    Errors e;
    const std::vector<double>& vol = s.metric().volume();
    double sq = 0, total = 0, ref_mean = 0;
    for (std::size_t c = 0; c < s.cells(); ++c) {
        const Vec3 x = s.cell_position(c);
        const double ex = exact(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
        const double d = s.value(c) - ex;
        e.max_abs = std::max(e.max_abs, std::fabs(d));
        sq += vol[c] * d * d;
        total += vol[c];
        ref_mean += vol[c] * ex;
    }
    e.l2 = std::sqrt(sq / total);
    const Stats st = s.stats();
    e.centre = std::fabs(st.center_T - exact(0.0));
    e.mean = std::fabs(st.mean_T - ref_mean / total);
    return e;
}

Errors sphere_cooling(int n, double t) {
    auto s = make_solver({1, 1, 1, 2}, n, {1, 1, 1},
                         Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(0)}}));
    s->fill(1.0);
    EXPECT_TRUE(s->advance(t).ok);
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    return sphere_errors(*s, t, 0, false);
}

TEST(Verification, SphereCoolingSecondOrderAndAccurateAtGrid16) {
    const Errors e8 = sphere_cooling(8, 0.14), e16 = sphere_cooling(16, 0.14);
    const double order = std::log2(e8.l2 / e16.l2);
    RecordProperty("l2_8", std::to_string(e8.l2));
    RecordProperty("l2_16", std::to_string(e16.l2));
    RecordProperty("max_16", std::to_string(e16.max_abs));
    std::printf("sphere cooling t=0.14: grid 8 max %.3e l2 %.3e | grid 16 max %.3e l2 %.3e | order %.2f\n",
                e8.max_abs, e8.l2, e16.max_abs, e16.l2, order);
    EXPECT_GE(order, 1.8);
    EXPECT_LE(e16.max_abs, 5e-3);
}

class ConvectiveSphere : public ::testing::TestWithParam<double> {};

TEST_P(ConvectiveSphere, CentreAndMeanWithin1e2AtGrid16) {
    const double biot = GetParam(), t = 0.1;  // R = k = 1, so h = Bi
    const int n = 16;
    auto s = make_solver({1, 1, 1, 2}, n, {1, 1, 1},
                         Boundary::from_rules(n, {{PatchSelector::All, PatchBc::robin(biot, 0.0)}}));
    s->fill(1.0);
    ASSERT_TRUE(s->advance(t).ok);
    const Errors e = sphere_errors(*s, t, biot, true);
    std::printf("Bi %g t=%g grid 16: centre err %.3e mean err %.3e max %.3e (centre %.4f, exact %.4f)\n",
                biot, t, e.centre, e.mean, e.max_abs, s->stats().center_T,
                reference::sphere_robin(0, t, 1, 1, biot));
    EXPECT_LE(e.centre, 1e-2);
    EXPECT_LE(e.mean, 1e-2);
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    // The run is not trivial: the mean moved by more than the tolerance.
    EXPECT_GT(1.0 - s->stats().mean_T, 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Biot, ConvectiveSphere, ::testing::Values(0.1, 1.0, 10.0));

TEST(Verification, RobinSeriesRootsSatisfyTheirEquation) {
    for (double bi : {0.1, 1.0, 10.0})
        for (int k = 1; k <= 5; ++k) {
            const double z = reference::robin_root(k, bi);
            EXPECT_NEAR(1 - z / std::tan(z), bi, 1e-9);
        }
    // Bi -> large approaches the Dirichlet series.
    EXPECT_NEAR(reference::sphere_robin(0.3, 0.1, 1, 1, 1e6), reference::sphere_dirichlet(0.3, 0.1, 1, 1), 1e-4);
}

// The report's scenes (Figs. 2-4, diffusivity 1): bounded at every step, approaching steady state.
struct Scene {
    const char* name;
    Shape shape;
    double t0;
    std::vector<std::pair<PatchSelector, PatchBc>> rules;
    double t_end;
    double steady;
};

void PrintTo(const Scene& s, std::ostream* os) { *os << s.name; }

class ReportScene : public ::testing::TestWithParam<Scene> {};

TEST_P(ReportScene, BoundedAndApproachesSteadyState) {
    const Scene& sc = GetParam();
    const int n = 8;
    auto s = make_solver(sc.shape, n, {1, 1, 1}, Boundary::from_rules(n, sc.rules));
    s->fill(sc.t0);
    const double lo = std::min(sc.t0, sc.steady), hi = std::max(sc.t0, sc.steady);
    double worst_over = 0, last_distance = 1e300;
    const double dt = s->stable_dt() / 2;
    for (double t = 0; t < sc.t_end;) {
        const double step = t < 300 * dt ? dt : 50 * dt;  // every step early, where overshoot would be
        ASSERT_TRUE(s->advance(step).ok);
        t += step;
        const Stats st = s->stats();
        worst_over = std::max({worst_over, lo - st.min_T, st.max_T - hi});
        last_distance = std::max(std::fabs(st.min_T - sc.steady), std::fabs(st.max_T - sc.steady));
    }
    std::printf("%s: worst excursion %.3e, final distance to steady %.3e\n", sc.name, worst_over, last_distance);
    EXPECT_LE(worst_over, 1e-9);
    EXPECT_LE(last_distance, 0.02);
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    Figures, ReportScene,
    ::testing::Values(
        Scene{"fig2_sphere_dirichlet", {1, 1, 1, 2}, 1.0, {{PatchSelector::All, PatchBc::dirichlet(0)}}, 0.6, 0.0},
        Scene{"fig3_cube_m6_sides", {1, 1, 1, 6}, 0.0,
              {{PatchSelector::PlusX, PatchBc::dirichlet(1)}, {PatchSelector::MinusX, PatchBc::dirichlet(1)}}, 2.5, 1.0},
        Scene{"fig4_m4_corners", {2, 2, 1, 4}, 0.0, {{PatchSelector::Corners, PatchBc::dirichlet(1)}}, 12.0, 1.0}),
    [](const ::testing::TestParamInfo<Scene>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace ibd

namespace ibd {
namespace {

// The report's corner scene at grid 16: the linear scheme's cross terms undershoot on the
// skewed cube-edge cells; euler-fct keeps every value in [0, 1] and conserves heat exactly.
double worst_undershoot(const std::string& scheme, double* drift, double* mean) {
    const int n = 16;
    auto s = make_solver({2, 2, 1, 4}, n, {1, 1, 1},
                         Boundary::from_rules(n, {{PatchSelector::Corners, PatchBc::dirichlet(1)}}));
    s->fill(0.0);
    const double dt = 0.5 * s->stable_dt();
    double lo = 0;
    for (int step = 0; step < 400; ++step) {  // the undershoot peaks near step 300
        EXPECT_TRUE(s->advance(dt, scheme).ok);
        const Stats st = s->stats();
        lo = std::min(lo, st.min_T);
        EXPECT_LE(st.max_T, 1.0 + 1e-9);
    }
    *drift = s->energy_rel_drift();
    *mean = s->stats().mean_T;
    return lo;
}

TEST(MaximumPrinciple, FluxCorrectedEulerKeepsTheCornerSceneInRange) {
    double drift_linear = 0, drift_fct = 0, mean_linear = 0, mean_fct = 0;
    const double linear = worst_undershoot("euler", &drift_linear, &mean_linear);
    const double limited = worst_undershoot("euler-fct", &drift_fct, &mean_fct);
    std::printf("corner scene grid 16: min T euler %.3e, euler-fct %.3e; mean %.6f vs %.6f\n", linear,
                limited, mean_linear, mean_fct);
    EXPECT_LT(linear, -1e-5);  // the case really exercises the limiter
    EXPECT_GE(limited, -1e-9);
    EXPECT_LE(std::fabs(drift_fct), 1e-12);
    EXPECT_NEAR(mean_fct, mean_linear, 1e-3);  // limiting is local
}

}  // namespace
}  // namespace ibd
