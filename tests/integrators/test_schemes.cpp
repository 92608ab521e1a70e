// Scheme table, ledger consistency, sweep counts and clear errors for every scheme.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "helpers.hpp"
#include "ibd/operator.hpp"
#include "ibd/schemes.hpp"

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
    // one kernel sweep + 2 products per BiCGSTAB iteration + the final true-residual product
    EXPECT_EQ(cn.sweeps, 1 + 2 * cn.linear_iterations + 1);
    const AdvanceResult tr = s->advance(0.01, "trbdf2");
    EXPECT_EQ(tr.sweeps, 2 * 2 + 2 * tr.linear_iterations);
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
    // In between: rkl2 while it needs <= 50 stages (30 dt_FE: 11 stages), TR-BDF2 beyond
    // (grid 16, 1000 dt_FE = 2.3e-3 s: 63 stages, z^2/12 = 4.4e-5).
    EXPECT_EQ(s->advance(30 * s->stable_dt(), "auto").message, "auto: rkl2");
    auto fine = make_solver(Shape{1, 1, 1, 2}, 16, Material{}, test::dirichlet_all(16, 0));
    fine->fill(1);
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
