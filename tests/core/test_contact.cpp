// Contact heat between two resolved bodies (docs/method.md sections 3 and 4), without LIGGGHTS.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ibd/contact.hpp"
#include "ibd/solver.hpp"
#include "test_metrics.hpp"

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

// One side of a contact as the fix describes it (the slot of fix_ibd_superquadric.cpp).
ContactSide side_of(const ParticleSolver& b, const ContactPatch& p, double k, double alpha) {
    return {k, alpha, patch_temperature(b, p), p.equivalent_radius, patch_heat_capacity(b, p), p.inverse_area,
            p.cell_depth};
}

// Two equal unit spheres (k = rho c = 1) at 1 and 0 touching over a disc of radius a around
// x = +1 of body 1 and x = -1 of body 2 (the contact point a^2 inside, as in the deck), run to
// t_end with the model's patches and trbdf2 steps of 2e-3: Q / (2 k a dT), dT the difference of
// the mean temperatures, as tests/contacts/run_contacts.py measures it.
double run_static_contact(int n, double a, double t_end, double* drift) {
    const Material mat{1, 1, 1};
    auto b1 = make_solver({1, 1, 1, 2}, n, mat, Boundary::adiabatic(n));
    auto b2 = make_solver({1, 1, 1, 2}, n, mat, Boundary::adiabatic(n));
    b1->fill(1.0);
    b2->fill(0.0);
    auto model = make_contact_model("slab_pointsource");
    const ContactPatch p1 = make_contact_patch(*b1, {1 - a * a, 0, 0}, a, model->patch_rule());
    const ContactPatch p2 = make_contact_patch(*b2, {-(1 - a * a), 0, 0}, a, model->patch_rule());
    const double dt = 2e-3;
    const double e0 = b1->energy() + b2->energy();
    double q = 0, exchanged = 0;
    const int steps = static_cast<int>(std::lround(t_end / dt));
    for (int s = 0; s < steps; ++s) {
        const ContactHeat h =
            model->evaluate({M_PI * a * a, (s + 0.5) * dt, dt}, side_of(*b1, p1, 1, 1), side_of(*b2, p2, 1, 1));
        std::vector<PointSource> src1, src2;
        add_patch_sources(p1, h.q1, src1);
        add_patch_sources(p2, -h.q1, src2);
        b1->set_sources(src1);
        b2->set_sources(src2);
        EXPECT_TRUE(b1->advance(dt, "trbdf2").ok);
        EXPECT_TRUE(b2->advance(dt, "trbdf2").ok);
        q = h.q1;
        exchanged += h.q1 * dt;
    }
    const double e1 = b1->energy() + b2->energy();
    *drift = std::fabs(e1 - e0) / e0;
    const double dT = b1->stats().mean_T - b2->stats().mean_T;
    EXPECT_LT(exchanged, 0.0);  // heat left the hot body 1 (q1 < 0)
    return -q / (2.0 * 1.0 * a * dT);
}

TEST(StaticContact, ConvergesToTheAxisymmetricReference) {
    // post/contact_reference.py --aR 0.1 --tau 0.3 (levels 8 16 32, order 1.97): 0.97883.
    // Measured (grid 8 / 16 / 24): 1.060 / 1.006 / 0.969 (the former model: 1.058 / 0.954 / 0.893).
    const double reference = 0.97883;
    std::vector<double> ratio;
    for (int n : {8, 16, 24}) {
        double drift = 1;
        ratio.push_back(run_static_contact(n, 0.1, 0.3, &drift));
        std::printf("grid %d a/R = 0.1: Q / (2 k a dT) = %.4f (reference %.4f), pair energy drift %.2e\n", n,
                    ratio.back(), reference, drift);
        EXPECT_LE(drift, 1e-12);
    }
    EXPECT_NEAR(ratio[0] / reference, 1.0, 0.10) << "grid 8";
    EXPECT_NEAR(ratio[1] / reference, 1.0, 0.05) << "grid 16";
    EXPECT_NEAR(ratio[2] / reference, 1.0, 0.05) << "grid 24";
}

}  // namespace
}  // namespace ibd

