// The discrete operator: conservation, assembly, stability bound, boundary patches.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <new>
#include <random>

#include "ibd/integrator.hpp"
#include "ibd/kernel.hpp"
#include "ibd/operator.hpp"
#include "ibd/solver.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

double wavy(const Vec3& x) { return 1.0 + std::sin(3 * x[0]) + 0.5 * x[1] * x[1] - 0.3 * x[2]; }

struct ShapeCase {
    Shape shape;
    const char* name;
};
const ShapeCase kConservationShapes[] = {
    {{1, 1, 1, 2}, "sphere"},     {{1, 1, 1, 4}, "m4"},          {{1, 1, 1, 6}, "m6"},
    {{1, 1, 1, 20}, "m20"},       {{4, 1, 1, 2}, "4:1:1 m2"},    {{4, 1, 1, 6}, "4:1:1 m6"},
    {{2, 2, 1, 20}, "2:2:1 m20"}, {{1, 4, 1, 4}, "1:4:1 m4"},
};

TEST(Conservation, AdiabaticThousandStepsDriftBelow1e12) {
    for (const ShapeCase& c : kConservationShapes) {
        auto s = make_solver(c.shape, 8, {2.0, 1000, 500}, Boundary::adiabatic(8));
        s->set_field(wavy);
        const double e0 = s->energy();
        const double spread0 = s->stats().max_T - s->stats().min_T;
        long steps = 0;
        for (int i = 0; i < 1000; ++i) {
            const AdvanceResult r = s->advance(0.5 * s->stable_dt());
            ASSERT_TRUE(r.ok) << r.message;
            steps += r.substeps;
        }
        EXPECT_EQ(steps, 1000);
        EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12) << c.name;
        EXPECT_LE(std::fabs(s->energy() - e0) / e0, 1e-12) << c.name;
        // The field really evolved (the test would pass trivially otherwise).
        EXPECT_LT(s->stats().max_T - s->stats().min_T, 0.9 * spread0) << c.name;
    }
}

TEST(Conservation, LedgerClosesWithDirichletRobinNeumannAndSources) {
    const int n = 8;
    const Boundary b = Boundary::from_rules(
        n, {{PatchSelector::PlusX, PatchBc::dirichlet(2.0)},
            {PatchSelector::MinusY, PatchBc::robin(5.0, -1.0)},
            {PatchSelector::PlusZ, PatchBc::neumann(3.0)}});
    auto s = make_solver({2, 1, 1, 4}, n, {1.5, 2, 3}, b);
    s->set_field(wavy);
    s->set_sources({{10, 0.7}, {300, -0.2}});
    const double e0 = s->energy();
    const AdvanceResult r = s->advance(0.2);
    ASSERT_TRUE(r.ok);
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    EXPECT_NEAR(s->ledger().source_J, 0.5 * 0.2, 1e-14);
    EXPECT_GT(std::fabs(s->energy() - e0), 1e-3 * std::fabs(e0));  // heat really moved
}

TEST(Conservation, NeumannFluxEntersThroughTheMappedArea) {
    const int n = 8;
    const Shape shape{1, 1, 1, 2};
    auto s = make_solver(shape, n, {1, 1, 1}, Boundary::from_rules(n, {{PatchSelector::All, PatchBc::neumann(2.5)}}));
    s->fill(0.0);
    s->advance(0.05);
    const double area = s->metric().total_boundary_area();  // unit shape, scale 1
    EXPECT_NEAR(s->ledger().boundary_J, 2.5 * area * 0.05, 1e-12);
    EXPECT_NEAR(s->energy(), 2.5 * area * 0.05, 1e-12);
    EXPECT_NEAR(area, 4 * M_PI, 0.03 * 4 * M_PI);
}

