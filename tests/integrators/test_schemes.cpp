// Scheme table, ledger consistency, sweep counts and clear errors for every scheme.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "ibd_test.hpp"
#include "ibd/operator.hpp"
#include "ibd/schemes.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

const std::vector<std::string> kSchemes = {"euler",       "rkl2",   "implicit",
                                           "implicit-be", "trbdf2", "auto"};

TEST(Schemes, TableListsEveryScheme) {
    for (const std::string& name : kSchemes) EXPECT_NE(find_scheme(name), nullptr) << name;
    EXPECT_EQ(find_scheme("nope"), nullptr);
    for (const std::string& name : kSchemes)
        EXPECT_NE(("|" + scheme_names() + "|").find("|" + name + "|"), std::string::npos) << name;
}

TEST(Schemes, Rkl2StageCountCoversTheStep) {
    // (s^2 + s - 2) / 4 >= ratio, and s - 1 stages would not do.
    for (double ratio : {0.3, 1.0, 1.01, 2.5, 10.0, 1e3, 1e5}) {
        const int s = schemes::rkl2_stages(ratio);
        EXPECT_GE((s * s + s - 2.0) / 4.0, ratio);
        if (s > 2) EXPECT_LT(((s - 1.0) * (s - 1.0) + (s - 1.0) - 2.0) / 4.0, ratio);
    }
}

// Boundary cases for the ledger: adiabatic, Dirichlet, Robin, Neumann flux + point source.
enum class Bc { Adiabatic, Dirichlet, Robin, FluxAndSource };

std::unique_ptr<ParticleSolver> ledger_case(Bc bc, Precision p) {
    const int n = 8;
    Boundary b = Boundary::adiabatic(n);
    if (bc == Bc::Dirichlet) b = test::dirichlet_all(n, 300.0);
    if (bc == Bc::Robin) b = Boundary::from_rules(n, {{PatchSelector::All, PatchBc::robin(50, 280)}});
    if (bc == Bc::FluxAndSource)
        b = Boundary::from_rules(n, {{PatchSelector::PlusX, PatchBc::neumann(2e3)},
                                     {PatchSelector::Corners, PatchBc::dirichlet(310)}});
    auto s = make_solver(Shape{2e-3, 1e-3, 1e-3, 4}, n, Material{2.0, 3000, 800}, b, p);
    if (bc == Bc::FluxAndSource) s->set_sources({{100, 0.05}, {300, -0.02}});
    s->set_field([](const Vec3& x) { return 350.0 + 2e4 * x[0] - 1e4 * x[1] * x[2] / 1e-3; });
    return s;
}

class Ledger : public ::testing::TestWithParam<std::tuple<std::string, Bc, Precision>> {};

TEST_P(Ledger, EnergyBalanceHoldsToRoundOff) {
    const auto [scheme, bc, precision] = GetParam();
    auto s = ledger_case(bc, precision);
    const double dt = 30.0 * s->stable_dt();
    AdvanceResult r;
    ASSERT_TRUE(test::run(*s, scheme, 8 * dt, 8, &r)) << r.message;
    EXPECT_GT(r.sweeps, 0);
    if (scheme == "implicit" || scheme == "implicit-be" || scheme == "trbdf2") {
        EXPECT_GT(r.linear_iterations, 0);
        EXPECT_LE(r.linear_rel_residual, 1e-9);
    }
    const double tol = precision == Precision::Double ? 1e-12 : 2e-6;
    EXPECT_LE(std::fabs(s->energy_rel_drift()), tol)
        << scheme << " drift " << s->energy_rel_drift();
    if (bc != Bc::Adiabatic) EXPECT_GT(std::fabs(s->ledger().boundary_J + s->ledger().source_J), 0);
}

