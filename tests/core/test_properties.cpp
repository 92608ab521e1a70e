// Temperature-dependent properties (docs/method.md section 2.9; docs/sources.md,
// "Temperature-dependent properties"): the tables, the enthalpy and its inverse, the Kirchhoff
// solution of a sphere with k(T) = k0 (1 + beta (T - T0)), constant tables against the
// constant-property solver, and the ledger with a c_p(T) table and sources.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "ibd/properties.hpp"
#include "ibd/solver.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

std::shared_ptr<PropertyTables> tables_of(const std::vector<double>& kt, const std::vector<double>& kv,
                                          const std::vector<double>& ct, const std::vector<double>& cv) {
    auto p = std::make_shared<PropertyTables>();
    if (!kt.empty()) EXPECT_EQ(PropertyTable::build("k", kt, kv, p->k), "");
    if (!ct.empty()) EXPECT_EQ(PropertyTable::build("c_p", ct, cv, p->cp), "");
    return p;
}

TEST(Properties, TableIsPiecewiseLinearAndConstantOutside) {
    PropertyTable k;
    ASSERT_EQ(PropertyTable::build("k", {300, 400, 600}, {2, 4, 1}, k), "");
    EXPECT_DOUBLE_EQ(k.value(100), 2);   // below: the first value
    EXPECT_DOUBLE_EQ(k.value(350), 3);
    EXPECT_DOUBLE_EQ(k.value(500), 2.5);
    EXPECT_DOUBLE_EQ(k.value(900), 1);   // above: the last value
    EXPECT_DOUBLE_EQ(k.largest(), 4);
    EXPECT_DOUBLE_EQ(k.smallest(), 1);
    // Mean over one piece = value at the mean temperature; across pieces the exact integral.
    EXPECT_NEAR(k.mean(310, 390), k.value(350), 1e-15);
    EXPECT_NEAR(k.mean(390, 310), k.value(350), 1e-15);
    const double across = (2.0 * 50 + 0.5 * (2 + 3) * 50 + 0.5 * (3 + 4) * 50 + 0.5 * (4 + 3.25) * 50) / 200;
    EXPECT_NEAR(k.mean(250, 450), across, 1e-14);
    // At the peak: 4 - (slopes 0.02 + 0.015) / 2 x the half-width 1e-6 / 2, without cancellation.
    EXPECT_NEAR(k.mean(399.999999, 400.000001), 4.0 - 8.75e-9, 1e-14);
    // integral from 0 K: 2 * 300 below, then the trapezoids.
    EXPECT_NEAR(k.integral(300), 600, 1e-12);
    EXPECT_NEAR(k.integral(400), 600 + 300, 1e-12);
    EXPECT_NEAR(k.integral(700), 900 + 500 + 100, 1e-12);
}

TEST(Properties, EnthalpyInverseRoundTrips) {
    PropertyTable cp;
    ASSERT_EQ(PropertyTable::build("c_p", {200, 300, 450, 800, 1200}, {500, 900, 700, 1500, 1500}, cp), "");
    double worst_t = 0, worst_h = 0;
    for (double t = 0; t <= 1500; t += 0.37) {
        const double h = cp.integral(t);
        worst_t = std::max(worst_t, std::fabs(cp.inverse_integral(h) - t) / std::max(t, 1.0));
        worst_h = std::max(worst_h, std::fabs(cp.integral(cp.inverse_integral(h)) - h) / std::max(h, 1.0));
    }
    std::printf("enthalpy round trip: T(H(T)) %.2e, H(T(H)) %.2e relative\n", worst_t, worst_h);
    EXPECT_LE(worst_t, 1e-13);
    EXPECT_LE(worst_h, 1e-13);
    // advance_integral moves by an enthalpy difference, across pieces, either way.
    for (double t : {100.0, 250.0, 299.0, 310.0, 790.0, 1250.0})
        for (double dh : {-3e5, -4e4, -1.0, 1e-3, 2.0, 5e4, 6e5}) {
            if (cp.integral(t) + dh < 0) continue;
            const double moved = cp.advance_integral(t, dh);
            EXPECT_NEAR(cp.integral(moved) - cp.integral(t), dh, 1e-12 * std::max(std::fabs(dh), cp.integral(t)))
                << t << " " << dh;
            EXPECT_NEAR(moved, cp.inverse_integral(cp.integral(t) + dh), 1e-10) << t << " " << dh;
        }
    // H is the integral of c_p: its difference quotient is c_p.
    for (double t : {150.0, 250.0, 333.0, 600.0, 1300.0})
        EXPECT_NEAR((cp.integral(t + 1e-3) - cp.integral(t - 1e-3)) / 2e-3, cp.value(t), 1e-4 * cp.value(t)) << t;
}

