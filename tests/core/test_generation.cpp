// Heat generated inside particles (docs/method.md, "Heat generated inside particles";
// docs/sources.md): analytic solutions, the ledger with generated heat under every scheme, and
// the Arrhenius source against the lumped ODE at small Biot number.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ibd/anisotropy.hpp"
#include "ibd/generation.hpp"
#include "ibd/integrator.hpp"
#include "ibd/solver.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

const char* const kSchemes[] = {"euler", "euler-fct", "rkl2", "implicit", "implicit-be", "trbdf2", "auto"};

double volume_of(const ParticleSolver& s) {
    return s.metric().total_volume() * s.scale() * s.scale() * s.scale();
}

HeatGeneration constant_source(double q) {
    HeatGeneration g;
    g.q_vol = q;
    return g;
}

// Arrhenius source with E / (R T0) = `e_ratio` and rho Q A chosen for a Frank-Kamenetskii
// parameter delta = (E / (R T0^2)) rho Q A exp(-E / (R T0)) L^2 / k.
HeatGeneration arrhenius_for_delta(double delta, double t0, double e_ratio, double length,
                                   const Material& m) {
    HeatGeneration g;
    g.arrhenius_E = e_ratio * kGasConstant * t0;
    g.arrhenius_A = 1.0;
    const double rho_qa = delta * m.k * t0 / (e_ratio * length * length) * std::exp(e_ratio);
    g.arrhenius_Q = rho_qa / m.rho;
    return g;
}

// Uniform q''' in an adiabatic body: every cell rises by q t / (rho c_p), exactly.
TEST(Generation, UniformSourceInAdiabaticBodyRisesExactly) {
    const Material mat{2.0, 1500.0, 800.0};
    const double q = 3e6, t_end = 0.8, rise = q * t_end / (mat.rho * mat.cp);
    for (const char* scheme : kSchemes) {
        auto s = make_solver({0.003, 0.002, 0.001, 4}, 8, mat, Boundary::from_rules(8, {}));
        s->set_generation(constant_source(q));
        s->fill(300.0);
        for (int k = 0; k < 4; ++k) ASSERT_TRUE(s->advance(t_end / 4, scheme).ok) << scheme;
        const Stats st = s->stats();
        EXPECT_NEAR(st.mean_T - 300.0, rise, 1e-9 * rise) << scheme;
        EXPECT_NEAR(st.min_T - 300.0, rise, 1e-7 * rise) << scheme;
        EXPECT_NEAR(st.max_T - 300.0, rise, 1e-7 * rise) << scheme;
        EXPECT_NEAR(s->ledger().generated_J, q * volume_of(*s) * t_end, 1e-12 * q * volume_of(*s) * t_end) << scheme;
        EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12) << scheme;
    }
}

// A particle total (W) is the constant q''' = W / V.
TEST(Generation, ParticleTotalIsSpreadOverTheVolume) {
    const Material mat{1.0, 1.0, 1.0};
    auto a = make_solver({1, 0.5, 0.5, 6}, 8, mat, Boundary::from_rules(8, {}));
    auto b = make_solver({1, 0.5, 0.5, 6}, 8, mat, Boundary::from_rules(8, {}));
    HeatGeneration g;
    g.total_W = 2.5;
    a->set_generation(g);
    b->set_generation(constant_source(2.5 / volume_of(*b)));
    a->fill(1.0);
    b->fill(1.0);
    ASSERT_TRUE(a->advance(0.3, "trbdf2").ok);
    ASSERT_TRUE(b->advance(0.3, "trbdf2").ok);
    EXPECT_NEAR(a->ledger().generated_J, 2.5 * 0.3, 1e-12);
    for (std::size_t c = 0; c < a->cells(); ++c) EXPECT_NEAR(a->value(c), b->value(c), 1e-12);
}

