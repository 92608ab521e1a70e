// One particle store: a solver made with a PoolRegistry is a view of one pool slot (its field,
// ledger, scale, material, patch values and sources live there once), follows its slot when the
// pool fills a hole, moves between pools when its patch map changes, and a pool engine advances
// the solvers' pools in place (docs/opencl.md "Pool layout").
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "ibd/pool.hpp"
#include "ibd/solver.hpp"
#include "pool_fixture.hpp"

namespace {

using ibd::test::initial_field;
using ibd::test::mixed_boundary;
using ibd::test::particle_case;
using ibd::test::ParticleCase;
using ibd::test::test_metric;

constexpr int kGrid = 8;

// One patch map for all (a pool is per map, as the fix shares one map per rule combination).
const ibd::Boundary& shared_boundary() {
    static const ibd::Boundary b = mixed_boundary(kGrid);
    return b;
}

template <class Real>
std::unique_ptr<ibd::ParticleSolver> make_case(std::size_t i, const std::shared_ptr<ibd::PoolRegistry>& pools) {
    const ibd::Boundary& b = shared_boundary();
    const ParticleCase c = particle_case(i, kGrid, b);
    const ibd::Precision p = sizeof(Real) == sizeof(double) ? ibd::Precision::Double : ibd::Precision::Float;
    auto s = ibd::ParticleSolver::create(p, test_metric(kGrid), c.scale, c.material, {b.map, c.values}, pools);
    s->set_field([&](const ibd::Vec3& x) { return initial_field(c, x); });
    s->set_sources(c.sources);
    return s;
}

std::vector<double> field_of(const ibd::ParticleSolver& s) {
    std::vector<double> f(s.cells());
    for (std::size_t c = 0; c < f.size(); ++c) f[c] = s.value(c);
    return f;
}

// Solvers of one metric and map share one pool of the registry; the pool's field bytes are
// exactly the solvers' fields (no second copy anywhere), and each solver's bytes stay within
// 5 % of its field.
TEST(ParticleStore, FieldStoredOnce) {
    auto pools = std::make_shared<ibd::PoolRegistry>();
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers;
    for (std::size_t i = 0; i < 12; ++i) solvers.push_back(make_case<float>(i, pools));
    const auto list = pools->pools<float>();
    ASSERT_EQ(list.size(), 1u);
    EXPECT_EQ(list[0]->size(), solvers.size());
    EXPECT_TRUE(pools->pools<double>().empty());
    const std::size_t field = solvers[0]->cells() * sizeof(float);
    EXPECT_EQ(pools->field_bytes(), solvers.size() * field);
    const ibd::Ledger& l = solvers[3]->ledger();
    EXPECT_EQ(&l, &list[0]->ledger(3));  // the ledger's one home is the pool slot
    // At grid 8 a field is 2 KiB: the per-particle remainder must be small next to it at 32^3.
    const double overhead = static_cast<double>(solvers[0]->bytes()) - static_cast<double>(field);
    EXPECT_LT(overhead, 0.05 * 32 * 32 * 32 * sizeof(float)) << solvers[0]->bytes() << " bytes";
}

// remove() fills the hole with the last slot: the moved particle's solver still reads its own
// field, ledger and sources.
TEST(ParticleStore, SlotRelocationOnRemove) {
    auto pools = std::make_shared<ibd::PoolRegistry>();
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers;
    for (std::size_t i = 0; i < 5; ++i) solvers.push_back(make_case<double>(i, pools));
    for (auto& s : solvers) s->advance(1e-3, "euler");
    const std::vector<double> last_field = field_of(*solvers[4]);
    const ibd::Ledger last_ledger = solvers[4]->ledger();
    const ibd::Stats last_stats = solvers[4]->stats();
    const std::vector<ibd::PointSource> last_sources = solvers[4]->sources();
    solvers[1].reset();  // slot 1 freed: slot 4 moves there
    const auto pool = pools->pools<double>().at(0);
    EXPECT_EQ(pool->size(), 4u);
    EXPECT_EQ(field_of(*solvers[4]), last_field);
    EXPECT_EQ(solvers[4]->ledger().boundary_J, last_ledger.boundary_J);
    EXPECT_EQ(solvers[4]->ledger().initial_J, last_ledger.initial_J);
    EXPECT_EQ(solvers[4]->sources().size(), last_sources.size());
    EXPECT_EQ(solvers[4]->stats().mean_T, last_stats.mean_T);
    EXPECT_EQ(pool->field(1)[0], solvers[4]->value(0));
    // It keeps stepping as a solver that never moved.
    auto alone = make_case<double>(4, nullptr);
    alone->advance(1e-3, "euler");
    solvers[4]->advance(2e-3, "euler");
    alone->advance(2e-3, "euler");
    EXPECT_EQ(field_of(*solvers[4]), field_of(*alone));
    EXPECT_EQ(solvers[4]->ledger().boundary_J, alone->ledger().boundary_J);
}

// A boundary on another patch map moves the particle to that map's pool with its field and
// ledger (one copy, at that event), and it steps on as a particle made with that boundary.
TEST(ParticleStore, MovesBetweenPools) {
    auto pools = std::make_shared<ibd::PoolRegistry>();
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers;
    for (std::size_t i = 0; i < 3; ++i) solvers.push_back(make_case<double>(i, pools));
    auto alone = make_case<double>(0, nullptr);
    solvers[0]->advance(1e-3, "euler");
    alone->advance(1e-3, "euler");
    const std::vector<double> before = field_of(*solvers[0]);
    const double boundary_J = solvers[0]->ledger().boundary_J;
    const ibd::Boundary other = ibd::Boundary::from_rules(
        kGrid, {{ibd::PatchSelector::All, ibd::PatchBc::robin(50.0, 320.0)}});
    solvers[0]->set_boundary(other);
    alone->set_boundary(other);
    const auto list = pools->pools<double>();
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[0]->size() + list[1]->size(), 3u);
    EXPECT_EQ(solvers[0]->boundary().map->id(), other.map->id());
    EXPECT_EQ(field_of(*solvers[0]), before);
    EXPECT_EQ(solvers[0]->ledger().boundary_J, boundary_J);
    for (int k = 0; k < 3; ++k) {
        solvers[0]->advance(1e-3, "euler");
        alone->advance(1e-3, "euler");
    }
    EXPECT_EQ(field_of(*solvers[0]), field_of(*alone));
    EXPECT_EQ(solvers[0]->energy_rel_drift(), alone->energy_rel_drift());
    // The particle that filled its old slot is unharmed.
    EXPECT_EQ(solvers[2]->stats().mean_T, make_case<double>(2, nullptr)->stats().mean_T);
}