TEST(Properties, BadTablesAreRefusedNamingTheTableAndEntry) {
    PropertyTable t;
    const double nan = std::nan("");
    struct Case {
        std::vector<double> temps, values;
        const char* expect;
    };
    const Case cases[] = {
        {{300, 300}, {1, 2}, "k table: entry 2: temperature 300 K does not increase"},
        {{400, 300}, {1, 2}, "k table: entry 2: temperature 300 K does not increase (entry 1 is 400 K)"},
        {{300, 400}, {1, 0}, "k table: entry 2: k = 0 at 400 K must be finite and > 0"},
        {{300, 400}, {-1, 1}, "k table: entry 1: k = -1 at 300 K must be finite and > 0"},
        {{300, nan}, {1, 1}, "k table: entry 2: temperature nan is not a finite absolute temperature"},
        {{300, 400}, {1, nan}, "k table: entry 2: k = nan at 400 K"},
        {{-5}, {1}, "k table: entry 1: temperature -5 is not a finite absolute temperature (K, >= 0)"},
        {{}, {}, "k table: needs at least one temperature:value pair"},
    };
    for (const Case& c : cases) {
        const std::string why = PropertyTable::build("k", c.temps, c.values, t);
        EXPECT_NE(why.find(c.expect), std::string::npos) << why;
    }
    EXPECT_NE(PropertyTable::build("c_p", {300}, {-2}, t).find("c_p table: entry 1: c_p = -2"), std::string::npos);
    EXPECT_NE(parse_table("k", "300:1,400", t).find("'400' is not T:k"), std::string::npos);
    EXPECT_NE(parse_table("k", "300:1,abc:2", t).find("'abc:2' is not T:k"), std::string::npos);
    EXPECT_NE(parse_table("c_p", "300:900,200:800", t).find("c_p table: entry 2: temperature 200 K does not increase"),
              std::string::npos);
    EXPECT_EQ(parse_table("k", "300:1,400:2.5", t), "");
    EXPECT_EQ(t.size(), 2u);
}

TEST(Properties, ImplicitSchemesAreRefusedNamingTheScheme) {
    auto s = make_solver({1e-3, 1e-3, 1e-3, 2}, 8, {1, 1000, 1000},
                         Boundary::from_rules(8, {{PatchSelector::All, PatchBc::dirichlet(300)}}));
    s->set_properties(tables_of({300, 400}, {1, 2}, {}, {}));
    s->fill(350);
    for (const char* scheme : {"implicit", "implicit-be", "trbdf2", "euler-fct"}) {
        try {
            s->advance(1e-3, scheme);
            ADD_FAILURE() << scheme << " ran with a k table";
        } catch (const std::invalid_argument& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(std::string("scheme '") + scheme + "'"), std::string::npos) << what;
            EXPECT_NE(what.find("euler|rkl2|auto"), std::string::npos) << what;
        }
    }
    EXPECT_TRUE(s->advance(1e-3, "auto").ok);
}

