// Item 3 of issue 5: extreme shapes, grids, materials, sizes and steps. Every case must give a
// finite field inside the initial/boundary range [0, 1] up to the scheme's documented bound
// (docs/integrators.md), or a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "helpers.hpp"

namespace ibd {
namespace {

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

// Documented bound on the excursion outside [0, 1] (relative to the range 1), measured over
// these cases with a margin (docs/integrators.md, "Boundedness").
double bound(const std::string& scheme) {
    if (scheme == "implicit-be") return 1e-9;  // measured bounded in every case
    if (scheme == "euler-fct") return 1e-9;    // discrete maximum principle by construction
    if (scheme == "euler") return 3e-3;        // convex only where the stencil weights are >= 0
    if (scheme == "trbdf2" || scheme == "auto") return 0.02;
    if (scheme == "rkl2") return 0.2;
    return 1.0;                                // implicit (Crank-Nicolson): stiff modes undamped
}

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
    const double excursion = std::max({0.0, st.max_T - 1.0, -st.min_T});
    std::printf("%-60s min %.3e max %.6f excursion %.2e drift %.1e sweeps %ld\n", name(c).c_str(),
                st.min_T, st.max_T, excursion, s->energy_rel_drift(), r.sweeps);
    EXPECT_LE(excursion, bound(c.scheme));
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

}  // namespace
}  // namespace ibd