TEST(Operator, UniformFieldWithMatchingDirichletIsSteady) {
    for (const Shape& shape : {Shape{1, 1, 1, 2}, Shape{2, 2, 1, 4}, Shape{1, 1, 1, 20}}) {
        auto s = make_solver(shape, 8, {1, 1, 1},
                             Boundary::from_rules(8, {{PatchSelector::All, PatchBc::dirichlet(3.25)}}));
        s->fill(3.25);
        s->advance(0.1);
        EXPECT_EQ(s->stats().min_T, 3.25);
        EXPECT_EQ(s->stats().max_T, 3.25);
    }
}

TEST(Operator, AssembledMatrixReproducesTheKernel) {
    const int n = 7;
    const Boundary b = Boundary::from_rules(
        n, {{PatchSelector::All, PatchBc::robin(3.0, 1.0)},
            {PatchSelector::Corners, PatchBc::dirichlet(2.0)},
            {PatchSelector::MinusZ, PatchBc::neumann(-4.0)}});
    const Metric metric(normalise({3, 2, 1, 3.5}).unit, n);
    const std::vector<double> patch = b.packed<double>();
    const OperatorView<double> op = make_view<double>(metric, *b.map, patch.data(), 2.0, 3.0);
    const SparseOperator a = assemble(op);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> t(metric.cells()), direct(t.size()), grad(3 * t.size()), ax(t.size());
    for (double& v : t) v = u(rng);
    apply_residual(op, t.data(), grad.data(), direct.data());
    a.multiply(t.data(), ax.data());
    double scale = 0;
    for (double v : direct) scale = std::max(scale, std::fabs(v));
    for (std::size_t c = 0; c < t.size(); ++c) EXPECT_NEAR(ax[c] + a.affine[c], direct[c], 1e-12 * scale);
    // 19-point stencil at most.
    for (int r = 0; r < a.rows; ++r) EXPECT_LE(a.row_ptr[r + 1] - a.row_ptr[r], 19);
}

TEST(Operator, GershgorinBoundsTheSpectralRadius) {
    // Power iteration on M^-1 A: the largest |eigenvalue| must not exceed the bound the
    // stepping uses (else forward Euler could go unstable silently).
    for (const Shape& shape : {Shape{1, 1, 1, 2}, Shape{4, 1, 1, 6}}) {
        const int n = 8;
        const Boundary b = Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(0)}});
        const Metric metric(normalise(shape).unit, n);
        const std::vector<double> patch = b.packed<double>();
        const SparseOperator a = assemble(make_view<double>(metric, *b.map, patch.data(), 1, 1));
        const RateBounds bound = rate_bounds_unit(metric, b, 1.0);
        std::vector<double> x(metric.cells(), 1.0), y(x.size());
        for (std::size_t c = 0; c < x.size(); ++c) x[c] = std::sin(1.0 + c);
        double lambda = 0;
        for (int it = 0; it < 3000; ++it) {
            a.multiply(x.data(), y.data());
            double norm = 0;
            for (std::size_t c = 0; c < y.size(); ++c) {
                y[c] *= metric.inv_volume<double>()[c];
                norm += y[c] * y[c];
            }
            norm = std::sqrt(norm);
            double xn = 0;
            for (double v : x) xn += v * v;
            lambda = norm / std::sqrt(xn);
            for (std::size_t c = 0; c < y.size(); ++c) x[c] = y[c] / norm;
        }
        EXPECT_LE(lambda, bound.gershgorin * (1 + 1e-9));
        EXPECT_GT(lambda, 0.2 * bound.gershgorin);  // and the bound is not absurdly loose
    }
}

TEST(Operator, RequestedStepsAboveTheBoundAreSubCycled) {
    auto s = make_solver({1, 1, 1, 2}, 8, {1, 1, 1},
                         Boundary::from_rules(8, {{PatchSelector::All, PatchBc::dirichlet(0)}}));
    s->fill(1.0);
    const AdvanceResult r = s->advance(1000 * s->stable_dt());
    ASSERT_TRUE(r.ok);
    EXPECT_GE(r.substeps, 1000);
    EXPECT_LE(r.dt_sub, s->stable_dt());
    EXPECT_GE(s->stats().min_T, 0.0);
    EXPECT_LE(s->stats().max_T, 1.0);
}