// A 3:2:1 m = 4 body with Dirichlet, Robin and Neumann patches, a point source and a constant
// q''': tables whose values do not change reproduce the constant-property solver.
std::unique_ptr<ParticleSolver> mixed_body(const Material& mat) {
    const int n = 8;
    auto s = make_solver({3e-3, 2e-3, 1e-3, 4}, n, mat,
                         Boundary::from_rules(n, {{PatchSelector::All, PatchBc::robin(200, 280)},
                                                  {PatchSelector::PlusX, PatchBc::dirichlet(400)},
                                                  {PatchSelector::MinusZ, PatchBc::neumann(3e4)}}));
    HeatGeneration g;
    g.q_vol = 2e6;
    s->set_generation(g);
    s->set_sources({{17, 0.05}, {300, -0.02}});
    return s;
}

TEST(Properties, ConstantTablesReproduceTheConstantPropertySolver) {
    const Material mat{1.7, 2500, 800};
    for (const char* scheme : {"euler", "rkl2"}) {
        auto plain = mixed_body(mat);
        auto tabled = mixed_body(mat);
        tabled->set_properties(tables_of({250, 500}, {1.7, 1.7}, {200, 300, 900}, {800, 800, 800}));
        auto field = [](const Vec3& x) { return 300 + 2e4 * x[0] - 1e4 * x[2]; };
        plain->set_field(field);
        tabled->set_field(field);
        EXPECT_NEAR(tabled->energy(), plain->energy(), 1e-14 * plain->energy());
        for (int k = 0; k < 3; ++k) {
            ASSERT_TRUE(plain->advance(0.05, scheme).ok) << scheme;
            ASSERT_TRUE(tabled->advance(0.05, scheme).ok) << scheme << tabled->last_advance().message;
        }
        double worst = 0, lo = 1e300, hi = -1e300;
        for (std::size_t c = 0; c < plain->cells(); ++c) {
            worst = std::max(worst, std::fabs(tabled->value(c) - plain->value(c)));
            lo = std::min(lo, plain->value(c));
            hi = std::max(hi, plain->value(c));
        }
        std::printf("%s: constant tables vs constant solver: max |dT| %.2e K (range %.1f K), drift %.1e\n", scheme,
                    worst, hi - lo, tabled->energy_rel_drift());
        EXPECT_LE(worst, 1e-12 * hi) << scheme;
        EXPECT_EQ(tabled->last_advance().substeps, plain->last_advance().substeps) << scheme;
        EXPECT_NEAR(tabled->stats().heat_rate_W, plain->stats().heat_rate_W, 1e-10 * std::fabs(plain->stats().heat_rate_W));
        EXPECT_LE(std::fabs(tabled->energy_rel_drift()), 1e-12) << scheme;
    }
}

// Uniform q''' in an adiabatic body with a c_p(T) table: every cell's enthalpy rises by
// q t / rho exactly, so every T is H^-1(H(T0) + q t / rho), and the stored heat is rho V H.
TEST(Properties, UniformSourceRaisesTheEnthalpyExactly) {
    const Material mat{2.0, 1500.0, 800.0};
    auto tables = tables_of({}, {}, {300, 320, 360}, {800, 2400, 1200});
    const double q = 3e6, t_end = 48, t0 = 300;
    for (const char* scheme : {"euler", "rkl2", "auto"}) {
        auto s = make_solver({0.003, 0.002, 0.001, 4}, 8, mat, Boundary::from_rules(8, {}));
        s->set_properties(tables);
        HeatGeneration g;
        g.q_vol = q;
        s->set_generation(g);
        s->fill(t0);
        const double e0 = s->energy();
        const double volume = s->metric().total_volume() * std::pow(s->scale(), 3);
        EXPECT_NEAR(e0, mat.rho * volume * tables->cp.integral(t0), 1e-12 * e0);
        for (int k = 0; k < 4; ++k) ASSERT_TRUE(s->advance(t_end / 4, scheme).ok) << scheme;
        const double expect = tables->cp.inverse_integral(tables->cp.integral(t0) + q * t_end / mat.rho);
        const Stats st = s->stats();
        std::printf("%s: adiabatic q''' with c_p(T): T = %.9f (exact %.9f), drift %.1e\n", scheme, st.mean_T, expect,
                    s->energy_rel_drift());
        EXPECT_GT(expect, 340);  // crossed into the table's third piece
        EXPECT_NEAR(st.min_T, expect, 1e-9 * expect) << scheme;
        EXPECT_NEAR(st.max_T, expect, 1e-9 * expect) << scheme;
        EXPECT_NEAR(st.energy_J, s->energy(), 1e-15 * s->energy());
        EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12) << scheme;
    }
}

