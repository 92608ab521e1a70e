// ParticlePool and the CPU engine: bit-identical to ParticleSolver::advance, independent of
// the thread count, and pool bookkeeping (remove, pack/unpack, stats).
#include <gtest/gtest.h>

#include <cstring>

#include "pool_fixture.hpp"

namespace {

using namespace ibd::test;

template <class Real> void expect_bit_identical_to_solver(ibd::Precision precision) {
    const int n = 8;
    const std::size_t count = 12;
    auto pool = make_pool<Real>(n, count);
    const ibd::Boundary b = mixed_boundary(n);
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers = make_solvers(precision, n, count);
    for (std::size_t i = 0; i < count; ++i) solvers[i]->set_sources(particle_case(i, n, b).sources);
    // dt needs several (and, across particles, different numbers of) sub-steps.
    const double dt = 3.7 * pool->substep_limit(0);
    ibd::CpuPoolEngine<Real> engine(2);
    long substeps = 0;
    for (int call = 0; call < 4; ++call) {
        const ibd::PoolAdvanceReport rep = engine.advance(*pool, dt);
        ASSERT_TRUE(rep.ok) << rep.message;
        substeps += rep.particle_substeps;
        for (auto& s : solvers) ASSERT_TRUE(s->advance(dt).ok);
    }
    EXPECT_GT(substeps, static_cast<long>(4 * 4 * count) / 2);
    for (std::size_t i = 0; i < count; ++i) {
        for (std::size_t c = 0; c < pool->cells(); ++c)
            ASSERT_EQ(pool->field(i)[c], static_cast<Real>(solvers[i]->value(c)))
                << "particle " << i << " cell " << c;
        EXPECT_EQ(pool->ledger(i).boundary_J, solvers[i]->ledger().boundary_J);
        EXPECT_EQ(pool->ledger(i).source_J, solvers[i]->ledger().source_J);
        EXPECT_EQ(pool->ledger(i).initial_J, solvers[i]->ledger().initial_J);
        const ibd::Stats a = pool->stats(i), e = solvers[i]->stats();
        EXPECT_EQ(a.mean_T, e.mean_T);
        EXPECT_EQ(a.center_T, e.center_T);
        EXPECT_EQ(a.surface_T, e.surface_T);
        EXPECT_EQ(a.heat_rate_W, e.heat_rate_W);
        EXPECT_EQ(a.energy_J, e.energy_J);
        EXPECT_EQ(pool->stable_dt(i), solvers[i]->stable_dt());
    }
    // The field really changed (the comparison is not trivially of initial data).
    EXPECT_GT(std::fabs(pool->stats(0).heat_rate_W), 0.0);
}

TEST(Pool, CpuEngineBitIdenticalToParticleSolverDouble) {
    expect_bit_identical_to_solver<double>(ibd::Precision::Double);
}

TEST(Pool, CpuEngineBitIdenticalToParticleSolverFloat) {
    expect_bit_identical_to_solver<float>(ibd::Precision::Float);
}

TEST(Pool, ThreadCountDoesNotChangeResults) {
    auto one = make_pool<double>(8, 9), two = make_pool<double>(8, 9);
    const double dt = 5.0 * one->substep_limit(0);
    ibd::CpuPoolEngine<double>(1).advance(*one, dt);
    ibd::CpuPoolEngine<double>(2).advance(*two, dt);
    EXPECT_EQ(0, std::memcmp(one->data(), two->data(), one->field_bytes()));
}

TEST(Pool, LayoutIsParticleMajorCellsContiguous) {
    auto pool = make_pool<float>(8, 3);
    EXPECT_EQ(pool->field(2), pool->data() + 2 * pool->cells());
    EXPECT_EQ(pool->field_bytes(), 3 * pool->cells() * sizeof(float));
    const ibd::PoolPlan<float> plan = pool->plan(2.0 * pool->substep_limit(0));
    EXPECT_EQ(plan.param_stride, ibd::kPoolParamHead + 4 * 4);  // 3 rules + adiabatic
    EXPECT_EQ(plan.info.size(), 3u * ibd::kPoolInfoStride);
    EXPECT_EQ(plan.src_cell.size(), 9u);  // 3 sources each
    EXPECT_EQ(plan.info[1 * ibd::kPoolInfoStride + 1], 3);   // particle 1's first source
    EXPECT_EQ(plan.info[1 * ibd::kPoolInfoStride + 2], 6);
    EXPECT_EQ(plan.params[1 * plan.param_stride + ibd::kPoolParamHead + 4 + 1], 360.0f);
}

TEST(Pool, RemoveMovesLastParticleAndPackRoundTrips) {
    auto pool = make_pool<double>(8, 4);
    std::vector<double> last(pool->state_size()), got(pool->state_size());
    pool->pack(3, last.data());
    const double scale3 = pool->scale(3);
    EXPECT_EQ(pool->remove(1), 3u);
    ASSERT_EQ(pool->size(), 3u);
    pool->pack(1, got.data());
    EXPECT_EQ(got, last);
    EXPECT_EQ(pool->scale(1), scale3);
    EXPECT_EQ(pool->sources(1).size(), 0u);  // particle 3 of the fixture has none
    pool->fill(0, 123.0);
    pool->unpack(0, last.data());
    pool->pack(0, got.data());
    EXPECT_EQ(got, last);
}

// A pool reserved up front fills its one array in place: adding never reallocates (a
// reallocation holds the old and the grown array at once: 1.65x the fields at 20000 particles).
TEST(Pool, ReserveThenAddNeverMovesTheFields) {
    const int n = 8;
    const ibd::Boundary b = mixed_boundary(n);
    ibd::ParticlePool<float> pool(test_metric(n), b.map);
    const std::size_t count = 37;
    pool.reserve(count);
    const float* fields = pool.data();
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t k = pool.add(1e-3, ibd::Material{2.0, 2500.0, 800.0}, b.values);
        pool.fill(k, 300.0 + static_cast<double>(i));
        ASSERT_EQ(pool.data(), fields) << "after particle " << i;
    }
    EXPECT_EQ(pool.field(count - 1)[pool.cells() - 1], 300.0f + (count - 1));
    EXPECT_EQ(pool.field_bytes(), count * pool.cells() * sizeof(float));
}

TEST(Pool, RejectsMismatchedPatchValues) {
    auto pool = make_pool<double>(8, 1);
    EXPECT_THROW(pool->set_patch_values(0, {ibd::PatchBc{}}), std::invalid_argument);
    EXPECT_THROW(pool->set_sources(0, {{pool->cells(), 1.0}}), std::out_of_range);
}

TEST(Pool, BackendTableMakesTheCpuEngineAndNamesBadInput) {
    auto a = make_pool<double>(8, 3), b = make_pool<double>(8, 3);
    auto engine = ibd::make_pool_engine<double>("cpu", {{"threads", "1"}});
    EXPECT_EQ(engine->name(), "cpu");
    const double dt = 2.5 * a->substep_limit(0);
    engine->advance(*a, dt);
    ibd::CpuPoolEngine<double>(2).advance(*b, dt);
    EXPECT_EQ(0, std::memcmp(a->data(), b->data(), a->field_bytes()));
    try {
        ibd::make_pool_engine<float>("gpu-magic");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("unknown backend 'gpu-magic'"), std::string::npos);
    }
    EXPECT_THROW(ibd::make_pool_engine<float>("cpu", {{"thread", "2"}}), std::invalid_argument);
    EXPECT_THROW(ibd::make_pool_engine<float>("cpu", {{"threads", "two"}}), std::invalid_argument);
}

}  // namespace
