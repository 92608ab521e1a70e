// What a particle may leave out (StepEconomy): quiescent skips with a tolerance and the
// lumped-capacitance mode. Asserts the physics each promises, not timings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ibd/lumped.hpp"
#include "ibd/solver.hpp"
#include "ibd_test.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A field T0 + amp * x / L: spread 2 amp (less by the cell-centre offset).
void tilt(ParticleSolver& s, double t0, double amp) {
    const double L = s.scale();
    s.set_field([&](const Vec3& x) { return t0 + amp * x[0] / L; });
}

using test::max_diff;

TEST(Economy, SkipToleranceFreezesOnlySmallSpreadsAndStaysWithinIt) {
    const double tol = 1e-2;
    auto frozen = make_solver({1, 1, 1, 4}, 8, {1, 1, 1}, Boundary::adiabatic(8));
    auto stepped = make_solver({1, 1, 1, 4}, 8, {1, 1, 1}, Boundary::adiabatic(8));
    frozen->set_economy({true, tol, 0});
    stepped->set_economy({false, 0, 0});
    tilt(*frozen, 300, 0.4 * tol);
    tilt(*stepped, 300, 0.4 * tol);
    for (int k = 0; k < 20; ++k) {
        EXPECT_TRUE(frozen->advance(0.05).skipped);
        EXPECT_FALSE(stepped->advance(0.05).skipped);
    }
    // The stepped field relaxed; the frozen one kept its heat and stays within tol of it.
    EXPECT_GT(max_diff(*frozen, *stepped), 1e-4);
    EXPECT_LE(max_diff(*frozen, *stepped), tol);
    EXPECT_NEAR(frozen->energy(), stepped->energy(), 1e-12 * frozen->energy());
    // A spread above the tolerance is stepped until it falls below it, then frozen.
    auto wide = make_solver({1, 1, 1, 4}, 8, {1, 1, 1}, Boundary::adiabatic(8));
    wide->set_economy({true, tol, 0});
    tilt(*wide, 300, 5 * tol);
    EXPECT_FALSE(wide->advance(0.01).skipped);
    int steps = 0;
    while (!wide->advance(0.01).skipped && steps < 1000) ++steps;
    EXPECT_LT(steps, 1000);
    const Stats st = wide->stats();
    EXPECT_LE(st.max_T - st.min_T, tol);
}

TEST(Economy, SkipResumesWhenABoundaryOrSourceDrivesHeat) {
    const double tol = 1e-3;
    auto s = make_solver({2, 1, 1, 2}, 8, {1, 1, 1},
                         Boundary::from_rules(8, {{PatchSelector::All, PatchBc::robin(10, 300.0005)}}));
    s->set_economy({true, tol, 0});
    s->fill(300.0);
    EXPECT_TRUE(s->advance(0.1).skipped);  // the fluid is within tol of the field
    s->set_boundary(Boundary::from_rules(8, {{PatchSelector::All, PatchBc::robin(10, 301.0)}}));
    EXPECT_FALSE(s->advance(0.1).skipped);
    s->set_boundary(Boundary::from_rules(8, {{PatchSelector::All, PatchBc::neumann(0)}}));
    s->fill(300.0);
    EXPECT_TRUE(s->advance(0.1).skipped);
    s->set_sources({{3, 1e-3}});  // a contact reaches it
    EXPECT_FALSE(s->advance(0.1).skipped);
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    // Nonzero flux on an adiabatic-looking patch is heat in: never skipped.
    s->set_sources({});
    s->set_boundary(Boundary::from_rules(8, {{PatchSelector::PlusZ, PatchBc::neumann(1e-9)}}));
    s->fill(300.0);
    EXPECT_FALSE(s->advance(0.1).skipped);
}

TEST(Economy, DefaultSkipIsExactAndSkipOffStepsEverything) {
    auto a = make_solver({1, 1, 1, 6}, 8, {1, 1, 1}, Boundary::adiabatic(8));
    a->fill(300.0);
    EXPECT_TRUE(a->advance(1.0).skipped);  // default: tolerance 0, uniform and adiabatic
    tilt(*a, 300, 1e-9);
    EXPECT_FALSE(a->advance(1e-3).skipped);  // any spread is stepped
    a->set_economy({false, 0, 0});
    a->fill(300.0);
    const AdvanceResult r = a->advance(1e-3);
    EXPECT_FALSE(r.skipped);
    EXPECT_GT(r.sweeps, 0);
    EXPECT_EQ(a->stats().max_T, 300.0);  // and a uniform field stays uniform to the bit
    EXPECT_FALSE(StepEconomy({true, -1, 0}).validate().empty());
    EXPECT_FALSE(StepEconomy({true, 0, -0.1}).validate().empty());
}