// Float fields: the same rise to float round-off.
TEST(Generation, UniformSourceInFloat) {
    auto s = make_solver({1, 1, 1, 2}, 8, {1, 1, 1}, Boundary::from_rules(8, {}), Precision::Float);
    s->set_generation(constant_source(2.0));
    s->fill(1.0);
    const AdvanceResult r = s->advance(0.5, "euler");
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_NEAR(s->stats().mean_T, 2.0, 2e-4);  // float rounding of ~3000 sub-steps
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 2e-4);
}

// Steady sphere with q''' and a Dirichlet surface: T(r) = Ts + q (R^2 - r^2) / (6 k).
double steady_sphere_l2(int n, double& max_rel) {
    const double q = 6.0, k = 1.0, ts = 0.0, radius = 1.0, peak = q * radius * radius / (6 * k);
    auto s = make_solver({radius, radius, radius, 2}, n, {k, 1, 1},
                         Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(ts)}}));
    s->set_generation(constant_source(q));
    s->fill(ts);
    for (int i = 0; i < 6; ++i) EXPECT_TRUE(s->advance(2.0, "implicit-be").ok);  // 12 diffusion times
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    const std::vector<double>& vol = s->metric().volume();
    double sq = 0, total = 0;
    max_rel = 0;
    for (std::size_t c = 0; c < s->cells(); ++c) {
        const Vec3 x = s->cell_position(c);
        const double exact = ts + q * (radius * radius - (x[0] * x[0] + x[1] * x[1] + x[2] * x[2])) / (6 * k);
        const double e = s->value(c) - exact;
        sq += vol[c] * e * e;
        total += vol[c];
        max_rel = std::max(max_rel, std::fabs(e) / peak);
    }
    return std::sqrt(sq / total) / peak;
}

TEST(Generation, SteadySphereWithDirichletSurfaceIsSecondOrder) {
    double max8 = 0, max16 = 0;
    const double e8 = steady_sphere_l2(8, max8), e16 = steady_sphere_l2(16, max16);
    const double order = std::log2(e8 / e16);
    std::printf("steady sphere q'''/Dirichlet: L2/peak grid 8 %.3e, 16 %.3e (order %.2f); max/peak 16 %.3e\n",
                e8, e16, order, max16);
    RecordProperty("order", std::to_string(order));
    EXPECT_GE(order, 1.8);
    EXPECT_LE(max16, 1e-2);
}

// Every scheme books generated heat consistently with its update: stored = initial + boundary
// + point sources + generated, with Arrhenius, constant q''', Robin, Neumann and a point source.
TEST(Generation, LedgerClosesWithEveryScheme) {
    const Material mat{0.5, 2000, 900};
    const double t0 = 400;
    for (const char* scheme : kSchemes) {
        const int n = 8;
        auto s = make_solver({0.004, 0.002, 0.002, 4}, n, mat,
                             Boundary::from_rules(n, {{PatchSelector::All, PatchBc::robin(50, 350)},
                                                      {PatchSelector::PlusX, PatchBc::neumann(-2000)}}));
        HeatGeneration g = arrhenius_for_delta(2.0, t0, 20.0, 0.002, mat);
        g.q_vol = 1e5;
        s->set_generation(g);
        s->set_sources({{0, 0.01}, {17, -0.004}});
        s->set_field([&](const Vec3& x) { return t0 + 2e3 * x[0]; });
        for (int k = 0; k < 5; ++k) {
            const AdvanceResult r = s->advance(0.4, scheme);
            ASSERT_TRUE(r.ok) << scheme << ": " << r.message;
        }
        EXPECT_GT(s->ledger().generated_J, 0) << scheme;
        EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12) << scheme;
    }
}