TEST(Operator, FloatAgreesWithDouble) {
    const int n = 8;
    const Boundary b = Boundary::from_rules(n, {{PatchSelector::All, PatchBc::robin(2.0, 0.0)}});
    auto d = make_solver({2, 1, 1, 4}, n, {1, 1, 1}, b, Precision::Double);
    auto f = make_solver({2, 1, 1, 4}, n, {1, 1, 1}, b, Precision::Float);
    d->set_field(wavy);
    f->set_field(wavy);
    d->advance(0.05);
    f->advance(0.05);
    for (std::size_t c = 0; c < d->cells(); ++c) EXPECT_NEAR(f->value(c), d->value(c), 1e-5 * 3);
    EXPECT_LE(std::fabs(f->energy_rel_drift()), 1e-5);
}

TEST(Operator, StableStepScalesWithSizeAndDiffusivity) {
    const Boundary b = Boundary::from_rules(8, {{PatchSelector::All, PatchBc::dirichlet(0)}});
    auto s1 = make_solver({1, 1, 1, 4}, 8, {1, 1, 1}, b);
    auto s2 = make_solver({1e-3, 1e-3, 1e-3, 4}, 8, {2, 3000, 700}, b);
    EXPECT_EQ(s1->metric_ptr().get(), s2->metric_ptr().get());
    EXPECT_NEAR(s2->stable_dt() / s1->stable_dt(), 1e-6 * 3000 * 700 / 2, 1e-9 * 1e-6 * 3000 * 700);
}

// Caches of derived tables key on serial numbers (ibd/object_id.hpp), not addresses: a metric
// built where a freed one lived must not get the freed one's rate bounds or implicit system.
TEST(Caches, NoStaleEntryForAMetricAtAReusedAddress) {
    const int n = 8;
    const Boundary b = Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(0)}});
    const Shape sphere = normalise({1, 1, 1, 2}).unit, rod = normalise({4, 1, 1, 6}).unit;
    alignas(Metric) unsigned char storage[sizeof(Metric)];
    auto* first = new (storage) Metric(sphere, n);
    const std::uint64_t first_id = first->id();
    const double sphere_bound = rate_bounds_unit(*first, b, 1.0).gershgorin;
    auto mean_after_implicit_step = [&](const Metric& m) {
        auto s = ParticleSolver::create(Precision::Double, std::shared_ptr<const Metric>(&m, [](const Metric*) {}),
                                        1.0, {1, 1, 1}, b);
        s->fill(1.0);
        EXPECT_TRUE(s->advance(0.05, "implicit-be").ok);
        return s->stats().mean_T;
    };
    const double sphere_mean = mean_after_implicit_step(*first);
    first->~Metric();
    auto* second = new (storage) Metric(rod, n);  // the same address as the freed sphere metric
    ASSERT_EQ(static_cast<void*>(second), static_cast<void*>(storage));
    EXPECT_NE(second->id(), first_id);
    const Metric fresh(rod, n);
    EXPECT_EQ(rate_bounds_unit(*second, b, 1.0).gershgorin, rate_bounds_unit(fresh, b, 1.0).gershgorin);
    EXPECT_NE(rate_bounds_unit(*second, b, 1.0).gershgorin, sphere_bound);
    EXPECT_EQ(mean_after_implicit_step(*second), mean_after_implicit_step(fresh));
    EXPECT_NE(mean_after_implicit_step(*second), sphere_mean);
    second->~Metric();
}