std::string ledger_name(const ::testing::TestParamInfo<Ledger::ParamType>& info) {
    static const char* bc[] = {"adiabatic", "dirichlet", "robin", "flux_source"};
    std::string n = std::get<0>(info.param) + "_" + bc[int(std::get<1>(info.param))] +
                    (std::get<2>(info.param) == Precision::Double ? "_double" : "_float");
    for (char& ch : n)
        if (ch == '-') ch = '_';
    return n;
}

INSTANTIATE_TEST_SUITE_P(
    AllSchemes, Ledger,
    ::testing::Combine(::testing::ValuesIn(kSchemes),
                       ::testing::Values(Bc::Adiabatic, Bc::Dirichlet, Bc::Robin, Bc::FluxAndSource),
                       ::testing::Values(Precision::Double, Precision::Float)),
    ledger_name);

TEST(Schemes, ImplicitSweepsAreMatrixVectorProducts) {
    auto s = make_solver(Shape{1, 1, 1, 2}, 8, Material{}, test::dirichlet_all(8, 0));
    s->fill(1);
    const AdvanceResult cn = s->advance(0.01, "implicit");
    ASSERT_TRUE(cn.ok);
    EXPECT_EQ(cn.substeps, 1);
    // one kernel sweep + at most 2 products per BiCGSTAB iteration (1 when it converges at the
    // half step) + the final true-residual product
    EXPECT_LE(cn.sweeps, 1 + 2 * cn.linear_iterations + 1);
    EXPECT_GE(cn.sweeps, 1 + cn.linear_iterations + 1);
    EXPECT_EQ(cn.linear_recoveries, 0) << cn.message;
    const AdvanceResult tr = s->advance(0.01, "trbdf2");
    EXPECT_LE(tr.sweeps, 2 * 2 + 2 * tr.linear_iterations);
    EXPECT_GE(tr.sweeps, 2 * 2 + tr.linear_iterations);
    const double ratio = 0.01 / s->stable_dt();
    const AdvanceResult rk = s->advance(0.01, "rkl2");
    EXPECT_EQ(rk.sweeps, schemes::rkl2_stages(ratio));
}

TEST(Schemes, AutoFollowsItsRule) {
    auto s = make_solver(Shape{1, 1, 1, 2}, 8, Material{}, test::dirichlet_all(8, 0));
    s->fill(1);
    EXPECT_EQ(s->advance(0.5 * s->stable_dt() * 0.5, "auto").message, "auto: euler");
    // z = pi^2 dt: z^2/12 <= 1e-3 needs dt <= 0.011; a larger step goes to backward Euler.
    EXPECT_EQ(s->advance(0.05, "auto").message, "auto: implicit-be");
    // In between: rkl2 while one super-step of <= 32 stages covers dt (30 dt_FE: 11 stages;
    // 263 dt_FE: 32), TR-BDF2 beyond (grid 16, 1000 dt_FE = 2.3e-3 s: 63 stages, z^2/12 = 4.4e-5).
    EXPECT_EQ(s->advance(30 * s->stable_dt(), "auto").message, "auto: rkl2");
    auto fine = make_solver(Shape{1, 1, 1, 2}, 16, Material{}, test::dirichlet_all(16, 0));
    fine->fill(1);
    EXPECT_EQ(fine->advance(263 * fine->stable_dt(), "auto").message, "auto: rkl2");
    EXPECT_EQ(fine->advance(264 * fine->stable_dt(), "auto").message, "auto: trbdf2");
    EXPECT_EQ(fine->advance(1000 * fine->stable_dt(), "auto").message, "auto: trbdf2");
}