namespace ibd {
namespace {

// Head-on impact of two equal spheres (docs/method.md section 4.7, Sun & Chen 1988): heat exchanged
// during one Hertz collision against Q = 0.87 dT pi a_max^2 t_c^(1/2) / (2 (rho c k)^(-1/2)).
double impact_heat(int n, double velocity, double* sun_chen) {
    const double radius = 1e-3, rho = 2500, cp = 800, k = 2.0, youngs = 5e7, poisson = 0.3;
    const double alpha = k / (rho * cp);
    // Hertz: R* = R/2, E* = E / (2 (1 - nu^2)), m* = m/2.
    const double r_eff = radius / 2, e_eff = youngs / (2 * (1 - poisson * poisson));
    const double m_eff = rho * 4.0 / 3.0 * M_PI * std::pow(radius, 3) / 2;
    const double delta_max = std::pow(15 * m_eff * velocity * velocity / (16 * e_eff * std::sqrt(r_eff)), 0.4);
    const double t_c = 2.94 * delta_max / velocity;
    const double a_max = std::sqrt(r_eff * delta_max);
    *sun_chen = 0.87 * 1.0 * M_PI * a_max * a_max * std::sqrt(t_c) / (2.0 / std::sqrt(rho * cp * k));

    const Material mat{k, rho, cp};
    auto b1 = make_solver({radius, radius, radius, 2}, n, mat, Boundary::adiabatic(n));
    auto b2 = make_solver({radius, radius, radius, 2}, n, mat, Boundary::adiabatic(n));
    b1->fill(1.0);
    b2->fill(0.0);
    auto model = make_contact_model("slab_pointsource");
    const ContactPatch p1 = make_contact_patch(*b1, {radius, 0, 0}, a_max, model->patch_rule());
    const ContactPatch p2 = make_contact_patch(*b2, {-radius, 0, 0}, a_max, model->patch_rule());
    const int steps = 400;
    const double dt = t_c / steps;
    double exchanged = 0;
    ContactHistory history;
    for (int s = 0; s < steps; ++s) {
        const double t_mid = (s + 0.5) * dt;
        // Hertz overlap history, close to a half sine: delta = delta_max sin(pi t / t_c).
        history.update(s * dt, M_PI * r_eff * delta_max * std::sin(M_PI * t_mid / t_c));
        const double area = history.area();
        const ContactHeat h =
            model->evaluate({area, history.effective_age(t_mid), dt}, side_of(*b1, p1, k, alpha), side_of(*b2, p2, k, alpha));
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

TEST(ImpactContact, SunChenOnEveryGrid) {
    // The contact lasts t_c ~ 1e-4 s, sqrt(alpha t_c) ~ 0.01 R: all below the grid, so the heat
    // must not depend on it. Measured (grid 8 / 16 / 24): REPLACE_IMPACT.
    for (double v : {0.5, 2.0}) {
        std::vector<double> ratio;
        for (int n : {8, 16, 24}) {
            double expected = 0;
            const double q = impact_heat(n, v, &expected);
            ratio.push_back(q / expected);
            std::printf("impact %.1f m/s grid %d: exchanged %.4e J, Sun & Chen %.4e J, ratio %.3f\n", v, n, q, expected,
                        ratio.back());
            EXPECT_NEAR(ratio.back(), 1.0, 0.3);
        }
        EXPECT_LE(*std::max_element(ratio.begin(), ratio.end()) / *std::min_element(ratio.begin(), ratio.end()) - 1, 0.03);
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

namespace ibd {
namespace {

// The patch disc on a unit sphere: the faces' overlaps add up to the cap of base radius b
// (area 2 pi (1 - sqrt(1 - b^2))) wherever the disc lies on the cube map, even across cube edges
// and near the singular corners; both weight sets sum to 1.
TEST(ContactPatch, OverlapsAddUpToTheCap) {
    auto body = make_solver({1, 1, 1, 2}, 16, Material{1, 1, 1}, Boundary::adiabatic(16));
    const std::array<Vec3, 4> points = {Vec3{1, 0, 0}, Vec3{1, 0.3, 0.1}, Vec3{1, 0.95, 0.2}, Vec3{1, 1, 0.9}};
    for (const Vec3& q : points) {
        const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        const Vec3 x{q[0] / len, q[1] / len, q[2] / len};
        for (double b : {0.02, 0.2}) {
            const ContactPatch p = make_contact_patch(*body, x, b, PatchRule{0, true});
            const double cap = 2 * M_PI * (1 - std::sqrt(1 - b * b));
            double w = 0, t = 0;
            for (double v : p.weights) w += v;
            for (double v : p.probe) t += v;
            std::printf("point (%.2f %.2f %.2f) b %.2f: %zu faces, overlap %.5f, cap %.5f\n", x[0], x[1], x[2], b,
                        p.cells.size(), p.area, cap);
            EXPECT_NEAR(p.area / cap, 1.0, 0.01);
            EXPECT_NEAR(w, 1.0, 1e-12);
            EXPECT_NEAR(t, 1.0, 1e-12);
            EXPECT_DOUBLE_EQ(p.equivalent_radius, b);
        }
    }
    // A disc well inside one face: that face alone, its weight 1, area the cap's (face areas by
    // the metric's midpoint rule).
    const ContactPatch tiny = make_contact_patch(*body, {1, 0.03, 0.03}, 1e-3);
    ASSERT_EQ(tiny.cells.size(), 1u);
    EXPECT_NEAR(tiny.area / (M_PI * 1e-6), 1.0, 3e-3);
    // The spread: b = 2 h with h = sqrt(area) of the face under the point.
    const ContactPatch spread = make_contact_patch(*body, {1, 0.03, 0.03}, 1e-3, PatchRule{2, true});
    EXPECT_GT(spread.equivalent_radius, 0.15);
    EXPECT_GT(spread.cells.size(), 8u);
}

// A partial face counts with its overlap: moving the disc by a fraction of a face moves the
// weights by a fraction too (no face enters or leaves with a jump).
TEST(ContactPatch, WeightsMoveContinuouslyWithThePoint) {
    auto body = make_solver({1, 1, 1, 2}, 16, Material{1, 1, 1}, Boundary::adiabatic(16));
    auto weight_of = [&](double y, std::size_t cell) {
        const ContactPatch p = make_contact_patch(*body, {std::sqrt(1 - y * y), y, 0.0}, 0.1);
        double w = 0;
        for (std::size_t i = 0; i < p.cells.size(); ++i)
            if (p.cells[i] == cell) w += p.weights[i];
        return w;
    };
    const ContactPatch p0 = make_contact_patch(*body, {1, 0, 0}, 0.1);
    double worst = 0;
    for (std::size_t cell : p0.cells)
        for (double y = 0; y < 0.02; y += 0.002) worst = std::max(worst, std::fabs(weight_of(y + 0.002, cell) - weight_of(y, cell)));
    std::printf("largest weight change per 0.002 R of displacement: %.3g\n", worst);
    EXPECT_LT(worst, 0.01);
}

// contact_reuse: the patch is kept while the point moves and the radius changes by less than the
// tolerance (cell widths L h), rebuilt beyond it (the drift counts from the last rebuild, so it
// never accumulates past the tolerance); tolerance 0 rebuilds every call, equal to
// make_contact_patch bit for bit.
TEST(ContactPatchCache, KeptWithinTheToleranceRebuiltBeyond) {
    const double scale = 2e-3;
    auto body = make_solver({scale, scale, scale, 2}, 16, Material{2, 1000, 500}, Boundary::adiabatic(16));
    const double cell = scale * body->metric().h(), tol = 0.05;
    const PatchRule rule{2, true};
    auto point = [&](double y) { return Vec3{scale * std::sqrt(1 - y * y), scale * y, 0.0}; };
    auto same = [](const ContactPatch& a, const ContactPatch& b) {
        return a.cells == b.cells && a.weights == b.weights && a.probe_cells == b.probe_cells && a.probe == b.probe &&
               a.area == b.area && a.equivalent_radius == b.equivalent_radius && a.inverse_area == b.inverse_area &&
               a.cell_depth == b.cell_depth;
    };
    const double a = 0.02 * scale;
    ContactPatchCache cache;
    const ContactPatch first = cache.patch(*body, point(0.1), a, rule, tol);
    EXPECT_TRUE(cache.rebuilt());
    EXPECT_TRUE(same(first, make_contact_patch(*body, point(0.1), a, rule)));
    EXPECT_DOUBLE_EQ(cache.heat_capacity(), patch_heat_capacity(*body, first));
    // 0.6 of the tolerance along y (the point moves by ~0.6 tol cells): kept.
    const double dy = 0.6 * tol * cell / scale;
    EXPECT_TRUE(same(cache.patch(*body, point(0.1 + dy), a, rule, tol), first));
    EXPECT_FALSE(cache.rebuilt());
    // The radius changes by 0.5 tol cells: kept.
    cache.patch(*body, point(0.1 + dy), a + 0.5 * tol * cell, rule, tol);
    EXPECT_FALSE(cache.rebuilt());
    // Twice that motion in all: more than the tolerance from the last rebuild: rebuilt there.
    const ContactPatch moved = cache.patch(*body, point(0.1 + 2 * dy), a, rule, tol);
    EXPECT_TRUE(cache.rebuilt());
    EXPECT_TRUE(same(moved, make_contact_patch(*body, point(0.1 + 2 * dy), a, rule)));
    // A radius change past the tolerance rebuilds.
    cache.patch(*body, point(0.1 + 2 * dy), a + 2 * tol * cell, rule, tol);
    EXPECT_TRUE(cache.rebuilt());
    // Another body (another scale) rebuilds.
    auto other = make_solver({2 * scale, 2 * scale, 2 * scale, 2}, 16, Material{2, 1000, 500}, Boundary::adiabatic(16));
    cache.patch(*other, point(0.1 + 2 * dy), a + 2 * tol * cell, rule, tol);
    EXPECT_TRUE(cache.rebuilt());
    // Tolerance 0: every call rebuilds, even at the same point.
    ContactPatchCache exact;
    exact.patch(*body, point(0.1), a, rule, 0.0);
    const ContactPatch again = exact.patch(*body, point(0.1), a, rule, 0.0);
    EXPECT_TRUE(exact.rebuilt());
    EXPECT_TRUE(same(again, first));
    // Cleared: rebuilt at the next call.
    cache.clear();
    cache.patch(*body, point(0.1 + 2 * dy), a + 2 * tol * cell, rule, tol);
    EXPECT_TRUE(cache.rebuilt());
}

// A lumped particle takes contact heat as a whole: no point located, no faces gathered; its
// energy-equivalent temperature and its whole heat capacity; a grid patch again once resolved.
TEST(ContactPatchCache, LumpedBodyGetsTheWholeBodyPatch) {
    const double scale = 2e-3, a = 0.02 * scale;
    auto body = make_solver({scale, scale, scale, 2}, 12, Material{2, 1000, 500}, Boundary::adiabatic(12));
    body->fill(350.0);
    StepEconomy lumped;
    lumped.lumped_biot = 0.1;
    body->set_economy(lumped);
    ASSERT_TRUE(body->lumps());
    const Vec3 point{scale, 0, 0};
    const PatchRule rule{2, true};
    ContactPatchCache cache;
    const ContactPatch whole = cache.patch(*body, point, a, rule, 0.05);
    EXPECT_TRUE(cache.rebuilt());
    EXPECT_TRUE(whole.whole_body);
    EXPECT_DOUBLE_EQ(cache.heat_capacity(), body->heat_capacity());
    EXPECT_NEAR(patch_temperature(*body, whole), 350.0, 1e-12 * 350.0);
    EXPECT_DOUBLE_EQ(whole.equivalent_radius, a);
    EXPECT_EQ(whole.inverse_area, 0.0);  // no grid behind the contact
    std::vector<PointSource> sources;
    add_patch_sources(whole, 2.5, sources);
    ASSERT_EQ(sources.size(), 1u);
    EXPECT_EQ(sources[0].watts, 2.5);
    cache.patch(*body, point, 1.5 * a, rule, 0.05);
    EXPECT_FALSE(cache.rebuilt());  // still lumped: nothing to rebuild
    body->set_economy(StepEconomy{});
    const ContactPatch grid = cache.patch(*body, point, a, rule, 0.05);
    EXPECT_TRUE(cache.rebuilt());
    EXPECT_FALSE(grid.whole_body);
    EXPECT_EQ(grid.cells, make_contact_patch(*body, point, a, rule).cells);
}

TEST(ContactFormulas, LimitsOfTheHalfSpaceSolutions) {
    // Isothermal disc: f -> pi/4 (1 + 1/sqrt(pi tau)) early, 1 + 2/(pi^1.5 sqrt tau) late; and
    // post/contact_reference.py --far (a/R = 0.001, level 24) at tau = 0.1 and 1: 2.2460, 1.3646.
    EXPECT_NEAR(contact::disc_conductance_factor(1e-4) / (M_PI / 4 * (1 + 1 / std::sqrt(M_PI * 1e-4))), 1.0, 2e-3);
    EXPECT_NEAR(contact::disc_conductance_factor(1e3) / (1 + 2 / (std::pow(M_PI, 1.5) * std::sqrt(1e3))), 1.0, 1e-3);
    EXPECT_NEAR(contact::disc_conductance_factor(0.1) / 2.2460, 1.0, 3e-3);
    EXPECT_NEAR(contact::disc_conductance_factor(1.0) / 1.3646, 1.0, 3e-3);
    // Uniform flux read with the isothermal weight: pi/4 late (reciprocity: the isothermal disc's
    // 1/(4 k b)), pi/4 - 1/(2 sqrt(pi tau)) on the way; one-dimensional 2 sqrt(tau/pi) early less
    // the rim's lateral loss; scipy quadrature at tau = 1: 0.5273255.
    EXPECT_NEAR(contact::probe_integral(1e4), M_PI / 4 - 1 / (2 * std::sqrt(M_PI * 1e4)), 1e-5);
    EXPECT_NEAR(contact::probe_integral(1e9), M_PI / 4, 1e-5);
    EXPECT_NEAR(contact::probe_integral(1.0), 0.5273255, 1e-6);
    const double early = contact::probe_integral(1e-6) / (2 * std::sqrt(1e-6 / M_PI));
    EXPECT_GT(early, contact::probe_integral(1e-4) / (2 * std::sqrt(1e-4 / M_PI)));
    EXPECT_NEAR(early, 1.0, 0.02);
    EXPECT_NEAR(contact::probe_integral(1e-4 * (1 - 1e-9)), contact::probe_integral(1e-4 * (1 + 1e-9)), 1e-9);
    EXPECT_NEAR(contact::resolved_resistance(2.0, 1.0, 0.1, 1e9), 1 / (4 * 2.0 * 0.1), 1e-5);
    // The probe lag: 3H/8 late; surface rise less (9/8) of the first layer's lumped rise early;
    // continuous where the evaluation switches to the series.
    EXPECT_NEAR(contact::probe_lag(1.0, 1e9, 0.1), 0.375 * 0.1, 1e-7);
    EXPECT_NEAR(contact::probe_lag(1.0, 1e-6, 1.0), 2 * std::sqrt(1e-6 / M_PI) - 1.125e-6, 1e-12);
    const double t_switch = std::pow(0.1 / (2 * 0.05), 2);  // z = H / (2 sqrt(alpha t)) = 0.05
    EXPECT_NEAR(contact::probe_lag(1.0, t_switch * (1 - 1e-9), 0.1), contact::probe_lag(1.0, t_switch * (1 + 1e-9), 0.1), 1e-8);
}

// The model's sub-grid part vanishes once the contact spans the patch's cells (b = a), leaving
// only the cell lag, which shrinks with the cells; a wall side (nothing resolved) keeps the
// whole constriction.
TEST(ContactModels, SubGridPartHandsOverToTheGrid) {
    auto model = make_contact_model("slab_pointsource");
    const double a = 0.1, area = M_PI * a * a, age = 1e6;
    ContactSide coarse{1, 1, 1, 2 * a, 1, 1 / (M_PI * 4 * a * a), 0.1};
    ContactSide fine{1, 1, 1, a, 1, 1 / (M_PI * a * a), 0.01};
    ContactSide wall{1, 1, 0, a, 1e100};
    const ContactHeat hc = model->evaluate({area, age, 0}, coarse, wall);
    const ContactHeat hf = model->evaluate({area, age, 0}, fine, wall);
    EXPECT_NEAR(hc.r2, 1 / (4 * a), 1e-3);  // the wall: the steady constriction 1/(4 k a)
    EXPECT_NEAR(hc.r1, 1 / (4 * a) - 1 / (8 * a) + 0.375 * 0.1 / (M_PI * 4 * a * a), 1e-3);
    EXPECT_NEAR(hf.r1, 0.375 * 0.01 / (M_PI * a * a), 1e-3);
    EXPECT_EQ(model->patch_rule().spread, 2.0);
    EXPECT_TRUE(model->patch_rule().isothermal_probe);
    EXPECT_EQ(make_contact_model("liggghts")->patch_rule().spread, 0.0);
}

}  // namespace
}  // namespace ibd