// A pool engine advances the registry's pool where the solvers live: equal to each solver's
// own advance, and a particle on the host (set_engine_steps(false)) is left as it is.
TEST(ParticleStore, EngineAdvancesSolversInPlace) {
    auto pools = std::make_shared<ibd::PoolRegistry>();
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers, alone;
    for (std::size_t i = 0; i < 6; ++i) {
        solvers.push_back(make_case<double>(i, pools));
        alone.push_back(make_case<double>(i, nullptr));
    }
    solvers[2]->set_engine_steps(false);
    ibd::CpuPoolEngine<double> engine(1);
    const double dt = 2e-3;
    const ibd::PoolAdvanceReport rep = engine.advance(*pools->pools<double>().at(0), dt);
    ASSERT_TRUE(rep.ok);
    for (std::size_t i = 0; i < solvers.size(); ++i) {
        solvers[i]->field_written();
        if (i != 2) alone[i]->advance(dt, "euler");
        EXPECT_EQ(field_of(*solvers[i]), field_of(*alone[i])) << "particle " << i;
        EXPECT_EQ(solvers[i]->ledger().boundary_J, alone[i]->ledger().boundary_J) << "particle " << i;
        EXPECT_EQ(solvers[i]->energy(), alone[i]->energy()) << "particle " << i;
    }
}

// The plan an engine uploads gives a particle on the host no sub-steps and no sources.
TEST(ParticleStore, PlanLeavesHostParticlesOut) {
    auto pools = std::make_shared<ibd::PoolRegistry>();
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers;
    for (std::size_t i = 0; i < 3; ++i) solvers.push_back(make_case<float>(i, pools));
    solvers[1]->set_engine_steps(false);
    const ibd::PoolPlan<float> plan = pools->pools<float>().at(0)->plan(1e-2, ibd::Scheme::Rkl2);
    const int* info = plan.info.data() + 1 * ibd::kPoolInfoStride;
    EXPECT_EQ(info[0], 0);
    EXPECT_EQ(info[1], info[2]);
    EXPECT_EQ(info[5], static_cast<int>(ibd::PoolScheme::Euler));
    EXPECT_GT(plan.info[0], 0);
    EXPECT_EQ(plan.schemes, 1u << static_cast<int>(ibd::PoolScheme::Rkl2));
}

}  // namespace