// The fix advances particles in an OpenMP loop: the shared matrix/ILUT cache and the scratch
// arrays must give the serial answer bit for bit.
TEST(Schemes, ParallelParticlesMatchSerial) {
    auto make = [](int p) {
        auto s = make_solver(Shape{1e-3, 1e-3 * (1 + p % 2), 1e-3, 4}, 8, Material{1, 1000, 1000},
                             test::dirichlet_all(8, 300.0 + p));
        s->fill(350);
        return s;
    };
    for (const std::string scheme : {"rkl2", "implicit", "implicit-be", "trbdf2"}) {
        std::vector<std::unique_ptr<ParticleSolver>> ps;
        std::vector<std::vector<double>> serial;
        const double dt = 200 * make(0)->stable_dt();
        for (int p = 0; p < 6; ++p) {
            ps.push_back(make(p));
            auto q = make(p);
            for (int k = 0; k < 3; ++k) ASSERT_TRUE(q->advance(dt, scheme).ok);
            serial.push_back(test::field(*q));
        }
#pragma omp parallel for schedule(dynamic)
        for (int p = 0; p < 6; ++p)
            for (int k = 0; k < 3; ++k) ps[p]->advance(dt, scheme);
        for (int p = 0; p < 6; ++p)
            EXPECT_EQ(test::max_diff(test::field(*ps[p]), serial[p]), 0.0) << scheme << " " << p;
    }
}

// The Gershgorin step the explicit schemes (and RKL2's stage count) rely on must not exceed
// the true forward-Euler limit 2 / |lambda_max(M^-1 A)| (power iteration), and should not be far
// below it (docs/integrators.md, stiffness table: 0.75-0.95).
TEST(Schemes, GershgorinStepIsSafeAndTight) {
    for (double m : {2.0, 20.0}) {
        const int n = 8;
        auto s = make_solver(Shape{1, 1, 1, m}, n, Material{}, test::dirichlet_all(n, 0));
        const std::vector<double> patch = s->boundary().packed<double>();
        const SparseOperator a =
            assemble(make_view<double>(s->metric(), *s->boundary().map, patch.data(), 1.0, 1.0));
        const std::vector<double>& inv_vol = s->metric().inv_volume<double>();
        std::vector<double> x(a.rows), y(a.rows);
        for (int i = 0; i < a.rows; ++i) x[i] = std::sin(1.0 + 7.3 * i);
        double lambda = 0;
        for (int it = 0; it < 5000; ++it) {
            a.multiply(x.data(), y.data());
            double xy = 0, xx = 0, yy = 0;
            for (int i = 0; i < a.rows; ++i) {
                y[i] *= inv_vol[i];
                xy += x[i] * y[i];
                xx += x[i] * x[i];
                yy += y[i] * y[i];
            }
            lambda = xy / xx;
            for (int i = 0; i < a.rows; ++i) x[i] = y[i] / std::sqrt(yy);
        }
        const double ratio = s->stable_dt() / (2.0 / std::fabs(lambda));
        EXPECT_LE(ratio, 1.0 + 1e-9) << "m = " << m;
        EXPECT_GE(ratio, 0.7) << "m = " << m;
    }
}

// RKL2 splits a long step into super-steps of at most kRkl2StableStages stages: past that its
// stability region no longer holds the complex spectrum of skewed grids (docs/integrators.md).
TEST(Schemes, Rkl2SuperStepsStayWithinTheStableStageCount) {
    auto s = make_solver(Shape{10, 1, 1, 2}, 8, Material{}, test::dirichlet_all(8, 0));
    s->fill(1);
    const double ratio = 1e4;  // one super-step would need 199 stages
    const AdvanceResult r = s->advance(ratio * s->stable_dt(), "rkl2");
    ASSERT_TRUE(r.ok) << r.message;
    const double per_step = (32.0 * 32 + 32 - 2) / 4;
    EXPECT_EQ(r.substeps, static_cast<long>(std::ceil(ratio / per_step)));
    EXPECT_LE(r.sweeps, r.substeps * schemes::kRkl2StableStages);
}

