// The per-step error estimate of fix ibd/superquadric's `error_estimate` (ibd/error_estimate.hpp)
// against the true errors of the same step (docs/accuracy.md, "The estimate inside the fix"):
// the sphere against its series solution, the m = 4, 1:1:0.5 body against a grid three times
// finer (Richardson), grids 8, 12, 16 and thermal steps 0.1x, 1x and 10x the explicit bound,
// scheme auto (the fix's default). Errors are volume-weighted RMS over the particle, in K.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "ibd/error_estimate.hpp"
#include "ibd/reference.hpp"
#include "ibd/solver.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

Boundary cold_surface(int n) { return Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(0)}}); }

double radius(const Vec3& x) { return std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

// The field after advancing a copy by dt in `pieces` equal calls of `scheme`.
std::vector<double> stepped(const ParticleSolver& s, double dt, const std::string& scheme, long pieces) {
    auto c = copy_solver(s);
    for (long k = 0; k < pieces; ++k) EXPECT_TRUE(c->advance(dt / pieces, scheme).ok);
    return field_of(*c);
}

// The time-exact step on the particle's own grid: TR-BDF2 on 32 and 64 pieces, extrapolated.
std::vector<double> time_exact(const ParticleSolver& s, double dt) {
    const std::vector<double> a = stepped(s, dt, "trbdf2", 32), b = stepped(s, dt, "trbdf2", 64);
    std::vector<double> r(a.size());
    for (std::size_t c = 0; c < a.size(); ++c) r[c] = b[c] + (b[c] - a[c]) / 3;
    return r;
}

// Volume-weighted root mean square of d (the norm of ibd/error_estimate.hpp).
double rms(const std::vector<double>& d, const std::vector<double>& volume) {
    double sum = 0, total = 0;
    for (std::size_t c = 0; c < d.size(); ++c) {
        sum += volume[c] * d[c] * d[c];
        total += volume[c];
    }
    return std::sqrt(sum / total);
}

double rms_diff(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& volume) {
    std::vector<double> d(a.size());
    for (std::size_t c = 0; c < a.size(); ++c) d[c] = a[c] - b[c];
    return rms(d, volume);
}

// Ratios estimate / truth of one step: time, grid (finer copy, the default) and grid (half
// copy), printed for docs/accuracy.md.
struct Ratios {
    double time = 0, grid = 0, grid_half = 0;
};

Ratios report(const char* what, int n, double factor, const StepErrors& est, const StepErrors& half,
              double true_time, double true_grid) {
    std::printf("%s grid %2d dt %5.1fx  scheme %-11s time est %.3e true %.3e (%.2f)  grid true %.3e  finer est %.3e (%.2f)"
                "  half est %.3e (%.2f)\n",
                what, n, factor, est.scheme.c_str(), est.time_K, true_time, est.time_K / true_time, true_grid,
                est.grid_K, est.grid_K / true_grid, half.grid_K, half.grid_K / true_grid);
    return {est.time_K / true_time, est.grid_K / true_grid, half.grid_K / true_grid};
}

// Both grid estimates of the step (the half copy only for comparison with the default).
std::pair<StepErrors, StepErrors> estimates(const ParticleSolver& s, double dt) {
    const StepErrors finer = estimate_step_errors(s, dt, Scheme::Auto, GridCopy::Finer);
    const StepErrors half = estimate_step_errors(s, dt, Scheme::Auto, GridCopy::Half);
    EXPECT_TRUE(finer.ok) << finer.message;
    EXPECT_TRUE(half.ok) << half.message;
    EXPECT_EQ(finer.time_K, half.time_K);
    return {finer, half};
}

constexpr double kFactors[] = {0.1, 1.0, 10.0};

// Unit sphere (k = rho = cp = 1) cooled from 1 with its surface at 0, state of the series at
// t0 = 0.02; the true grid error of the step is the time-exact increment minus the series'.
TEST(ErrorEstimate, SphereAgainstTheSeries) {
    const double t0 = 0.02;
    for (int n : {8, 12, 16}) {
        auto s = make_solver({1, 1, 1, 2}, n, {1, 1, 1}, cold_surface(n));
        s->set_field([&](const Vec3& x) { return reference::sphere_dirichlet(radius(x), t0, 1, 1); });
        for (double factor : kFactors) {
            const double dt = factor * s->stable_dt();
            const std::vector<double> before = field_of(*s);
            const auto [est, half] = estimates(*s, dt);
            EXPECT_EQ(field_of(*s), before);  // the particle itself is untouched
            const std::vector<double> exact_t = time_exact(*s, dt);
            const std::vector<double>& vol = s->metric().volume();
            const double true_time = rms_diff(stepped(*s, dt, "auto", 1), exact_t, vol);
            std::vector<double> grid_error(s->cells());
            for (std::size_t c = 0; c < s->cells(); ++c) {
                const double r = radius(s->cell_position(c));
                const double du = reference::sphere_dirichlet(r, t0 + dt, 1, 1) - reference::sphere_dirichlet(r, t0, 1, 1);
                grid_error[c] = exact_t[c] - before[c] - du;
            }
            const double true_grid = rms(grid_error, vol);
            const Ratios r = report("sphere", n, factor, est, half, true_time, true_grid);
            EXPECT_GE(r.time, 0.5);
            EXPECT_LE(r.time, 2.0);
            // Grid: the true error falls faster than order 2 from grid 8 to 16 (the state's
            // boundary layer), and both estimates read high there (docs/accuracy.md): finer copy
            // 1.2-1.4 at grid 8, 2.3-2.7 at 12 and 16; half copy within 2 to grid 12, 2.6 at 16.
            // Asserted as measured.
            EXPECT_GE(r.grid, 0.5);
            EXPECT_LE(r.grid, n >= 12 ? 3.0 : 2.0);
            EXPECT_GE(r.grid_half, 0.5);
            EXPECT_LE(r.grid_half, n >= 16 ? 3.0 : 2.0);
        }
    }
}

// m = 4, a:b:c = 1:1:0.5, surface at 0, from T = (1 - F)^3 (F the superquadric function: zero
// on the surface with zero Laplacian there, compatible with the boundary). The exact increment
// is taken from the grid 3N (whose cell 3i+1 has the centre of cell i of grid N), extrapolated
// with order 2: true error of grid N = (dT_N - dT_3N) 9/8.
void superquadric_case(int n) {
    const Shape shape{1, 1, 0.5, 4};
    auto start = [&](const Vec3& x) {
        const double f = std::pow(x[0], 4) + std::pow(x[1], 4) + std::pow(x[2] / 0.5, 4);
        return std::pow(std::max(0.0, 1 - f), 3);
    };
    {
        auto s = make_solver(shape, n, {1, 1, 1}, cold_surface(n));
        auto fine = make_solver(shape, 3 * n, {1, 1, 1}, cold_surface(3 * n));
        s->set_field(start);
        fine->set_field(start);
        for (double factor : kFactors) {
            const double dt = factor * s->stable_dt();
            const auto [est, half] = estimates(*s, dt);
            const std::vector<double> before = field_of(*s), exact_t = time_exact(*s, dt);
            const std::vector<double>& vol = s->metric().volume();
            const double true_time = rms_diff(stepped(*s, dt, "auto", 1), exact_t, vol);
            // Forward Euler at a quarter of its stable step is time-exact here to far below the grid error.
            const long pieces = 4 * static_cast<long>(std::ceil(dt / fine->stable_dt()));
            const std::vector<double> fine_before = field_of(*fine), fine_after = stepped(*fine, dt, "euler", pieces);
            std::vector<double> grid_error(s->cells());
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j)
                    for (int k = 0; k < n; ++k) {
                        const std::size_t c = (static_cast<std::size_t>(i) * n + j) * n + k;
                        const std::size_t f = (static_cast<std::size_t>(3 * i + 1) * 3 * n + 3 * j + 1) * 3 * n + 3 * k + 1;
                        const double d_coarse = exact_t[c] - before[c], d_fine = fine_after[f] - fine_before[f];
                        grid_error[c] = (d_coarse - d_fine) * 9 / 8;
                    }
            const double true_grid = rms(grid_error, vol);
            const Ratios r = report("m4", n, factor, est, half, true_time, true_grid);
            EXPECT_GE(r.time, 0.5);
            EXPECT_LE(r.time, 2.0);
            // Grid: the finer copy within 2 (1.35-1.77, grids 8 to 16); the half copy within 2 from
            // grid 16 on, grids 8 and 12 (half grids 4 and 6) read low by up to 7x
            // (docs/accuracy.md): asserted as measured.
            EXPECT_GE(r.grid, 0.5);
            EXPECT_LE(r.grid, 2.0);
            EXPECT_GE(r.grid_half, n >= 16 ? 0.5 : n >= 12 ? 0.3 : 0.12);
            EXPECT_LE(r.grid_half, 2.0);
        }
    }
}