// Arrhenius at small Biot number against the lumped (Semenov) ODE
//     rho c_p V dT/dt = V rho Q A exp(-E / (R T)) - h S (T - T_inf),
// integrated with RK4 at fine steps; the resolved mean temperature follows it to O(Bi).
double lumped_arrhenius(const GenerationCoefficients& g, double rho_cp, double v, double hs,
                        double t_inf, double t0, double t_end) {
    auto f = [&](double t) {
        return (v * (g.q0 + g.rho_qa * std::exp(-g.e_over_r / t)) - hs * (t - t_inf)) / (rho_cp * v);
    };
    const int steps = 20000;
    const double h = t_end / steps;
    double t = t0;
    for (int i = 0; i < steps; ++i) {
        const double k1 = f(t), k2 = f(t + 0.5 * h * k1), k3 = f(t + 0.5 * h * k2), k4 = f(t + h * k3);
        t += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return t;
}

TEST(Generation, ArrheniusMatchesLumpedOdeAtSmallBiot) {
    const Material mat{1.0, 1.0, 1.0};
    const double radius = 1.0, biot = 0.01, h = biot * mat.k / radius, t0 = 300, t_end = 20;
    // delta at half the Semenov critical value 3 Bi / e: heats up, does not run away.
    const HeatGeneration g = arrhenius_for_delta(0.5 * 3 * biot / std::exp(1.0), t0, 20.0, radius, mat);
    for (const char* scheme : kSchemes) {
        const int n = 8;
        auto s = make_solver({radius, radius, radius, 2}, n, mat,
                             Boundary::from_rules(n, {{PatchSelector::All, PatchBc::robin(h, t0)}}));
        s->set_generation(g);
        s->fill(t0);
        for (int k = 0; k < 20; ++k) ASSERT_TRUE(s->advance(t_end / 20, scheme).ok) << scheme;
        double area = 0;
        for (const double a : s->metric().barea<double>()) area += a;
        const double v = volume_of(*s);
        const double lumped = lumped_arrhenius(s->generation_coefficients(), mat.rho * mat.cp, v,
                                               h * area * radius * radius, t0, t0, t_end);
        const double rise = s->stats().mean_T - t0, lumped_rise = lumped - t0;
        std::printf("%-12s Arrhenius Bi = 0.01, t = %g: mean rise %.6f K, lumped %.6f K (%.2e rel)\n", scheme,
                    t_end, rise, lumped_rise, rise / lumped_rise - 1);
        EXPECT_NEAR(rise, lumped_rise, 0.02 * lumped_rise) << scheme;
        EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12) << scheme;
    }
}

// The sub-step resolves the source's growth: h max(dq/dT) / (rho c_p) <= kSourceStepFraction.
TEST(Generation, StepBoundIncludesTheSourceSlope) {
    const Material mat{1.0, 1.0, 1.0};
    auto s = make_solver({1, 1, 1, 2}, 8, mat, Boundary::from_rules(8, {}));
    const HeatGeneration g = arrhenius_for_delta(1e4, 300, 20.0, 1.0, mat);  // strong: slope >> diffusion
    s->set_generation(g);
    s->fill(300);
    const GenerationCoefficients c = s->generation_coefficients();
    const double slope = c.rho_qa * std::exp(-c.e_over_r / 300) * c.e_over_r / (300.0 * 300.0);
    const double limit = kSourceStepFraction * mat.rho * mat.cp / slope;
    ASSERT_LT(limit, s->stable_dt());
    const AdvanceResult r = s->advance(1.5 * limit, "implicit-be");  // (blow-up at ~2 limits)
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_LE(r.dt_sub, limit * (1 + 1e-9));
    s->fill(300);
    const AdvanceResult e = s->advance(1.5 * limit, "euler");
    ASSERT_TRUE(e.ok);
    EXPECT_LE(e.dt_sub, limit * (1 + 1e-9));
}