// A step that needs more sweeps than the limit is refused before any work, with the number, and
// the count is computed so that it cannot overflow (dt = 1e20 s).
TEST(Schemes, StepsNeedingTooManySweepsAreRefused) {
    for (const char* scheme : {"euler", "euler-fct", "rkl2"}) {
        auto s = make_solver(Shape{1, 1, 1, 2}, 8, Material{}, test::dirichlet_all(8, 0));
        s->fill(1);
        for (double dt : {1e20, 1e300}) {
            const AdvanceResult r = s->advance(dt, scheme);
            EXPECT_FALSE(r.ok) << scheme;
            EXPECT_NE(r.message.find("more than the limit of 10000000"), std::string::npos) << r.message;
            EXPECT_EQ(r.sweeps, 0);
        }
        s->set_max_sweeps(10);
        const AdvanceResult r = s->advance(1000 * s->stable_dt(), scheme);
        EXPECT_FALSE(r.ok) << scheme;
        EXPECT_NE(r.message.find("sweeps"), std::string::npos) << r.message;
        for (std::size_t c = 0; c < s->cells(); ++c) ASSERT_EQ(s->value(c), 1.0);
    }
}

// The envelope check itself: a value outside the data range widened by the excursion stops the
// scheme with the cell, the sub-step and the scheme's name, while it is still finite.
TEST(Guard, ValueOutsideTheEnvelopeIsCaughtWhileFinite) {
    std::vector<double> field = {0.0, 0.5, 1.0, 4.7e51};
    Stepper<double> st;
    st.t = field.data();
    st.cells = field.size();
    st.scheme = "rkl2";
    st.allowed_lo = -0.2;
    st.allowed_hi = 1.2;
    AdvanceResult res;
    EXPECT_FALSE(schemes::check_finite(st, 7, res));
    EXPECT_EQ(res.bad_cell, 3);
    EXPECT_EQ(res.bad_substep, 7);
    EXPECT_NE(res.message.find("rkl2"), std::string::npos) << res.message;
    EXPECT_NE(res.message.find("diverges"), std::string::npos) << res.message;
    field[3] = 1.1;
    AdvanceResult fine;
    EXPECT_TRUE(schemes::check_finite(st, 7, fine));
}

// A field whose ledger does not match it (restart data written by another run, say) is caught.
TEST(Guard, EnergyOffItsLedgerIsCaught) {
    auto s = make_solver(Shape{1, 1, 1, 2}, 8, Material{}, test::dirichlet_all(8, 0));
    s->fill(1);
    std::vector<double> state(s->state_size());
    s->pack(state.data());
    state[s->cells()] *= 2;  // initial_J doubled
    s->unpack(state.data());
    for (const std::string& scheme : kSchemes) {
        const AdvanceResult r = s->advance(3 * s->stable_dt(), scheme);
        EXPECT_FALSE(r.ok) << scheme;
        EXPECT_NE(r.message.find("energy off its ledger"), std::string::npos) << r.message;
    }
}

