// Contact heat between two resolved bodies (MATH.md sections 3 and 4), without LIGGGHTS.
#include <gtest/gtest.h>

#include <cmath>

#include "ibd/contact.hpp"
#include "ibd/solver.hpp"

namespace ibd {
namespace {

TEST(Slab, ShapeFunctionHasTheCorrectedSeries) {
    // Steady state: linear profile; semi-infinite limit at small tau: erf(xi / (2 sqrt tau)).
    EXPECT_NEAR(contact::slab_shape(0.3, 50.0), 0.3, 1e-12);
    EXPECT_NEAR(contact::slab_shape(0.05, 1e-2), std::erf(0.05 / (2 * 0.1)), 1e-6);
    EXPECT_NEAR(contact::slab_shape(0.01, 2.1e-3), std::erf(0.01 / (2 * std::sqrt(2.1e-3))), 1e-9);
    // Where the evaluation switches to the erf form, the series (used at tau = 2e-3) agrees.
    EXPECT_NEAR(contact::slab_shape(0.02, 2e-3), std::erf(0.02 / (2 * std::sqrt(2e-3))), 1e-12);
    // The report's eq. (4) slip (x inside the exponent, no 1/n) would give values above 1 here.
    for (double xi : {0.1, 0.5, 0.9})
        for (double tau : {0.003, 0.02, 0.1}) {
            EXPECT_GE(contact::slab_shape(xi, tau), 0.0);
            EXPECT_LE(contact::slab_shape(xi, tau), 1.0 + 1e-12);
        }
}

TEST(Slab, ConductanceApproachesTheSemiInfiniteSurfaceFlux) {
    // k / sqrt(pi alpha t) is the exact surface flux per kelvin of a suddenly heated half-space;
    // the report's finite-difference sample at dx = 0.5 sqrt(alpha t) is within 2 % of it.
    const double g = contact::slab_conductance(2.0, 1e-6, 1e-3, 1.0);
    EXPECT_NEAR(g / (2.0 / std::sqrt(M_PI * 1e-6 * 1e-3)), 1.0, 0.025);
    // Long times: conduction across the slab, k / width.
    EXPECT_NEAR(contact::slab_conductance(2.0, 1.0, 1e3, 0.1), 2.0 / 0.1, 1e-9);
}

TEST(ContactModels, TableHasNoneLiggghtsAndSlab) {
    EXPECT_NE(make_contact_model("slab_pointsource"), nullptr);
    EXPECT_NE(make_contact_model("liggghts"), nullptr);
    EXPECT_NE(make_contact_model("none"), nullptr);
    EXPECT_EQ(make_contact_model("bogus"), nullptr);
    const ContactHeat h = make_contact_model("liggghts")->evaluate({0.01, 1, 0}, {2, 1, 1, 0.1, 0}, {3, 1, 0, 0.1, 0});
    EXPECT_NEAR(h.q1, -4 * 2.0 * 3.0 / 5.0 * 0.1, 1e-12);  // 4 k1 k2/(k1+k2) sqrt(A) (T2 - T1)
    EXPECT_GT(h.t_contact, 0.0);
    EXPECT_LT(h.t_contact, 1.0);
}

// Two equal spheres touching at x = +R of body 1 and x = -R of body 2, contact radius a.
struct TwoSpheres {
    std::unique_ptr<ParticleSolver> b1, b2;
    ContactPatch p1, p2;
};

TwoSpheres make_pair(int n, double a) {
    TwoSpheres s;
    const Material mat{1, 1, 1};
    s.b1 = make_solver({1, 1, 1, 2}, n, mat, Boundary::adiabatic(n));
    s.b2 = make_solver({1, 1, 1, 2}, n, mat, Boundary::adiabatic(n));
    s.b1->fill(1.0);
    s.b2->fill(0.0);
    s.p1 = make_contact_patch(*s.b1, {1, 0, 0}, a);
    s.p2 = make_contact_patch(*s.b2, {-1, 0, 0}, a);
    return s;
}

// Runs the pair with one contact model, returns heat rate / (2 k a dT_mean) at the end.
double run_static_contact(int n, double a, double t_end, double* drift) {
    TwoSpheres s = make_pair(n, a);
    auto model = make_contact_model("slab_pointsource");
    const double dt = 5 * s.b1->stable_dt();
    const double e0 = s.b1->energy() + s.b2->energy();
    double q = 0, exchanged = 0;
    for (double t = 0; t < t_end; t += dt) {
        const ContactSide s1{1, 1, patch_temperature(*s.b1, s.p1), s.p1.equivalent_radius,
                             patch_heat_capacity(*s.b1, s.p1)};
        const ContactSide s2{1, 1, patch_temperature(*s.b2, s.p2), s.p2.equivalent_radius,
                             patch_heat_capacity(*s.b2, s.p2)};
        const ContactHeat h = model->evaluate({M_PI * a * a, t + 0.5 * dt, dt}, s1, s2);
        std::vector<PointSource> src1, src2;
        add_patch_sources(s.p1, h.q1, src1);
        add_patch_sources(s.p2, -h.q1, src2);
        s.b1->set_sources(src1);
        s.b2->set_sources(src2);
        EXPECT_TRUE(s.b1->advance(dt).ok);
        EXPECT_TRUE(s.b2->advance(dt).ok);
        q = h.q1;
        exchanged += h.q1 * dt;
    }
    const double e1 = s.b1->energy() + s.b2->energy();
    *drift = std::fabs(e1 - e0) / e0;
    const double dT = s.b1->stats().mean_T - s.b2->stats().mean_T;
    EXPECT_LT(exchanged, 0.0);  // heat left the hot body 1 (q1 < 0)
    return -q / (2.0 * 1.0 * a * dT);
}

TEST(StaticContact, BatchelorOBrienWithin25Percent) {
    // Measured (grid 8 / 12 / 16): a/R 0.05: 1.03 / 1.02 / 1.02; 0.1: 1.06 / 0.98 / 0.95;
    // 0.2: 1.02 / 0.94 / 0.89.
    for (int n : {8, 12})
        for (double a : {0.05, 0.1, 0.2}) {
            double drift = 1;
            const double ratio = run_static_contact(n, a, 0.3, &drift);
            std::printf("grid %d a/R = %.2f: Q / (2 k a dT) = %.3f, pair energy drift %.2e\n", n, a, ratio, drift);
            EXPECT_NEAR(ratio, 1.0, 0.25) << "grid " << n << " a/R = " << a;
            EXPECT_LE(drift, 1e-12);
        }
}

}  // namespace
}  // namespace ibd
