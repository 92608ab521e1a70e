// Extreme shapes, grids, materials, sizes and steps. Every case must give a finite field inside
// the range of its data (initial field, boundary values) up to the scheme's documented
// excursion (SchemeEntry::excursion, docs/integrators.md "Boundedness"), or stop with a clear
// error; none may report ok with values outside that envelope.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "ibd_test.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

// The documented excursion of a scheme, as a fraction of the data range.
double excursion(const std::string& scheme) { return find_scheme(scheme)->excursion; }

struct Case {
    double m;
    Vec3 axes;     // a:b:c, scaled so the largest semi-axis is `size`
    int grid;
    double k;      // W/(m K)
    double size;   // m
    double factor; // requested dt / explicit bound
    std::string scheme;
    int steps;
};

std::string name(const Case& c) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "m%g_%gx%gx%g_n%d_k%g_L%g_f%g_%s", c.m, c.axes[0], c.axes[1],
                  c.axes[2], c.grid, c.k, c.size, c.factor, c.scheme.c_str());
    std::string s = buf;
    for (char& ch : s)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return s;
}

void PrintTo(const Case& c, std::ostream* os) { *os << name(c); }

class Extreme : public ::testing::TestWithParam<Case> {};

// Init 1, Dirichlet 0 everywhere: data range [0, 1].
TEST_P(Extreme, FiniteAndBounded) {
    const Case& c = GetParam();
    const double l = std::max({c.axes[0], c.axes[1], c.axes[2]});
    const Shape shape{c.axes[0] / l * c.size, c.axes[1] / l * c.size, c.axes[2] / l * c.size, c.m};
    auto s = make_solver(shape, c.grid, Material{c.k, 2500, 900}, test::dirichlet_all(c.grid, 0));
    s->fill(1);
    const double dt = c.factor * s->stable_dt();
    AdvanceResult r;
    for (int i = 0; i < c.steps; ++i) {
        r = s->advance(dt, c.scheme);
        ASSERT_TRUE(r.ok) << r.message;
    }
    const Stats st = s->stats();
    ASSERT_TRUE(std::isfinite(st.min_T) && std::isfinite(st.max_T) && std::isfinite(st.energy_J));
    const double exc = std::max({0.0, st.max_T - 1.0, -st.min_T});
    std::printf("%-60s min %.3e max %.6f excursion %.2e drift %.1e sweeps %ld\n", name(c).c_str(),
                st.min_T, st.max_T, exc, s->energy_rel_drift(), r.sweeps);
    EXPECT_LE(exc, excursion(c.scheme));
    EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-11);
}

std::vector<Case> shape_cases() {
    std::vector<Case> out;
    for (double m : {2.0, 2.5, 8.0, 20.0, 50.0})
        for (Vec3 axes : {Vec3{10, 1, 1}, Vec3{1, 1, 0.1}})
            for (const char* scheme : {"rkl2", "implicit", "implicit-be", "trbdf2", "auto"})
                for (double f : {1e-9, 1.0, 1e3}) out.push_back({m, axes, 8, 1.0, 1e-3, f, scheme, 3});
    for (double m : {2.0, 50.0})  // forward Euler sub-cycles: 1e3 x the bound is 1000+ steps
        for (Vec3 axes : {Vec3{10, 1, 1}, Vec3{1, 1, 0.1}})
            for (const char* scheme : {"euler", "euler-fct"})
                out.push_back({m, axes, 8, 1.0, 1e-3, 1e3, scheme, 1});
    return out;
}

std::vector<Case> material_cases() {
    std::vector<Case> out;
    for (double k : {1e-3, 1e3})
        for (double size : {1e-5, 0.1})
            for (const char* scheme : {"euler", "euler-fct", "rkl2", "implicit", "implicit-be", "trbdf2", "auto"})
                for (double f : {1e-9, 1e3}) {
                    if (std::string(scheme).rfind("euler", 0) == 0 && f > 1) continue;  // covered above
                    out.push_back({2.0, {1, 1, 1}, 8, k, size, f, scheme, 2});
                    out.push_back({50.0, {1, 1, 0.1}, 8, k, size, f, scheme, 2});
                }
    return out;
}

std::vector<Case> grid_cases() {  // cheap: a few steps of rkl2 / implicit-be on grids 16..64
    std::vector<Case> out;
    for (int n : {16, 32, 64})
        for (const char* scheme : {"rkl2", "implicit-be"})
            out.push_back({20.0, {10, 1, 1}, n, 1.0, 1e-2, 1e3, scheme, 1});
    out.push_back({2.0, {1, 1, 1}, 64, 1.0, 1e-2, 1e-9, "rkl2", 1});
    return out;
}

auto case_name = [](const ::testing::TestParamInfo<Case>& info) { return name(info.param); };