TEST(Boundary, PatchRulesOverrideInOrderAndRestFillsTheGaps) {
    const int n = 8;
    const PatchMap map(n, {PatchSelector::PlusX, PatchSelector::Corners, PatchSelector::Rest});
    const PatchMap all_then_x(n, {PatchSelector::All, PatchSelector::PlusX, PatchSelector::Rest});
    int corner_faces = 0, plus_x = 0, rest = 0;
    for (int d = 0; d < 3; ++d)
        for (int side = 0; side < 2; ++side)
            for (int pe = 0; pe < n; ++pe)
                for (int pf = 0; pf < n; ++pf) {
                    const int bf = bface_index(n, d, side, pe, pf);
                    const int id = map.ids()[bf];
                    const bool corner = (pe < 1 || pe >= n - 1) && (pf < 1 || pf >= n - 1);
                    const bool is_plus_x = d == 0 && side == 1;
                    if (corner) EXPECT_EQ(id, 2);  // corners overrides +x
                    else if (is_plus_x) EXPECT_EQ(id, 1);
                    else EXPECT_EQ(id, 3);
                    corner_faces += id == 2;
                    plus_x += id == 1;
                    rest += id == 3;
                    // After 'all', 'rest' has nothing left; +x overrides 'all'.
                    EXPECT_EQ(all_then_x.ids()[bf], is_plus_x ? 2 : 1);
                }
    // corner width 0.25: face centres with |xi| >= 0.75 are the outermost cell (n = 8).
    EXPECT_EQ(corner_faces, 6 * 4);
    EXPECT_EQ(plus_x, n * n - 4);
    EXPECT_EQ(rest, 6 * n * n - 24 - (n * n - 4));
}

TEST(Boundary, ParseErrorsNameTheBadPart) {
    PatchSelector p;
    PatchBc bc;
    std::string why;
    EXPECT_FALSE(parse_bc("top:dirichlet:1", p, bc, why));
    EXPECT_NE(why.find("top"), std::string::npos);
    EXPECT_FALSE(parse_bc("all:hot:1", p, bc, why));
    EXPECT_NE(why.find("hot"), std::string::npos);
    EXPECT_FALSE(parse_bc("all:robin:1", p, bc, why));
    EXPECT_NE(why.find("robin"), std::string::npos);
    EXPECT_FALSE(parse_bc("all:dirichlet:abc", p, bc, why));
    EXPECT_FALSE(parse_bc("all:robin:-1:0", p, bc, why));
    ASSERT_TRUE(parse_bc("corners:robin:10:300", p, bc, why));
    EXPECT_EQ(p, PatchSelector::Corners);
    EXPECT_EQ(bc, PatchBc::robin(10, 300));
}

}  // namespace
}  // namespace ibd

namespace ibd {
namespace {

TEST(Quiescence, UniformAdiabaticParticlesAreNotSteppedAndResumeWhenHeated) {
    auto s = make_solver({2, 1, 1, 4}, 8, {1, 1, 1}, Boundary::adiabatic(8));
    s->fill(300.0);
    AdvanceResult r = s->advance(1.0);
    EXPECT_EQ(r.sweeps, 0);  // nothing to do: every flux is exactly zero
    EXPECT_EQ(s->stats().max_T, 300.0);
    s->set_sources({{5, 2.0}});  // a contact reaches it
    r = s->advance(0.01);
    EXPECT_GT(r.sweeps, 0);
    EXPECT_GT(s->stats().max_T, 300.0);
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    // Matching Dirichlet data is as still as adiabatic; different data is not.
    auto d = make_solver({1, 1, 1, 2}, 8, {1, 1, 1},
                         Boundary::from_rules(8, {{PatchSelector::All, PatchBc::dirichlet(300.0)}}));
    d->fill(300.0);
    EXPECT_EQ(d->advance(1.0).sweeps, 0);
    d->set_boundary(Boundary::from_rules(8, {{PatchSelector::PlusX, PatchBc::dirichlet(310.0)}}));
    EXPECT_GT(d->advance(1e-3).sweeps, 0);
}

}  // namespace
}  // namespace ibd