// The main deck's contact heat: a uniform field whose only right-hand side is one point source
// in a boundary cell. The textbook shadow residual r^_0 = rhs is then a single non-zero, rho =
// r^_0 . r goes to round-off within a few iterations, and the former BiCGSTAB (absolute
// breakdown test 1e-30 |r^_0|^2) divided by it and ended in NaN: these are cells where it did
// (a 0.65 mm particle, k = 50, rho c_p = 5.07e5, the deck's thermal steps 2e-4 s / 1e-3 s;
// over all 1352 boundary cells of grid 16 it failed for 3-7 cells per shape and scheme). Every
// implicit scheme must now converge there, with the ledger closed.
TEST(Implicit, OnePointSourceOnAUniformFieldConverges) {
    struct Hit {
        int grid;
        double m;
        const char* scheme;
        double watts, dt;
        std::size_t cell;
    };
    const Hit hits[] = {{16, 8, "implicit-be", 1e-16, 2e-4, 2831}, {16, 8, "implicit-be", 1e-16, 2e-4, 4031},
                        {16, 2, "implicit-be", 1e-16, 2e-4, 3591}, {16, 2, "implicit-be", 1e-16, 2e-4, 3851},
                        {16, 4, "implicit-be", 1e-16, 2e-4, 509},  {16, 4, "implicit-be", 1e-16, 2e-4, 779},
                        {16, 8, "implicit", 1e-3, 1e-3, 11},       {16, 8, "implicit", 1e-3, 1e-3, 1805},
                        {16, 8, "trbdf2", 1e-3, 1e-3, 3344},       {16, 8, "trbdf2", 1e-3, 1e-3, 4031},
                        {12, 8, "implicit-be", 1e-16, 2e-4, 1717}};
    for (const Hit& h : hits) {
        const Shape shape{0.65e-3, 0.65e-3, 0.65e-3, h.m};
        const double rho = 2500 * (4.0 / 3.0 * M_PI * 1e-9) / shape.volume();
        auto s = make_solver(shape, h.grid, Material{50, rho, 100}, Boundary::adiabatic(h.grid));
        s->fill(300);
        s->set_sources({{h.cell, h.watts}});
        const AdvanceResult r = s->advance(h.dt, h.scheme);
        ASSERT_TRUE(r.ok) << h.scheme << " m " << h.m << " cell " << h.cell << ": " << r.message;
        EXPECT_LE(r.linear_rel_residual, 1e-7);
        EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-12);
    }
}

class ClearErrors : public ::testing::TestWithParam<std::string> {};

TEST_P(ClearErrors, NonFiniteFieldIsReportedWithCell) {
    auto s = make_solver(Shape{1, 1, 1, 2}, 8, Material{}, test::dirichlet_all(8, 0));
    s->set_field([](const Vec3& x) {
        return (x[0] > 0.3 && x[1] > 0.3 && x[2] > 0.3) ? std::numeric_limits<double>::quiet_NaN()
                                                        : 1.0;
    });
    const AdvanceResult r = s->advance(3 * s->stable_dt(), GetParam());
    EXPECT_FALSE(r.ok);
    EXPECT_GE(r.bad_cell, 0);
    EXPECT_NE(r.message.find("non-finite"), std::string::npos) << r.message;
}

TEST_P(ClearErrors, BadStepIsRejectedWithoutTouchingTheField) {
    auto s = make_solver(Shape{1, 1, 1, 2}, 8, Material{}, test::dirichlet_all(8, 0));
    s->fill(1);
    for (double dt : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                      std::numeric_limits<double>::infinity()}) {
        const AdvanceResult r = s->advance(dt, GetParam());
        EXPECT_FALSE(r.ok);
        EXPECT_NE(r.message.find("must be finite and > 0"), std::string::npos) << r.message;
    }
    for (std::size_t c = 0; c < s->cells(); ++c) ASSERT_EQ(s->value(c), 1.0);
}

INSTANTIATE_TEST_SUITE_P(AllSchemes, ClearErrors, ::testing::ValuesIn(kSchemes),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& ch : n)
                                 if (ch == '-') ch = '_';
                             return n;
                         });

TEST(Schemes, InvalidInputsThrowClearErrors) {
    EXPECT_THROW(make_solver(Shape{1, 1, 1, 1.5}, 8, Material{}, Boundary::adiabatic(8)),
                 std::invalid_argument);
    EXPECT_THROW(make_solver(Shape{1, 1, 1, 2}, 8, Material{0, 1, 1}, Boundary::adiabatic(8)),
                 std::invalid_argument);
    EXPECT_THROW(make_solver(Shape{1, 1, 1, 2}, 8, Material{1, 1, 1}, Boundary::adiabatic(16)),
                 std::invalid_argument);
    auto s = make_solver(Shape{1, 1, 1, 2}, 8, Material{}, Boundary::adiabatic(8));
    EXPECT_THROW(s->advance(1e-3, "nope"), std::invalid_argument);
}

}  // namespace
}  // namespace ibd