// stored = initial + boundary + sources + generated with k(T), c_p(T), Robin, Dirichlet and
// Neumann faces, point sources, a constant q''' and an Arrhenius source.
TEST(Properties, LedgerClosesWithCpTableAndSources) {
    const Material mat{1.0, 2000, 900};
    auto tables = tables_of({250, 350, 500}, {0.6, 1.4, 2.0}, {250, 320, 400}, {700, 1400, 1000});
    for (const char* scheme : {"euler", "rkl2", "auto"}) {
        auto s = mixed_body(mat);
        HeatGeneration g;
        g.q_vol = 2e6;
        g.arrhenius_Q = 1e5;
        g.arrhenius_A = 1e3;
        g.arrhenius_E = 3e4;
        s->set_generation(g);
        s->set_properties(tables);
        s->set_field([](const Vec3& x) { return 310 + 2e4 * x[0]; });
        for (int k = 0; k < 4; ++k) ASSERT_TRUE(s->advance(0.1, scheme).ok) << scheme << s->last_advance().message;
        const Ledger& l = s->ledger();
        std::printf("%s: ledger with k(T), c_p(T), sources: drift %.2e (boundary %.3g J, generated %.3g J)\n", scheme,
                    s->energy_rel_drift(), l.boundary_J, l.generated_J);
        EXPECT_GT(l.generated_J, 0);
        EXPECT_NE(l.boundary_J, 0);
        EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12) << scheme;
    }
}

// Float fields run the same stepper (ledger to float rounding); a particle with tables is never
// lumped, and error-estimate style copies (pack / unpack) keep the stored heat rho V H(T).
TEST(Properties, FloatFieldsAndNeverLumped) {
    const Material mat{1.0, 2000, 900};
    auto tables = tables_of({250, 350, 500}, {0.6, 1.4, 2.0}, {250, 320, 400}, {700, 1400, 1000});
    auto s = make_solver({3e-3, 2e-3, 1e-3, 4}, 8, mat,
                         Boundary::from_rules(8, {{PatchSelector::All, PatchBc::robin(50, 280)}}), Precision::Float);
    StepEconomy lump_everything;
    lump_everything.lumped_biot = 1e9;
    s->set_economy(lump_everything);
    s->set_properties(tables);
    s->fill(330);
    EXPECT_EQ(s->plan(), StepPlan::Resolved);
    for (int k = 0; k < 3; ++k) {
        const AdvanceResult r = s->advance(0.5, "auto");
        ASSERT_TRUE(r.ok) << r.message;
        EXPECT_FALSE(r.lumped);
    }
    std::printf("float with tables: drift %.2e\n", s->energy_rel_drift());
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 2e-6);
    std::vector<double> state(s->state_size());
    s->pack(state.data());
    auto copy = make_solver({3e-3, 2e-3, 1e-3, 4}, 8, mat,
                            Boundary::from_rules(8, {{PatchSelector::All, PatchBc::robin(50, 280)}}), Precision::Float);
    copy->set_properties(tables);
    copy->unpack(state.data());
    EXPECT_DOUBLE_EQ(copy->energy(), s->energy());
    EXPECT_DOUBLE_EQ(copy->energy_rel_drift(), s->energy_rel_drift());
}

// Sphere of radius R, uniform q''', surface at T0, k(T) = k0 (1 + beta (T - T0)): with the
// Kirchhoff transform Phi = integral k / k0 dT the steady problem is linear, so
// T - T0 = (sqrt(1 + 2 beta Phi) - 1) / beta, Phi = q (R^2 - r^2) / (6 k0).
struct KirchhoffResult {
    double centre_err = 0;  // (center_T - exact centre) / exact centre rise
    double cells_err = 0;   // center_T against the exact value at the 8 centre cells
    double l2 = 0, max = 0; // over all cells, / exact centre rise
    double balance = 0;     // |boundary + generated| / generated: steady
};