INSTANTIATE_TEST_SUITE_P(Shapes, Extreme, ::testing::ValuesIn(shape_cases()), case_name);
INSTANTIATE_TEST_SUITE_P(Materials, Extreme, ::testing::ValuesIn(material_cases()), case_name);
INSTANTIATE_TEST_SUITE_P(Grids, Extreme, ::testing::ValuesIn(grid_cases()), case_name);

// ---------------------------------------------------------------- a tenth of the diffusion time

// The elongated 10:1:1 body and the 1:1:0.1 plate (semi-axes 10,1,1 and 10,10,1, m = 2, smallest
// semi-axis 1, k = rho = c_p = 1: diffusion time 1 s) from 0 K with +x held at 1 K, the other
// faces adiabatic; ten steps of dt = 0.1 s. Data range [0, 1]. Every scheme either stays inside
// [0 - e, 1 + e] (e its documented excursion) after every step, or stops with an error (a step
// that would need more than kMaxSweeps sweeps is refused; a divergence is caught): never ok
// with a value outside. Grid 48 runs the same cases (skipped in ctest, a minute or two each):
// tests/integrators/run_extremes48.sh.
struct DiffusionCase {
    Vec3 axes;
    int grid;
    std::string scheme;
};

void PrintTo(const DiffusionCase& c, std::ostream* os) {
    *os << c.axes[0] << "x" << c.axes[1] << "x" << c.axes[2] << " grid " << c.grid << " " << c.scheme;
}

constexpr long kMaxSweeps = 5000;  // per step: euler, euler-fct (and rkl2 beyond grid 16) refuse

std::string diffusion_name(const ::testing::TestParamInfo<DiffusionCase>& info) {
    char buf[100];
    std::snprintf(buf, sizeof buf, "%gx%gx%g_n%d_%s", info.param.axes[0], info.param.axes[1],
                  info.param.axes[2], info.param.grid, info.param.scheme.c_str());
    std::string s = buf;
    for (char& ch : s)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return s;
}

void bounded_or_stopped(const DiffusionCase& c) {
    const Shape shape{c.axes[0], c.axes[1], c.axes[2], 2};
    const Boundary b = Boundary::from_rules(
        c.grid, {{PatchSelector::PlusX, PatchBc::dirichlet(1)}, {PatchSelector::Rest, PatchBc::neumann(0)}});
    auto s = make_solver(shape, c.grid, Material{1, 1, 1}, b);
    s->set_max_sweeps(kMaxSweeps);
    s->fill(0);
    const double e = excursion(c.scheme);
    double worst = 0;
    for (int step = 0; step < 10; ++step) {
        const AdvanceResult r = s->advance(0.1, c.scheme);
        if (!r.ok) {  // stopped: the message must say why (refused step or divergence)
            std::printf("%s: stopped at step %d: %s\n", c.scheme.c_str(), step, r.message.c_str());
            EXPECT_FALSE(r.message.empty());
            EXPECT_TRUE(r.message.find("sweeps") != std::string::npos ||
                        r.message.find("diverges") != std::string::npos)
                << r.message;
            return;
        }
        const Stats st = s->stats();
        ASSERT_TRUE(std::isfinite(st.min_T) && std::isfinite(st.max_T));
        worst = std::max({worst, st.max_T - 1.0, -st.min_T});
        ASSERT_GE(st.min_T, -e) << "step " << step;
        ASSERT_LE(st.max_T, 1.0 + e) << "step " << step;
        EXPECT_LE(std::fabs(s->energy_rel_drift()), 1e-11);
    }
    std::printf("%s grid %d: 10 steps, worst excursion %.3e (documented %.3g)\n", c.scheme.c_str(),
                c.grid, worst, e);
}

std::vector<DiffusionCase> diffusion_cases(std::initializer_list<int> grids) {
    std::vector<DiffusionCase> out;
    for (int n : grids)
        for (Vec3 axes : {Vec3{10, 1, 1}, Vec3{10, 10, 1}})
            for (const SchemeEntry& e : scheme_table()) out.push_back({axes, n, e.name});
    return out;
}

class TenthDiffusionTime : public ::testing::TestWithParam<DiffusionCase> {};
TEST_P(TenthDiffusionTime, BoundedOrStopped) { bounded_or_stopped(GetParam()); }
INSTANTIATE_TEST_SUITE_P(Grids16And32, TenthDiffusionTime,
                         ::testing::ValuesIn(diffusion_cases({16, 32})), diffusion_name);

// Grid 48: one to two minutes per implicit case, so skipped unless IBD_EXTREMES48 is set.
class TenthDiffusionTime48 : public ::testing::TestWithParam<DiffusionCase> {};
TEST_P(TenthDiffusionTime48, BoundedOrStopped) {
    if (!std::getenv("IBD_EXTREMES48")) GTEST_SKIP() << "tests/integrators/run_extremes48.sh runs it";
    bounded_or_stopped(GetParam());
}
INSTANTIATE_TEST_SUITE_P(Grid48, TenthDiffusionTime48, ::testing::ValuesIn(diffusion_cases({48})),
                         diffusion_name);

}  // namespace
}  // namespace ibd
