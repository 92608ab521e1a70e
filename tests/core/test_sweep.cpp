// The fused sweep (sweep.hpp) against the reference kernel (apply_residual, boundary_heat_rate
// and the forward Euler update of integrators.cpp): per cell within 1e-13, and bit for bit in the
// default build (no FMA contraction anywhere), on several shapes, both precisions, with
// Dirichlet, Robin and Neumann patches and point sources.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "ibd/kernel.hpp"
#include "ibd/operator.hpp"
#include "ibd/pool.hpp"
#include "ibd/solver.hpp"
#include "ibd/sweep.hpp"
#include "test_metrics.hpp"

namespace ibd {
namespace {

struct Case {
    Shape shape;
    int n;
    const char* name;
};
const Case kCases[] = {
    {{1, 1, 1, 2}, 8, "sphere n8"},  {{1, 1, 1, 4}, 9, "m4 n9"},  {{1, 1, 1, 20}, 8, "m20 n8"},
    {{4, 1, 1, 2}, 12, "4:1:1 m2 n12"}, {{4, 1, 1, 4}, 5, "4:1:1 m4 n5"}, {{1, 0.8, 0.6, 4}, 16, "bench n16"},
};

Boundary mixed_boundary(int n) {
    return Boundary::from_rules(n, {{PatchSelector::All, PatchBc::robin(40.0, 310.0)},
                                    {PatchSelector::MinusX, PatchBc::dirichlet(400.0)},
                                    {PatchSelector::PlusY, PatchBc::neumann(-2.5e3)},
                                    {PatchSelector::Corners, PatchBc::dirichlet(280.0)},
                                    {PatchSelector::MinusZ, PatchBc::robin(0.0, 500.0)}});
}

template <class Real> std::vector<Real> random_field(std::size_t cells, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(250, 350);
    std::vector<Real> t(cells);
    for (Real& v : t) v = static_cast<Real>(u(rng));
    return t;
}

// |a - b| <= tol * scale for every cell; counts the cells that differ in any bit.
template <class Real>
void expect_close(const std::vector<Real>& a, const std::vector<Real>& b, double tol, double scale,
                  const std::string& what) {
    ASSERT_EQ(a.size(), b.size());
    long differ = 0;
    for (std::size_t c = 0; c < a.size(); ++c) {
        EXPECT_LE(std::fabs(double(a[c]) - double(b[c])), tol * scale) << what << " cell " << c;
        differ += a[c] != b[c];
    }
#if !defined(__FMA__)
    EXPECT_EQ(differ, 0) << what << ": the sweep rounds as the kernel does in this build";
#endif
}

template <class Real> double tolerance() { return sizeof(Real) == 8 ? 1e-13 : 1e-6; }

template <class Real> void residual_case(const Case& cs) {
    const auto metric = test::metrics().get(normalise(cs.shape).unit, cs.n);
    const Boundary b = mixed_boundary(cs.n);
    const std::vector<Real> patch = b.packed<Real>();
    const OperatorView<Real> op = make_view<Real>(*metric, *b.map, patch.data(), 2.0, 1.3e-3);
    const std::vector<Real> t = random_field<Real>(metric->cells(), 11);
    std::vector<Real> grad(3 * t.size()), ref(t.size()), fast(t.size(), Real(-1));
    apply_residual(op, t.data(), grad.data(), ref.data());
    sweep_residual(*sweep_table<Real>(metric), op, t.data(), fast.data());
    double scale = 0;
    for (Real v : ref) scale = std::max(scale, std::fabs(double(v)));
    ASSERT_GT(scale, 0);
    expect_close(fast, ref, tolerance<Real>(), scale, cs.name);
}

TEST(Sweep, ResidualEqualsReferenceDouble) {
    for (const Case& c : kCases) residual_case<double>(c);
}
TEST(Sweep, ResidualEqualsReferenceFloat) {
    for (const Case& c : kCases) residual_case<float>(c);
}

// Forward Euler sub-steps as advance_euler did them before the sweep: residual, sources,
// boundary heat rate of the old field, update.
// A particle of case `cs` with the mixed boundary and its forward Euler step scale (0.4 of the
// explicit limit).
template <class Real> struct EulerSetup {
    static constexpr double k = 2.0, scale = 1.3e-3, rho_cp = 2500.0 * 800.0;
    explicit EulerSetup(const Case& cs)
        : metric(test::metrics().get(normalise(cs.shape).unit, cs.n)),
          b(mixed_boundary(cs.n)),
          patch(b.packed<Real>()),
          op(make_view<Real>(*metric, *b.map, patch.data(), k, scale)),
          cells(metric->cells()) {
        const double h = 0.4 * step_limits(*metric, b, k, k / rho_cp, scale).explicit_step();
        step_scale = static_cast<Real>(1.0 / (rho_cp * scale * scale * scale) * h);
    }
    EulerSetup(const EulerSetup&) = delete;  // op points into patch
    const Real* inv_volume() const { return metric->inv_volume<Real>().data(); }
    std::shared_ptr<const Metric> metric;
    Boundary b;
    std::vector<Real> patch;
    OperatorView<Real> op;
    std::size_t cells;
    Real step_scale = 0;
};

template <class Real> void euler_case(const Case& cs) {
    const EulerSetup<Real> e(cs);
    const auto& metric = e.metric;
    const OperatorView<Real>& op = e.op;
    const std::size_t cells = e.cells;
    // several sources, two on one cell (their order matters in rounding), one on a corner
    const std::vector<PointSource> sources = {
        {cells / 2, 0.3}, {7, -0.05}, {cells / 2, 0.011}, {0, 0.2}, {cells - 1, 0.07}};
    const Real step_scale = e.step_scale;
    const Real* inv_vol = e.inv_volume();
    std::vector<Real> ref = random_field<Real>(cells, 5), fast = ref;
    std::vector<Real> grad(3 * cells), r(cells);
    EulerSweep<Real> sweep(*sweep_table<Real>(metric), op, inv_vol, step_scale, sources);
    for (int step = 0; step < 5; ++step) {
        apply_residual(op, ref.data(), grad.data(), r.data());
        for (const PointSource& s : sources) r[s.cell] += static_cast<Real>(s.watts);
        const double q_ref = boundary_heat_rate(op, ref.data());
        for (std::size_t c = 0; c < cells; ++c) ref[c] += step_scale * r[c] * inv_vol[c];
        const double q_fast = sweep.substep(fast.data());
        // same face heats, summed in another order
        EXPECT_NEAR(q_fast, q_ref, 1e-13 * std::fabs(q_ref)) << cs.name;
        expect_close(fast, ref, tolerance<Real>(), 350.0, cs.name);
    }
    double moved = 0;  // the field really changed
    const std::vector<Real> t0 = random_field<Real>(cells, 5);
    for (std::size_t c = 0; c < cells; ++c) moved = std::max(moved, std::fabs(double(ref[c] - t0[c])));
    EXPECT_GT(moved, 1e-3) << cs.name;
}

TEST(Sweep, EulerSubstepsEqualReferenceDouble) {
    for (const Case& c : kCases) euler_case<double>(c);
}
TEST(Sweep, EulerSubstepsEqualReferenceFloat) {
    for (const Case& c : kCases) euler_case<float>(c);
}

// Sweeping a plane a few rows at a time changes only which cells are computed when: the fields
// and boundary heats after several sub-steps (sources, Robin, Dirichlet and Neumann patches)
// are the same bits for one row, a few rows and the whole plane per block, and still equal the
// reference kernel.
template <class Real> std::vector<Real> blocked_euler(const Case& cs, int block_cells, std::vector<double>& heats) {
    set_sweep_block_cells(block_cells);
    const EulerSetup<Real> e(cs);
    const std::size_t cells = e.cells;
    const std::vector<PointSource> sources = {{cells / 2, 0.3}, {7, -0.05}, {cells / 3, 0.011}, {cells - 1, 0.07}};
    std::vector<Real> t = random_field<Real>(cells, 9);
    EulerSweep<Real> sweep(*sweep_table<Real>(e.metric), e.op, e.inv_volume(), e.step_scale, sources);
    heats.clear();
    for (int step = 0; step < 4; ++step) heats.push_back(sweep.substep(t.data()));
    set_sweep_block_cells(0);
    return t;
}

template <class Real> void row_blocks_case(const Case& cs) {
    std::vector<double> whole_heat, heat;
    const std::vector<Real> whole = blocked_euler<Real>(cs, cs.n * cs.n, whole_heat);
    for (int block : {1, 2 * cs.n, 3 * cs.n + 1, 0}) {
        const std::vector<Real> t = blocked_euler<Real>(cs, block, heat);
        long differ = 0;
        for (std::size_t c = 0; c < t.size(); ++c) differ += t[c] != whole[c];
        EXPECT_EQ(differ, 0) << cs.name << ", " << block << " cells per block";
        EXPECT_EQ(heat, whole_heat) << cs.name << ", " << block << " cells per block";
    }
    set_sweep_block_cells(1);  // one row per block against the reference kernel
    residual_case<Real>(cs);
    euler_case<Real>(cs);
    set_sweep_block_cells(0);
}

TEST(Sweep, RowBlocksGiveTheSameFieldsDouble) {
    for (const Case& c : kCases) row_blocks_case<double>(c);
}
TEST(Sweep, RowBlocksGiveTheSameFieldsFloat) {
    for (const Case& c : kCases) row_blocks_case<float>(c);
}

// The solver's euler scheme (fused sweep) against the reference path (parallel inside one
// particle takes the reference kernel loop): same field, same ledger.
TEST(Sweep, SolverEulerMatchesReferencePath) {
    for (Precision p : {Precision::Double, Precision::Float}) {
        const int n = 10;
        const Boundary b = mixed_boundary(n);
        auto fast = make_solver({1e-3, 0.25e-3, 0.25e-3, 4}, n, {2.0, 2500, 800}, b, p);
        auto ref = make_solver({1e-3, 0.25e-3, 0.25e-3, 4}, n, {2.0, 2500, 800}, b, p);
        ref->set_parallel_inside(true);
        for (auto* s : {fast.get(), ref.get()}) {
            s->set_field([](const Vec3& x) { return 300 + 4e4 * x[0] - 1e8 * x[1] * x[2]; });
            s->set_sources({{17, 0.01}, {400, -0.002}});
        }
        const double dt = 7.5 * fast->stable_dt();
        const AdvanceResult rf = fast->advance(dt, "euler"), rr = ref->advance(dt, "euler");
        ASSERT_TRUE(rf.ok && rr.ok);
        EXPECT_EQ(rf.substeps, rr.substeps);
        const double tol = p == Precision::Double ? 1e-13 : 1e-6;
        for (std::size_t c = 0; c < fast->cells(); ++c)
            EXPECT_NEAR(fast->value(c), ref->value(c), tol * 400) << c;
        EXPECT_NEAR(fast->ledger().boundary_J, ref->ledger().boundary_J,
                    tol * std::fabs(ref->ledger().boundary_J));
        EXPECT_LE(std::fabs(fast->energy_rel_drift()), p == Precision::Double ? 1e-12 : 1e-5);
    }
}

// The table is one per live metric, rebuilt for a new metric.
TEST(Sweep, TableIsSharedPerMetric) {
    const auto m = test::metrics().get(normalise({1, 1, 1, 3}).unit, 6);
    EXPECT_EQ(sweep_table<double>(m).get(), sweep_table<double>(m).get());
    const auto other = std::make_shared<const Metric>(normalise({1, 1, 1, 3}).unit, 6);
    EXPECT_NE(sweep_table<double>(m).get(), sweep_table<double>(other).get());
    EXPECT_EQ(sweep_table<float>(m)->n(), 6);
}

}  // namespace
}  // namespace ibd
