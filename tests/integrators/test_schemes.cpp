// Scheme table, ledger consistency, sweep counts and clear errors for every scheme.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "helpers.hpp"
#include "ibd/schemes.hpp"

namespace ibd {
namespace {

const std::vector<std::string> kSchemes = {"euler",       "rkl2",   "implicit",
                                           "implicit-be", "trbdf2", "auto"};

TEST(Schemes, TableListsEveryScheme) {
    for (const std::string& name : kSchemes) EXPECT_NE(find_scheme(name), nullptr) << name;
    EXPECT_EQ(find_scheme("nope"), nullptr);
    EXPECT_EQ(scheme_names(), "euler|rkl2|implicit|implicit-be|trbdf2|auto");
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

INSTANTIATE_TEST_SUITE_P(
    AllSchemes, Ledger,
    ::testing::Combine(::testing::ValuesIn(kSchemes),
                       ::testing::Values(Bc::Adiabatic, Bc::Dirichlet, Bc::Robin, Bc::FluxAndSource),
                       ::testing::Values(Precision::Double, Precision::Float)));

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
    const std::string mid = s->advance(0.005, "auto").message;
    EXPECT_TRUE(mid == "auto: rkl2" || mid == "auto: trbdf2") << mid;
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

INSTANTIATE_TEST_SUITE_P(AllSchemes, ClearErrors, ::testing::ValuesIn(kSchemes));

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