// Sphere of radius R in a fluid: V/A = R/3, Bi = h R / (3 k) to the grid's area/volume error.
TEST(Economy, LumpedSphereFollowsTheExactExponentialAndClosesTheLedger) {
    const double R = 0.01, k = 2, rho = 2500, cp = 800, h = 20, tinf = 400, t0 = 300;
    const Boundary b = Boundary::from_rules(16, {{PatchSelector::All, PatchBc::robin(h, tinf)}});
    auto lumped = make_solver({R, R, R, 2}, 16, {k, rho, cp}, b);
    auto resolved = make_solver({R, R, R, 2}, 16, {k, rho, cp}, b);
    EXPECT_NEAR(lumped->biot(), h * R / (3 * k), 1e-2 * h * R / (3 * k));
    lumped->set_economy({true, 0, 0.1});
    lumped->fill(t0);
    resolved->fill(t0);
    const LumpedCoefficients c = lumped_coefficients(lumped->metric(), b, R);
    const double capacity = rho * cp * c.volume;
    const double tau = capacity / c.conductance;
    const double t_end = 0.5 * tau;
    for (int step = 0; step < 10; ++step) {
        EXPECT_TRUE(lumped->advance(t_end / 10).lumped);
        resolved->advance(t_end / 10, "trbdf2");
    }
    const double exact = tinf + (t0 - tinf) * std::exp(-t_end / tau);
    EXPECT_NEAR(lumped->stats().mean_T, exact, 1e-9 * exact);
    EXPECT_EQ(lumped->stats().min_T, lumped->stats().max_T);
    EXPECT_LE(std::fabs(lumped->energy_rel_drift()), 1e-12);
    // The resolved mean lags by O(Bi) of the change: Bi = 0.033 here.
    const double change = exact - t0;
    EXPECT_LE(std::fabs(resolved->stats().mean_T - exact), 0.05 * change);
    // The exact area and volume of a sphere: the grid's are within 1 %.
    EXPECT_NEAR(c.area, 4 * kPi * R * R, 1e-2 * 4 * kPi * R * R);
    EXPECT_NEAR(c.volume, 4.0 / 3 * kPi * R * R * R, 1e-2 * 4.0 / 3 * kPi * R * R * R);
}

// A lumped step defers writing its uniform temperature into the cells until something reads
// them: every reader (value, pack, statistics, a resolved step after the lumped ones) sees the
// same numbers as a particle whose cells are read after every step.
TEST(Economy, DeferredLumpedFieldReadsAsIfWritten) {
    const double R = 0.01, k = 2, rho = 2500, cp = 800;
    const Boundary b = Boundary::from_rules(12, {{PatchSelector::All, PatchBc::robin(20, 400)}});
    auto deferred = make_solver({R, R, R, 2}, 12, {k, rho, cp}, b);
    auto read = make_solver({R, R, R, 2}, 12, {k, rho, cp}, b);
    for (auto* s : {deferred.get(), read.get()}) {
        s->set_economy({true, 0, 0.1});
        s->fill(300);
    }
    for (int step = 0; step < 5; ++step) {
        ASSERT_TRUE(deferred->advance(2.0).lumped);
        ASSERT_TRUE(read->advance(2.0).lumped);
        read->value(0);  // writes the cells now
        EXPECT_EQ(deferred->stats().mean_T, read->stats().mean_T);
        EXPECT_EQ(deferred->energy(), read->energy());
    }
    std::vector<double> a(deferred->state_size()), c(read->state_size());
    deferred->pack(a.data());
    read->pack(c.data());
    EXPECT_EQ(a, c);
    const double t = read->value(0);
    EXPECT_GT(t, 300.0);
    for (std::size_t cell = 0; cell < deferred->cells(); ++cell) ASSERT_EQ(deferred->value(cell), t);
    // Resolved from here on: the same field after an euler step.
    deferred->advance(2.0);  // lumped once more, deferred again
    read->advance(2.0);
    for (auto* s : {deferred.get(), read.get()}) s->set_economy({true, 0, 0});
    deferred->advance(0.01, "euler");
    read->advance(0.01, "euler");
    for (std::size_t cell = 0; cell < deferred->cells(); ++cell) ASSERT_EQ(deferred->value(cell), read->value(cell));
    EXPECT_LE(std::fabs(deferred->energy_rel_drift()), 1e-12);
}

TEST(Economy, LumpedModeIsOnlyBelowTheThresholdAndNeverWithHeldTemperatures) {
    const double R = 0.01, k = 2;
    auto s = make_solver({R, R, R, 2}, 8, {k, 2500, 800},
                         Boundary::from_rules(8, {{PatchSelector::All, PatchBc::robin(1000, 400)}}));
    s->set_economy({true, 0, 0.1});
    s->fill(300);
    EXPECT_GT(s->biot(), 0.1);  // h R / 3k = 1.7
    EXPECT_FALSE(s->advance(1e-3).lumped);
    s->set_boundary(Boundary::from_rules(8, {{PatchSelector::PlusX, PatchBc::dirichlet(400)}}));
    EXPECT_TRUE(std::isinf(s->biot()));
    EXPECT_FALSE(s->advance(1e-3).lumped);
    // Adiabatic with a source: Bi = 0, lumped; the source heat is booked exactly.
    s->set_boundary(Boundary::adiabatic(8));
    s->set_sources({{7, 2.0}});
    const double e0 = s->energy();
    EXPECT_TRUE(s->advance(10.0).lumped);
    EXPECT_NEAR(s->energy() - e0, 20.0, 1e-9 * e0);
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
}

}  // namespace
}  // namespace ibd