TEST(ErrorEstimate, SuperquadricGrid8AgainstGrid24) { superquadric_case(8); }

// Grids 12 and 16 against 36 and 48 (about 2 minutes on two cores, longer than a ctest may take):
// test_error_estimate --gtest_also_run_disabled_tests --gtest_filter='*Grids12And16*'
TEST(ErrorEstimate, DISABLED_SuperquadricGrids12And16AgainstThreeTimesFiner) {
    superquadric_case(12);
    superquadric_case(16);
}

TEST(ErrorEstimate, RestrictionKeepsTheHeatOfTheFineCells) {
    auto s = make_solver({1, 1, 0.5, 4}, 8, {1, 1, 1}, cold_surface(8));
    s->set_field([](const Vec3& x) { return 300 + 10 * x[0] + x[1] * x[2]; });
    const std::vector<double> coarse = restrict_field(s->metric(), field_of(*s));
    ASSERT_EQ(coarse.size(), 64u);
    double fine_heat = 0, fine_vol = 0, coarse_weighted = 0;
    const std::vector<double>& vol = s->metric().volume();
    for (std::size_t c = 0; c < s->cells(); ++c) {
        fine_heat += vol[c] * s->value(c);
        fine_vol += vol[c];
    }
    // Each parent's volume is the sum of its children's.
    std::vector<double> parent_vol(64, 0.0);
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
            for (int k = 0; k < 8; ++k) parent_vol[((i / 2) * 4 + j / 2) * 4 + k / 2] += vol[(i * 8 + j) * 8 + k];
    for (std::size_t p = 0; p < 64; ++p) coarse_weighted += parent_vol[p] * coarse[p];
    EXPECT_NEAR(coarse_weighted / fine_vol, fine_heat / fine_vol, 1e-12);
}