constexpr double kT0 = 300, kBeta = 1.5, kQ = 6, kK0 = 1, kR = 1;

double kirchhoff_exact(double r2) {
    const double phi = kQ * (kR * kR - r2) / (6 * kK0);
    return kT0 + (std::sqrt(1 + 2 * kBeta * phi) - 1) / kBeta;
}

KirchhoffResult kirchhoff_sphere(int n, double t_end) {
    const Material mat{kK0, 1, 1};
    auto s = make_solver({kR, kR, kR, 2}, n, mat,
                         Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(kT0)}}));
    // k = k0 (1 + beta (T - T0)) up to T0 + 1 (the centre is at T0 + 2/3: k from 1 to 2).
    s->set_properties(tables_of({kT0, kT0 + 1}, {kK0, kK0 * (1 + kBeta)}, {}, {}));
    HeatGeneration g;
    g.q_vol = kQ;
    s->set_generation(g);
    // Start from the exact field: only the O(h^2) difference to the grid's steady state decays.
    s->set_field([](const Vec3& x) { return kirchhoff_exact(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); });
    EXPECT_TRUE(s->advance(t_end, "rkl2").ok) << s->last_advance().message;
    const double rise = kirchhoff_exact(0) - kT0;
    KirchhoffResult out;
    const Stats st = s->stats();
    out.centre_err = (st.center_T - kirchhoff_exact(0)) / rise;
    double centre_exact = 0, sq = 0, total = 0;
    const std::vector<double>& vol = s->metric().volume();
    for (std::size_t c = 0; c < s->cells(); ++c) {
        const Vec3 x = s->cell_position(c);
        const double exact = kirchhoff_exact(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        const double e = s->value(c) - exact;
        sq += vol[c] * e * e;
        total += vol[c];
        out.max = std::max(out.max, std::fabs(e) / rise);
    }
    for (int i = n / 2 - 1; i <= n / 2; ++i)
        for (int j = n / 2 - 1; j <= n / 2; ++j)
            for (int k = n / 2 - 1; k <= n / 2; ++k) {
                const Vec3 x = s->cell_position(cell_index(n, i, j, k));
                centre_exact += kirchhoff_exact(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / 8;
            }
    out.cells_err = (st.center_T - centre_exact) / rise;
    out.l2 = std::sqrt(sq / total) / rise;
    const double generated = s->generated_rate();
    out.balance = std::fabs(st.heat_rate_W + generated) / generated;
    return out;
}

TEST(Properties, KirchhoffSphereIsWithinOnePercentAtGrid16) {
    // 0.3 diffusion times R^2 / alpha(T0): the slowest decay, exp(-pi^2 alpha t / R^2) with alpha
    // from alpha(T0) to 2 alpha(T0), leaves ~1e-2 of the starting O(h^2) difference.
    const KirchhoffResult r8 = kirchhoff_sphere(8, 0.3), r16 = kirchhoff_sphere(16, 0.3);
    const double order = std::log2(r8.l2 / r16.l2);
    std::printf("Kirchhoff sphere (k from k0 to 2 k0): centre error grid 8 %+.3e, 16 %+.3e; against the exact "
                "value at the 8 centre cells %+.3e, %+.3e; L2 %.3e, %.3e (order %.2f); max %.3e, %.3e; "
                "steady balance %.1e, %.1e\n",
                r8.centre_err, r16.centre_err, r8.cells_err, r16.cells_err, r8.l2, r16.l2, order, r8.max, r16.max,
                r8.balance, r16.balance);
    RecordProperty("centre_err_16", std::to_string(r16.centre_err));
    RecordProperty("order", std::to_string(order));
    EXPECT_LE(std::fabs(r16.centre_err), 1e-2);
    EXPECT_LT(std::fabs(r16.centre_err), std::fabs(r8.centre_err));
    EXPECT_GE(order, 1.8);
    EXPECT_LE(r16.balance, 1e-3);
}

}  // namespace
}  // namespace ibd
