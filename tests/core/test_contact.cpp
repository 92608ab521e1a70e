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

namespace ibd {
namespace {

// Head-on impact of two equal spheres (MATH.md section 4, Sun & Chen 1988): heat exchanged
// during one Hertz collision against Q = 0.87 dT pi a_max^2 t_c^(1/2) / (2 (rho c k)^(-1/2)).
double impact_heat(double velocity, double* sun_chen) {
    const double radius = 1e-3, rho = 2500, cp = 800, k = 2.0, youngs = 5e7, poisson = 0.3;
    const double alpha = k / (rho * cp);
    // Hertz: R* = R/2, E* = E / (2 (1 - nu^2)), m* = m/2.
    const double r_eff = radius / 2, e_eff = youngs / (2 * (1 - poisson * poisson));
    const double m_eff = rho * 4.0 / 3.0 * M_PI * std::pow(radius, 3) / 2;
    const double delta_max = std::pow(15 * m_eff * velocity * velocity / (16 * e_eff * std::sqrt(r_eff)), 0.4);
    const double t_c = 2.94 * delta_max / velocity;
    const double a_max = std::sqrt(r_eff * delta_max);
    *sun_chen = 0.87 * 1.0 * M_PI * a_max * a_max * std::sqrt(t_c) / (2.0 / std::sqrt(rho * cp * k));

    const int n = 8;
    const Material mat{k, rho, cp};
    auto b1 = make_solver({radius, radius, radius, 2}, n, mat, Boundary::adiabatic(n));
    auto b2 = make_solver({radius, radius, radius, 2}, n, mat, Boundary::adiabatic(n));
    b1->fill(1.0);
    b2->fill(0.0);
    const ContactPatch p1 = make_contact_patch(*b1, {radius, 0, 0}, a_max);
    const ContactPatch p2 = make_contact_patch(*b2, {-radius, 0, 0}, a_max);
    auto model = make_contact_model("slab_pointsource");
    const int steps = 400;
    const double dt = t_c / steps;
    double exchanged = 0;
    ContactHistory history;
    for (int s = 0; s < steps; ++s) {
        const double t_mid = (s + 0.5) * dt;
        // Hertz overlap history, close to a half sine: delta = delta_max sin(pi t / t_c).
        history.update(s * dt, M_PI * r_eff * delta_max * std::sin(M_PI * t_mid / t_c));
        const double area = history.area();
        const ContactSide s1{k, alpha, patch_temperature(*b1, p1), p1.equivalent_radius, patch_heat_capacity(*b1, p1)};
        const ContactSide s2{k, alpha, patch_temperature(*b2, p2), p2.equivalent_radius, patch_heat_capacity(*b2, p2)};
        const ContactHeat h = model->evaluate({area, history.effective_age(t_mid), dt}, s1, s2);
        std::vector<PointSource> src1, src2;
        add_patch_sources(p1, h.q1, src1);
        add_patch_sources(p2, -h.q1, src2);
        b1->set_sources(src1);
        b2->set_sources(src2);
        EXPECT_TRUE(b1->advance(dt).ok);
        EXPECT_TRUE(b2->advance(dt).ok);
        exchanged -= h.q1 * dt;
    }
    return exchanged;
}

TEST(ContactHistory, EffectiveAgeWeightsAnnuliByTheirOwnAge) {
    ContactHistory h;
    h.update(0.0, 1.0);
    EXPECT_NEAR(h.effective_age(4.0), 4.0, 1e-12);  // one annulus: its own age
    h.update(3.0, 2.0);                              // a second, younger one
    // 2 / sqrt(t_eff) = 1/sqrt(4) + 1/sqrt(1)
    EXPECT_NEAR(h.effective_age(4.0), std::pow(2.0 / 1.5, 2), 1e-12);
    h.update(3.5, 1.0);  // shrink: the young annulus leaves first
    EXPECT_NEAR(h.effective_age(4.0), 4.0, 1e-12);
    for (int i = 0; i < 40; ++i) h.update(4.0 + i, 1.0 + 0.1 * (i + 1));  // bounded memory
    EXPECT_NEAR(h.area(), 5.0, 1e-12);
    double packed[ContactHistory::kPackedSize];
    h.pack(packed);
    ContactHistory copy;
    copy.unpack(packed);
    EXPECT_EQ(copy.effective_age(50.0), h.effective_age(50.0));
}

TEST(ImpactContact, SunChenWithin30Percent) {
    for (double v : {0.5, 2.0}) {
        double expected = 0;
        const double q = impact_heat(v, &expected);
        std::printf("impact %.1f m/s: exchanged %.4e J, Sun & Chen %.4e J, ratio %.3f\n", v, q, expected, q / expected);
        EXPECT_NEAR(q / expected, 1.0, 0.3);
    }
}

}  // namespace
}  // namespace ibd

namespace ibd {
namespace {

// The bounded history (ContactHistory::kSlots annuli) against the unbounded sum over every
// increment, sum dA_i / sqrt(t - t_i), through a Hertz impact (half-sine area, 400 steps) and a
// contact that grows, holds and shrinks over 10^4 steps: the error of the flux weight.
double history_error(int steps, double (*area)(double)) {
    ContactHistory bounded;
    std::vector<std::pair<double, double>> all;  // (start, dA) with youngest-first removal
    double worst = 0;
    for (int s = 0; s < steps; ++s) {
        const double t0 = double(s) / steps, now = (s + 0.5) / steps, a = area(now);
        bounded.update(t0, a);
        double have = 0;
        for (const auto& e : all) have += e.second;
        if (a > have) all.push_back({t0, a - have});
        for (double shrink = have - a; shrink > 0 && !all.empty();) {
            const double take = std::min(shrink, all.back().second);
            all.back().second -= take;
            shrink -= take;
            if (all.back().second <= 0) all.pop_back();
        }
        double exact = 0;
        for (const auto& e : all) exact += e.second / std::sqrt(now - e.first);
        if (exact <= 0) continue;
        const double approx = bounded.area() / std::sqrt(bounded.effective_age(now));
        worst = std::max(worst, std::fabs(approx - exact) / exact);
    }
    return worst;
}

TEST(ContactHistory, BoundedMemoryErrorIsSmall) {
    const double impact = history_error(400, [](double t) { return std::sin(M_PI * t); });
    const double plateau = history_error(10000, [](double t) {
        return t < 0.2 ? t / 0.2 : (t < 0.8 ? 1.0 : std::max(0.0, (1.0 - t) / 0.2));
    });
    std::printf("ContactHistory (%d annuli) flux-weight error vs the full history: impact %.2e, "
                "grow-hold-shrink %.2e\n", ContactHistory::kSlots, impact, plateau);
    EXPECT_LE(impact, 0.05);  // measured 4.5e-2 with 16 annuli (7.6e-2 with 8)
    EXPECT_LE(plateau, 0.05);  // measured 2.7e-2
}

}  // namespace
}  // namespace ibd