// A solver at 1 everywhere, Robin (h 5, ambient 2) on every patch, with point sources: what the
// coarse and fine copies must carry over.
std::unique_ptr<ParticleSolver> robin_with_sources(const Shape& shape, int n, std::vector<PointSource> sources) {
    auto s = make_solver(shape, n, {1, 1, 1}, Boundary::from_rules(n, {{PatchSelector::All, PatchBc::robin(5, 2)}}));
    s->fill(1);
    s->set_sources(std::move(sources));
    return s;
}

TEST(ErrorEstimate, CoarseCopyKeepsSourcesAndBoundary) {
    auto s = robin_with_sources({1, 1, 1, 2}, 8, {{7, 0.25}, {511, -0.1}});
    auto c = coarse_copy(*s);
    EXPECT_EQ(c->metric().n(), 4);
    ASSERT_EQ(c->sources().size(), 2u);
    EXPECT_EQ(c->sources()[0].cell, 3u);   // (0,0,7) -> (0,0,3)
    EXPECT_EQ(c->sources()[1].cell, 63u);  // (7,7,7) -> (3,3,3)
    EXPECT_EQ(c->sources()[0].watts, 0.25);
    EXPECT_EQ(c->boundary().values, s->boundary().values);
    EXPECT_DOUBLE_EQ(c->value(10), 1.0);
}

// The prolongation reproduces a triquadratic polynomial of the computational coordinates (cell
// indices) at the centres of grid 2n, the one-sided stencils at the ends included.
TEST(ErrorEstimate, ProlongationIsExactForQuadratics) {
    const int n = 5, m = 10;
    auto quadratic = [](double x, double y, double z) { return 1 + x - 2 * y * y + 0.5 * x * y * z + z * z - x * x * y * z * z; };
    std::vector<double> coarse(static_cast<std::size_t>(n) * n * n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) coarse[(i * n + j) * n + k] = quadratic(i, j, k);
    const std::vector<double> fine = prolong_field(n, coarse);
    ASSERT_EQ(fine.size(), static_cast<std::size_t>(m) * m * m);
    auto at = [](int c) { return (c + 0.5) / 2 - 0.5; };  // a fine centre in coarse indices
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
            for (int k = 0; k < m; ++k)
                EXPECT_NEAR(fine[(i * m + j) * m + k], quadratic(at(i), at(j), at(k)), 1e-12) << i << " " << j << " " << k;
}