// Lumped mode: a constant source is lumped (booked as generated); an Arrhenius one is lumped
// with the source linearised per piece, and follows the lumped ODE.
TEST(Generation, LumpedModeBooksConstantAndArrheniusSources) {
    const Material mat{50.0, 1000.0, 1000.0};
    auto s = make_solver({0.01, 0.01, 0.01, 2}, 8, mat,
                         Boundary::from_rules(8, {{PatchSelector::All, PatchBc::robin(1, 300)}}));
    StepEconomy e;
    e.lumped_biot = 0.1;
    s->set_economy(e);
    s->set_generation(constant_source(1e4));
    s->fill(300);
    AdvanceResult r = s->advance(1.0, "euler");
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.lumped);
    EXPECT_NEAR(s->ledger().generated_J, 1e4 * volume_of(*s), 1e-12 * 1e4 * volume_of(*s));
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    // delta = 2e-4 (Bi = 2e-4 here): below the Semenov limit 3 Bi / e = 2.2e-4, the slow approach.
    s->set_generation(arrhenius_for_delta(2e-4, 300, 20, 0.01, mat));
    s->fill(300);
    const double t_end = 2000;
    for (int k = 0; k < 20; ++k) {
        r = s->advance(t_end / 20, "trbdf2");
        ASSERT_TRUE(r.ok) << r.message;
        EXPECT_TRUE(r.lumped);
    }
    EXPECT_GT(s->ledger().generated_J, 0);
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    double area = 0;
    for (const double a : s->metric().barea<double>()) area += a;
    const double v = volume_of(*s);
    const double ode = lumped_arrhenius(s->generation_coefficients(), mat.rho * mat.cp, v,
                                        1.0 * area * 1e-4, 300, 300, t_end);
    std::printf("lumped Arrhenius: T %.9f K vs ODE %.9f K\n", s->stats().mean_T, ode);
    EXPECT_NEAR(s->stats().mean_T - 300, ode - 300, 1e-3 * (ode - 300));
}

// pack / unpack carry the generated heat (restart and migration).
TEST(Generation, PackCarriesGeneratedHeat) {
    auto s = make_solver({1, 1, 1, 2}, 4, {1, 1, 1}, Boundary::from_rules(4, {}));
    s->set_generation(constant_source(3.0));
    s->fill(1.0);
    ASSERT_TRUE(s->advance(0.2, "euler").ok);
    std::vector<double> buf(s->state_size());
    s->pack(buf.data());
    auto t = make_solver({1, 1, 1, 2}, 4, {1, 1, 1}, Boundary::from_rules(4, {}));
    t->unpack(buf.data());
    EXPECT_EQ(t->ledger().generated_J, s->ledger().generated_J);
    EXPECT_LE(std::fabs(t->energy_rel_drift()), 1e-14);
}

TEST(Generation, BadValuesAreRefusedNamingTheQuantity) {
    auto s = make_solver({1, 1, 1, 2}, 4, {1, 1, 1}, Boundary::from_rules(4, {}));
    auto refused = [&](HeatGeneration g, const std::string& word) {
        try {
            s->set_generation(g);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what()).find(word) != std::string::npos;
        }
        return false;
    };
    HeatGeneration g;
    g.arrhenius_Q = -1;
    EXPECT_TRUE(refused(g, "heat of reaction Q = -1"));
    g = {};
    g.arrhenius_A = NAN;
    EXPECT_TRUE(refused(g, "pre-exponential factor A"));
    g = {};
    g.arrhenius_E = -5;
    EXPECT_TRUE(refused(g, "activation energy E = -5"));
    g = {};
    g.q_vol = INFINITY;
    EXPECT_TRUE(refused(g, "volumetric source"));
    g = {};
    g.total_W = NAN;
    EXPECT_TRUE(refused(g, "particle source"));
}

}  // namespace
}  // namespace ibd