TEST(ErrorEstimate, FineCopyKeepsSourcesAndBoundary) {
    auto s = robin_with_sources({1, 1, 0.5, 4}, 4, {{0, 0.25}, {63, -0.1}});
    auto f = fine_copy(*s);
    EXPECT_EQ(f->metric().n(), 8);
    ASSERT_EQ(f->sources().size(), 16u);
    double first = 0, last = 0;
    for (std::size_t q = 0; q < 8; ++q) {
        const std::size_t c = f->sources()[q].cell, i = c / 64, j = (c / 8) % 8, k = c % 8;
        EXPECT_TRUE(i < 2 && j < 2 && k < 2) << c;  // the children of (0, 0, 0)
        first += f->sources()[q].watts;
        last += f->sources()[8 + q].watts;
        EXPECT_GE(f->sources()[8 + q].cell / 64, 6u);  // the children of (3, 3, 3)
    }
    EXPECT_NEAR(first, 0.25, 1e-15);
    EXPECT_NEAR(last, -0.1, 1e-15);
    EXPECT_EQ(f->boundary().values, s->boundary().values);
    for (std::size_t c = 0; c < f->cells(); c += 37) EXPECT_NEAR(f->value(c), 1.0, 1e-14);
}

// The finer copy has 2 grid cells per direction; the fix's largest grid is 1024.
TEST(ErrorEstimate, GridsFromFourTo512) {
    EXPECT_EQ(estimate_grid_problem(4), "");
    EXPECT_EQ(estimate_grid_problem(9), "");
    EXPECT_EQ(estimate_grid_problem(512), "");
    EXPECT_NE(estimate_grid_problem(3), "");
    EXPECT_NE(estimate_grid_problem(513), "");
}

// The half copy needs an even grid >= 8: a step it cannot take is reported, not crashed on.
TEST(ErrorEstimate, HalfCopyRefusesSmallGrids) {
    auto s = make_solver({1, 1, 1, 2}, 6, {1, 1, 1}, cold_surface(6));
    s->fill(1);
    const StepErrors e = estimate_step_errors(*s, 0.1 * s->stable_dt(), Scheme::Auto, GridCopy::Half);
    EXPECT_FALSE(e.ok);
    EXPECT_NE(e.message.find("even grid >= 8"), std::string::npos);
    EXPECT_TRUE(estimate_step_errors(*s, 0.1 * s->stable_dt(), Scheme::Auto).ok);
}

TEST(ErrorEstimate, TimeOrders) {
    EXPECT_EQ(scheme_time_order(Scheme::Euler), 1);
    EXPECT_EQ(scheme_time_order(Scheme::ImplicitBe), 1);
    EXPECT_EQ(scheme_time_order(Scheme::Trbdf2), 2);
    EXPECT_EQ(scheme_time_order(Scheme::Rkl2), 2);
    EXPECT_EQ(scheme_time_order(Scheme::Auto), 0);
}

// Each rank keeps the first `count` of its own tags, all ranks' picks are pooled and the first
// `count` kept: the same sample as from all tags at once, in any order and on any split.
TEST(ErrorEstimate, SampleIsTheSameOnAnySplit) {
    std::vector<long> all;
    for (long t = 1; t <= 500; ++t) all.push_back(t);
    const std::vector<long> whole = choose_sample(all, 8);
    ASSERT_EQ(whole.size(), 8u);
    for (int parts : {2, 3, 7}) {
        std::vector<long> pooled;
        for (int p = 0; p < parts; ++p) {
            std::vector<long> mine;
            for (long t = 1 + p; t <= 500; t += parts) mine.push_back(t);
            std::reverse(mine.begin(), mine.end());
            const std::vector<long> pick = choose_sample(mine, 8);
            pooled.insert(pooled.end(), pick.begin(), pick.end());
        }
        EXPECT_EQ(choose_sample(pooled, 8), whole);
    }
    EXPECT_EQ(choose_sample({5, 3}, 8), (std::vector<long>{3, 5}));
}

TEST(ErrorEstimate, SummaryIsInTagOrder) {
    const std::vector<TaggedErrors> a = {{3, 1e-3, 2e-2}, {1, 0.1, 0.3}, {2, 1e-17, 7e-5}};
    std::vector<TaggedErrors> b = a;
    std::reverse(b.begin(), b.end());
    const SampleSummary sa = summarise(a), sb = summarise(b);
    EXPECT_EQ(sa.count, 3);
    EXPECT_EQ(sa.time_max, 0.1);
    EXPECT_EQ(sa.grid_max, 0.3);
    EXPECT_EQ(sa.time_mean, sb.time_mean);
    EXPECT_EQ(sa.grid_mean, sb.grid_mean);
    EXPECT_EQ(summarise({}).count, 0);
}

}  // namespace
}  // namespace ibd