namespace ibd {
namespace {

// Uniform q''' in a 3:2:1 ellipsoid with a Dirichlet surface at 0, steady:
// T = C (1 - x^T A x), A = diag(1/a^2, 1/b^2, 1/c^2), C = q / (2 tr(K A)) for any constant K
// (div K grad T = -2 C tr(K A)). Returns the centre error / C and the L2 error / C.
struct EllipsoidErrors {
    double centre = 0, l2 = 0;
};

EllipsoidErrors steady_ellipsoid(int n, const Mat3& k) {
    ConductivityTensor split;
    EXPECT_EQ(split_conductivity(k, split), "");
    const double q = 1.0, a = 3, b = 2, c = 1;
    const double tr = k[0][0] / (a * a) + k[1][1] / (b * b) + k[2][2] / (c * c), peak = q / (2 * tr);
    auto s = make_solver({a, b, c, 2}, n, {split.k, 1, 1},
                         Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(0)}}),
                         Precision::Double, split.ratio);
    s->set_generation(constant_source(q));
    s->fill(0);
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(s->advance(8.0, "implicit-be").ok);  // ~ 8 slowest-mode times
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    const std::vector<double>& vol = s->metric().volume();
    double sq = 0, total = 0;
    for (std::size_t cell = 0; cell < s->cells(); ++cell) {
        const Vec3 x = s->cell_position(cell);
        const double exact = peak * (1 - x[0] * x[0] / (a * a) - x[1] * x[1] / (b * b) - x[2] * x[2] / (c * c));
        sq += vol[cell] * (s->value(cell) - exact) * (s->value(cell) - exact);
        total += vol[cell];
    }
    return {std::fabs(s->stats().center_T - peak) / peak, std::sqrt(sq / total) / peak};
}

void expect_second_order(const Mat3& k, const char* what) {
    const EllipsoidErrors e8 = steady_ellipsoid(8, k), e16 = steady_ellipsoid(16, k);
    const double order = std::log2(e8.centre / e16.centre), l2_order = std::log2(e8.l2 / e16.l2);
    std::printf("3:2:1 ellipsoid, %s: centre err grid 8 %.3e, 16 %.3e (order %.2f); L2 %.3e -> %.3e (order %.2f)\n",
                what, e8.centre, e16.centre, order, e8.l2, e16.l2, l2_order);
    EXPECT_LE(e16.centre, 0.01) << what;
    EXPECT_GE(order, 1.8) << what;
    EXPECT_GE(l2_order, 1.8) << what;
}

TEST(Anisotropy, SteadyEllipsoidWithSourceIsotropic) { expect_second_order(identity3(), "isotropic k = 1"); }

TEST(Anisotropy, SteadyEllipsoidWithSourceRotatedTensor) {
    // principal values 4, 1, 0.25 along axes rotated by 40 degrees about (1, 2, 3): every
    // off-diagonal entry non-zero.
    const double angle = 40 * M_PI / 180, norm = std::sqrt(14.0);
    const Quaternion q{std::cos(angle / 2), std::sin(angle / 2) / norm, 2 * std::sin(angle / 2) / norm,
                       3 * std::sin(angle / 2) / norm};
    const Mat3 k = conductivity_from_principal({4, 1, 0.25}, q);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (i != j) ASSERT_GT(std::fabs(k[i][j]), 0.05);
    expect_second_order(k, "rotated 4 / 1 / 0.25");
}

TEST(Anisotropy, BadTensorsAreRefused) {
    ConductivityTensor out;
    Mat3 k = identity3();
    k[0][1] = 0.5;  // k[1][0] stays 0
    EXPECT_NE(split_conductivity(k, out).find("not symmetric"), std::string::npos);
    k = identity3();
    k[2][2] = -1;
    EXPECT_NE(split_conductivity(k, out).find("not positive definite (leading minor 3"), std::string::npos);
    k = identity3();
    k[0][1] = k[1][0] = 2;  // indefinite
    EXPECT_NE(split_conductivity(k, out).find("leading minor 2"), std::string::npos);
    k = identity3();
    k[1][1] = NAN;
    EXPECT_NE(split_conductivity(k, out).find("K22 = nan is not finite"), std::string::npos);
}

}  // namespace
}  // namespace ibd
