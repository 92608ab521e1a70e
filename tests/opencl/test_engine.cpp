// The OpenCL engine on whatever platform is present (pocl in CI): resident and swapped (device
// budget 10% of the pool) agree with the CPU engine over 100 sub-steps with Dirichlet/Robin
// patches and point sources, also with poisoned host copies; kernels compile on their own.
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <utility>

#include "ibd/memory.hpp"
#include "opencl/engine.hpp"
#include "pool_fixture.hpp"

namespace {

using namespace ibd::test;

#define SKIP_WITHOUT_OPENCL()                                                      \
    do {                                                                           \
        std::string why;                                                           \
        if (!ibd::ocl::opencl_available(&why))                                     \
            GTEST_SKIP() << "no OpenCL platform/device, skipping: " << why;        \
    } while (0)

constexpr int kGrid = 8;
constexpr std::size_t kParticles = 40;
constexpr int kCalls = 10;  // x 10 sub-steps each = 100 sub-steps

// Advances a pool by kCalls calls of 10 sub-steps of particle 0 (others need 8..13).
template <class Real> void run(ibd::PoolEngine<Real>& engine, ibd::ParticlePool<Real>& pool) {
    const double dt = 10.0 * pool.substep_limit(0) * 0.999;
    for (int k = 0; k < kCalls; ++k) {
        const ibd::PoolAdvanceReport rep = engine.advance(pool, dt);
        ASSERT_TRUE(rep.ok) << engine.name() << ": " << rep.message;
    }
}

template <class Real> ibd::ocl::EngineOptions swapped_options(const ibd::ParticlePool<Real>& p) {
    ibd::ocl::EngineOptions o;
    o.mode = "swapped";
    o.queues = 2;
    o.swap_memory = p.field_bytes() / 10;  // 10% of the pool: packets of 2 particles
    o.residency_substeps = 4;              // several residencies per advance
    return o;
}

template <class Real> void expect_backends_agree(double tol, bool poison) {
    auto cpu = make_pool<Real>(kGrid, kParticles);
    auto resident = make_pool<Real>(kGrid, kParticles);
    auto swapped = make_pool<Real>(kGrid, kParticles);
    ibd::CpuPoolEngine<Real> cpu_engine(2);
    run(cpu_engine, *cpu);

    ibd::ocl::EngineOptions ro;
    ro.poison = poison;
    ro.chunk = 7;       // chunks that do not divide the pool
    ro.local_size = 8;  // several work-items per particle: the barriers matter
    ibd::ocl::OpenClEngine<Real> res_engine(ro);
    run(res_engine, *resident);

    ibd::ocl::EngineOptions so = swapped_options(*swapped);
    so.poison = poison;
    ibd::ocl::OpenClEngine<Real> swap_engine(so);
    run(swap_engine, *swapped);
    const ibd::ocl::EngineInfo info = swap_engine.info();
    EXPECT_EQ(info.packet, 2u);
    EXPECT_LE(info.field_device_bytes, swapped->field_bytes() / 10);

    std::printf("max rel diff: resident-cpu %.3g swapped-cpu %.3g swapped-resident %.3g\n",
                max_rel_diff(*resident, *cpu), max_rel_diff(*swapped, *cpu),
                max_rel_diff(*swapped, *resident));
    EXPECT_LT(max_rel_diff(*resident, *cpu), tol);
    EXPECT_LT(max_rel_diff(*swapped, *cpu), tol);
    EXPECT_LT(max_rel_diff(*swapped, *resident), tol);
    // The fields moved away from their start, and sources were felt: compare to a fresh pool.
    auto start = make_pool<Real>(kGrid, kParticles);
    EXPECT_GT(max_rel_diff(*cpu, *start), 1e-3);
    // Ledger: exact source heat; boundary heat (energy balance) matches the CPU engine's
    // per-sub-step sum to round-off.
    for (std::size_t i = 0; i < kParticles; ++i) {
        EXPECT_NEAR(swapped->ledger(i).source_J, cpu->ledger(i).source_J,
                    1e-9 * std::fabs(cpu->ledger(i).source_J) + 1e-30);
        EXPECT_NEAR(swapped->ledger(i).boundary_J, cpu->ledger(i).boundary_J,
                    (sizeof(Real) == 8 ? 1e-8 : 1e-3) * std::fabs(cpu->ledger(i).boundary_J));
    }
}

TEST(OpenClEngine, ResidentSwappedCpuAgreeDouble) {
    SKIP_WITHOUT_OPENCL();
    expect_backends_agree<double>(1e-12, false);
}

TEST(OpenClEngine, ResidentSwappedCpuAgreeFloat) {
    SKIP_WITHOUT_OPENCL();
    expect_backends_agree<float>(1e-5, false);
}

TEST(OpenClEngine, PoisonedHostCopiesStillAgreeDouble) {
    SKIP_WITHOUT_OPENCL();
    expect_backends_agree<double>(1e-12, true);
}

TEST(OpenClEngine, PoisonedHostCopiesStillAgreeFloat) {
    SKIP_WITHOUT_OPENCL();
    expect_backends_agree<float>(1e-5, true);
}

// With fused multiply-add allowed (GPU compilers contract by default) the fields stay within
// the same tolerances.
template <class Real> void expect_contracted_within(double tol) {
    auto cpu = make_pool<Real>(kGrid, kParticles), ocl = make_pool<Real>(kGrid, kParticles);
    ibd::CpuPoolEngine<Real> c(2);
    run(c, *cpu);
    ibd::ocl::EngineOptions o;
    o.contract = true;
    ibd::ocl::OpenClEngine<Real> e(o);
    run(e, *ocl);
    std::printf("contract: max rel diff %.3g\n", max_rel_diff(*ocl, *cpu));
    EXPECT_LT(max_rel_diff(*ocl, *cpu), tol);
}

TEST(OpenClEngine, ContractedKernelsWithinToleranceDouble) {
    SKIP_WITHOUT_OPENCL();
    expect_contracted_within<double>(1e-12);
}

TEST(OpenClEngine, ContractedKernelsWithinToleranceFloat) {
    SKIP_WITHOUT_OPENCL();
    expect_contracted_within<float>(1e-5);
}

TEST(OpenClEngine, SwappedWithOneQueueAndOnePacketPerRound) {
    SKIP_WITHOUT_OPENCL();
    // Packets cycle again within one advance while the previous residency may be in flight.
    auto cpu = make_pool<double>(kGrid, 5), swapped = make_pool<double>(kGrid, 5);
    ibd::CpuPoolEngine<double> c(1);
    ibd::ocl::EngineOptions o;
    o.mode = "swapped";
    o.packet = 5;
    o.queues = 3;
    o.residency_substeps = 3;
    o.poison = true;
    ibd::ocl::OpenClEngine<double> e(o);
    const double dt = 10.0 * cpu->substep_limit(0) * 0.999;
    c.advance(*cpu, dt);
    ASSERT_TRUE(e.advance(*swapped, dt).ok);
    EXPECT_LT(max_rel_diff(*swapped, *cpu), 1e-12);
}

// While a packet is on the device its host copy is NaN in poison mode (and intact without it).
// A pool's identity survives growth (its storage generation changes instead) and a copy is a
// new pool: what an engine keys its per-pool state by.
TEST(PoolIdentity, GrowthChangesTheGenerationCopiesGetANewId) {
    auto pool = make_pool<double>(kGrid, 3);
    const std::uint64_t id = pool->id(), gen = pool->storage_generation();
    pool->reserve(pool->size() + 100);
    EXPECT_EQ(pool->id(), id);
    EXPECT_GT(pool->storage_generation(), gen);
    const std::uint64_t reserved = pool->storage_generation();
    const ParticleCase c = ibd::test::particle_case(3, kGrid, ibd::test::mixed_boundary(kGrid));
    pool->add(c.scale, c.material, c.values);  // within the reserve: the storage stays
    EXPECT_EQ(pool->storage_generation(), reserved);
    ibd::ParticlePool<double> copy(*pool);
    EXPECT_NE(copy.id(), pool->id());
    copy = *pool;
    EXPECT_NE(copy.id(), pool->id());
}

// Resident mode on a host-unified device (pocl) runs the kernels in the pool's own storage: no
// second copy of the fields. Particles added (storage grows: the buffer is rebuilt) and removed
// between advances, and a field set on the host between advances, give the CPU engine's
// fields; zero_copy no (a device copy) gives the same bits.
template <class Real> void expect_zero_copy_follows_the_pool(double tol) {
    ibd::CpuPoolEngine<Real> cpu_engine(2);
    ibd::ocl::EngineOptions in_place, copied;
    copied.zero_copy = false;
    ibd::ocl::OpenClEngine<Real> zc(in_place), dc(copied);
    auto cpu = make_pool<Real>(kGrid, 6), a = make_pool<Real>(kGrid, 6), b = make_pool<Real>(kGrid, 6);
    const ibd::Boundary bnd = ibd::test::mixed_boundary(kGrid);
    const double dt = 10.0 * cpu->substep_limit(0) * 0.999;
    for (int step = 0; step < 6; ++step) {
        for (ibd::ParticlePool<Real>* p : {cpu.get(), a.get(), b.get()}) {
            if (step == 2 || step == 3) {  // growth, more than once (new storage each time)
                for (std::size_t k = 0; k < 5; ++k) {
                    const ParticleCase c = ibd::test::particle_case(p->size() + k, kGrid, bnd);
                    const std::size_t i = p->add(c.scale, c.material, c.values);
                    p->set_field(i, [&](const ibd::Vec3& x) { return ibd::test::initial_field(c, x); });
                    p->set_sources(i, c.sources);
                }
            }
            if (step == 4) p->remove(1);  // the last particle moves into slot 1
            if (step == 5) p->fill(0, 333.0);  // written on the host between advances
        }
        ASSERT_TRUE(cpu_engine.advance(*cpu, dt).ok);
        ASSERT_TRUE(zc.advance(*a, dt).ok);
        ASSERT_TRUE(dc.advance(*b, dt).ok);
        EXPECT_LT(max_rel_diff(*a, *cpu), tol) << "step " << step;
        EXPECT_EQ(max_rel_diff(*a, *b), 0.0) << "step " << step;
    }
    EXPECT_FALSE(dc.info().zero_copy);
    std::printf("zero copy: %s (device %s)\n", zc.info().zero_copy ? "yes" : "no", zc.info().device.c_str());
    if (zc.info().platform.find("Portable Computing Language") != std::string::npos &&
        !std::getenv("IBD_OPENCL_ZERO_COPY"))
        EXPECT_TRUE(zc.info().zero_copy);  // pocl's CPU device shares host memory
    // The buffer spans the pool's capacity (growth within it keeps the buffer).
    EXPECT_EQ(zc.info().field_device_bytes, a->capacity() * a->cells() * sizeof(Real));
}

TEST(OpenClEngine, ZeroCopyFollowsThePoolDouble) {
    SKIP_WITHOUT_OPENCL();
    expect_zero_copy_follows_the_pool<double>(1e-12);
}

TEST(OpenClEngine, ZeroCopyFollowsThePoolFloat) {
    SKIP_WITHOUT_OPENCL();
    expect_zero_copy_follows_the_pool<float>(1e-5);
}

// Applies `change` to both pools, advances each on its engine and expects the same fields;
// returns the OpenCL engine's report.
template <class Change>
ibd::PoolAdvanceReport change_and_advance(Change&& change, ibd::CpuPoolEngine<double>& c, ibd::ParticlePool<double>& cpu,
                                          ibd::ocl::OpenClEngine<double>& e, ibd::ParticlePool<double>& ocl, double dt) {
    change(cpu);
    change(ocl);
    EXPECT_TRUE(c.advance(cpu, dt).ok);
    const ibd::PoolAdvanceReport rep = e.advance(ocl, dt);
    EXPECT_TRUE(rep.ok) << rep.message;
    EXPECT_LT(max_rel_diff(ocl, cpu), 1e-12);
    return rep;
}

// Resident between advances: an advance uploads only the slots written on the host since the
// last one (fill, add, a slot remove() filled) that the engine steps, and brings down only the
// summaries of the slots it stepped (their fields stay on the device until the host reads them:
// max_rel_diff here reads every field, counted by the pool, not by the advance); a slot the host
// steps meanwhile goes up when the engine steps it again. With zero_copy no (a separate device
// copy) a slot not uploaded would keep its old values, so agreeing with the CPU engine shows
// that every write reached the device.
TEST(OpenClEngine, ResidentMovesOnlyWrittenAndSteppedSlots) {
    SKIP_WITHOUT_OPENCL();
    for (const bool zero_copy : {false, true}) {
        SCOPED_TRACE(zero_copy ? "zero copy" : "device copy");
        auto cpu = make_pool<double>(kGrid, 10), ocl = make_pool<double>(kGrid, 10);
        ibd::CpuPoolEngine<double> c(1);
        ibd::ocl::EngineOptions o;
        o.zero_copy = zero_copy;
        ibd::ocl::OpenClEngine<double> e(o);
        const double dt = 3.0 * cpu->substep_limit(0) * 0.999, row = kGrid * kGrid * kGrid * sizeof(double);
        auto both = [&](auto&& change) {
            const ibd::PoolAdvanceReport rep = change_and_advance(change, c, *cpu, e, *ocl, dt);
            return rep.bytes_host_device - rep.bytes_tables;  // the fields' (tables: see below)
        };
        auto none = [](ibd::ParticlePool<double>&) {};
        const double first = both(none), fetched = ocl->fetched_bytes(), steady = both(none);
        EXPECT_GE(first, 10 * row);           // every field up (and the geometry), none down ...
        EXPECT_DOUBLE_EQ(fetched, 10 * row);  // ... until the host read them all
        EXPECT_LT(steady, row);  // nothing up or down but the tables and the summaries
        EXPECT_DOUBLE_EQ(ocl->fetched_bytes() - fetched, 10 * row);
        auto ramp = [](const ibd::Vec3& x) { return 330.0 + 1e3 * x[0]; };
        EXPECT_DOUBLE_EQ(both([&](auto& p) { p.set_field(3, ramp); }) - steady, row);
        // A uniform field goes up as its one value (set on the device).
        EXPECT_DOUBLE_EQ(both([](auto& p) { p.fill(3, 333.0); }) - steady, sizeof(double));
        // Slot 5 on the host: neither down nor up, though the host writes it meanwhile.
        const double hosted = both([&](auto& p) {
            p.set_on_host(5, true);
            p.set_field(5, ramp);
        });
        EXPECT_LT(hosted, steady);  // one summary fewer
        const double back = both([](auto& p) { p.set_on_host(5, false); });  // goes up now
        EXPECT_DOUBLE_EQ(back - steady, row);
        both([](auto& p) { p.remove(2); });  // the last slot moves into slot 2
        both(none);
    }
}

// The stepped fields stay on the device (ParticlePool::hold_on_device): the host copy is stale
// (NaN with poison) until something reads it; the summaries the advance brought down give the
// statistics and the stored heat of field_stats to round-off without a field crossing; any read, removal, growth or copy
// of the pool fetches what it needs first (removal and growth without a transfer), so results
// equal the CPU engine's throughout.
template <class Real> void expect_fields_stay_on_the_device(double tol) {
    for (const bool poison : {false, true}) {
        SCOPED_TRACE(poison ? "poison" : "plain");
        auto cpu = make_pool<Real>(kGrid, 9), ocl = make_pool<Real>(kGrid, 9);
        ibd::CpuPoolEngine<Real> c(1);
        ibd::ocl::EngineOptions o;
        o.poison = poison;  // also a separate device copy (zero copy off)
        ibd::ocl::OpenClEngine<Real> e(o);
        const double dt = 4.0 * cpu->substep_limit(0) * 0.999;
        const double row = static_cast<double>(ocl->cells() * sizeof(Real));
        ocl->set_on_host(4, true);  // the host keeps this one
        cpu->set_on_host(4, true);
        ASSERT_TRUE(c.advance(*cpu, dt).ok);
        ASSERT_TRUE(e.advance(*ocl, dt).ok);
        EXPECT_EQ(ocl->held_count(), 8u);
        EXPECT_FALSE(ocl->held(4));
        if (poison) EXPECT_TRUE(std::isnan(ocl->storage()[2 * ocl->cells() + 5]));  // stale host copy
        EXPECT_EQ(ocl->fetched_bytes(), 0.0);
        for (std::size_t i = 0; i < ocl->size(); ++i) {  // statistics without the cells
            const ibd::Stats a = ocl->stats(i), b = cpu->stats(i);
            const std::initializer_list<std::pair<double, double>> columns = {
                {a.mean_T, b.mean_T},         {a.min_T, b.min_T},         {a.max_T, b.max_T},
                {a.center_T, b.center_T},     {a.surface_T, b.surface_T}, {a.heat_rate_W, b.heat_rate_W},
                {a.energy_J, b.energy_J}};
            for (const auto& [x, y] : columns)
                EXPECT_NEAR(x, y, tol * std::max(1.0, std::fabs(y))) << "particle " << i;
            EXPECT_NEAR(ocl->energy(i), cpu->energy(i), tol * std::fabs(cpu->energy(i)));
        }
        EXPECT_EQ(ocl->held_count(), 8u);  // no field came down for them
        EXPECT_EQ(ocl->fetched_bytes(), 0.0);
        // Requested cells come down in one batch (an index and a value each), the field stays held.
        const std::vector<std::size_t> probe = {0, 7, 100, 7};
        ocl->request_cells(3, probe);
        ocl->gather_requested();
        EXPECT_DOUBLE_EQ(ocl->fetched_bytes(), 3.0 * (sizeof(std::int64_t) + sizeof(Real)));  // 7 once
        for (const std::size_t c : probe)
            EXPECT_NEAR(ocl->cell_value(3, c), cpu->field(3)[c], tol * std::fabs(cpu->field(3)[c]));
        EXPECT_TRUE(ocl->held(3));
        // A read fetches exactly that field.
        const double before = ocl->fetched_bytes();
        const double fetched_value = std::as_const(*ocl).field(2)[5], expected = cpu->field(2)[5];
        EXPECT_NEAR(fetched_value, expected, tol * std::fabs(expected));
        EXPECT_DOUBLE_EQ(ocl->fetched_bytes() - before, row);
        EXPECT_EQ(ocl->held_count(), 7u);
        // A copy fetches into the original first; removal and growth keep every field.
        const ibd::ParticlePool<Real> copy = *ocl;
        EXPECT_EQ(ocl->held_count(), 0u);
        EXPECT_EQ(max_rel_diff(copy, *cpu), 0.0);
        ASSERT_TRUE(e.advance(*ocl, dt).ok);
        ASSERT_TRUE(c.advance(*cpu, dt).ok);
        const double kept = ocl->fetched_bytes();
        ocl->remove(1);  // the last (held) slot moves into slot 1, on the device
        cpu->remove(1);
        EXPECT_TRUE(ocl->held(1));
        for (ibd::ParticlePool<Real>* p : {ocl.get(), cpu.get()}) {  // beyond the capacity: growth
            const std::vector<ibd::PatchBc> values = p->boundary(0).values;
            for (std::size_t k = 0, more = 2 * p->capacity(); k < more; ++k)
                p->fill(p->add(1.0, {2.0, 1000.0, 900.0}, values), 310.0);
        }
        EXPECT_EQ(ocl->fetched_bytes(), kept);  // neither brought a field to the host
        if (poison) EXPECT_EQ(ocl->held_count(), 7u);  // a separate device copy keeps them
        ASSERT_TRUE(e.advance(*ocl, dt).ok);
        ASSERT_TRUE(c.advance(*cpu, dt).ok);
        EXPECT_LT(max_rel_diff(*ocl, *cpu), tol);
    }
}

TEST(OpenClEngine, FieldsStayOnTheDeviceUntilReadDouble) {
    SKIP_WITHOUT_OPENCL();
    expect_fields_stay_on_the_device<double>(1e-12);
}

TEST(OpenClEngine, FieldsStayOnTheDeviceUntilReadFloat) {
    SKIP_WITHOUT_OPENCL();
    expect_fields_stay_on_the_device<float>(1e-5);
}

// summaries no: the stepped fields come down with every advance, as before.
TEST(OpenClEngine, SummariesOffDownloadsTheSteppedFields) {
    SKIP_WITHOUT_OPENCL();
    auto cpu = make_pool<double>(kGrid, 5), ocl = make_pool<double>(kGrid, 5);
    ibd::ocl::EngineOptions o;
    ibd::ocl::set_option(o, "summaries", "no");
    ibd::ocl::OpenClEngine<double> e(o);
    const double dt = 3.0 * cpu->substep_limit(0) * 0.999, row = kGrid * kGrid * kGrid * sizeof(double);
    ASSERT_TRUE(ibd::CpuPoolEngine<double>(1).advance(*cpu, dt).ok);
    const ibd::PoolAdvanceReport rep = e.advance(*ocl, dt);
    ASSERT_TRUE(rep.ok);
    EXPECT_EQ(ocl->held_count(), 0u);
    EXPECT_GE(rep.bytes_host_device, 10 * row);  // every field up and down
    EXPECT_LT(max_rel_diff(*ocl, *cpu), 1e-12);
    EXPECT_THROW(ibd::ocl::set_option(o, "summaries", "maybe"), std::invalid_argument);
    // A filled slot goes up as one value once; stepped since, it is no longer that value: moved
    // into another slot it goes up whole (a separate device buffer would keep a stale fill).
    o.zero_copy = false;
    ibd::ocl::OpenClEngine<double> separate(o);
    for (ibd::ParticlePool<double>* p : {cpu.get(), ocl.get()}) p->fill(4, 350.0);
    for (int k = 0; k < 2; ++k) {
        ASSERT_TRUE(ibd::CpuPoolEngine<double>(1).advance(*cpu, dt).ok);
        ASSERT_TRUE(separate.advance(*ocl, dt).ok);
        for (ibd::ParticlePool<double>* p : {cpu.get(), ocl.get()})
            if (k == 0) p->remove(0);  // the stepped slot 4 moves into slot 0
    }
    EXPECT_LT(max_rel_diff(*ocl, *cpu), 1e-12);
}

// ---- the plan and geometry tables: per pool and per geometry, uploaded where they changed

// Bytes of a plan's euler tables uploaded whole (parameters, sub-step info, sources).
template <class Real> double plan_table_bytes(const ibd::PoolPlan<Real>& p) {
    return static_cast<double>((p.params.size() + p.src_watts.size()) * sizeof(Real) +
                               (p.info.size() + p.src_cell.size()) * sizeof(int));
}

// Both modes on a pool of 10: swapped in packets of 3 over 2 queues, 2 sub-steps per residency.
ibd::ocl::EngineOptions table_test_options(const char* mode) {
    ibd::ocl::EngineOptions o;
    o.mode = mode;
    if (std::string(mode) == "swapped") {
        o.packet = 3;
        o.queues = 2;
        o.residency_substeps = 2;
    }
    return o;
}

// Each pool's plan tables stay on the device beside a host mirror: an advance uploads only the
// elements that differ from what the pool's last advance left there. Unchanged inputs: nothing;
// one particle's contact heat changed: its three watts; a source added (the source tables grow):
// the sources from there on and the sub-step info's shifted offsets, not the parameters; a
// particle added or removed: a part of the tables. The fields equal the CPU engine's throughout.
TEST(OpenClEngine, PlanTablesUploadOnlyWhatChanged) {
    SKIP_WITHOUT_OPENCL();
    for (const char* mode : {"resident", "swapped"}) {
        SCOPED_TRACE(mode);
        auto cpu = make_pool<double>(kGrid, 10), ocl = make_pool<double>(kGrid, 10);
        ibd::CpuPoolEngine<double> c(1);
        ibd::ocl::OpenClEngine<double> e(table_test_options(mode));
        const double dt = 5.0 * cpu->substep_limit(0) * 0.999;
        auto both = [&](auto&& change) {
            const ibd::PoolAdvanceReport rep = change_and_advance(change, c, *cpu, e, *ocl, dt);
            EXPECT_LE(rep.bytes_tables, rep.bytes_host_device);  // a part of them
            return rep.bytes_tables;
        };
        auto none = [](ibd::ParticlePool<double>&) {};
        const ibd::PoolPlan<double> plan = ocl->plan(dt, ibd::Scheme::Euler);
        const double whole = plan_table_bytes(plan);
        EXPECT_GT(both(none), whole);  // the plan tables and the geometry, all of them
        EXPECT_EQ(both(none), 0.0);
        ASSERT_EQ(ocl->sources(4).size(), 3u);
        const double hotter = both([](ibd::ParticlePool<double>& p) {
            std::vector<ibd::PointSource> s = p.sources(4);
            for (ibd::PointSource& q : s) q.watts *= 2.0;
            p.set_sources(4, s);
        });
        EXPECT_EQ(hotter, 3.0 * sizeof(double));
        const double added = both([](ibd::ParticlePool<double>& p) {
            std::vector<ibd::PointSource> s = p.sources(4);
            s.push_back({0, 4e-3});
            p.set_sources(4, s);
        });
        const double sources_whole = (plan.src_cell.size() + 1) * (sizeof(int) + sizeof(double));
        EXPECT_GE(added, sizeof(int) + sizeof(double));                    // the new source ...
        EXPECT_LT(added, sources_whole + plan.info.size() * sizeof(int));  // ... no parameters
        EXPECT_EQ(both(none), 0.0);
        const double grown = both([](ibd::ParticlePool<double>& p) {  // a particle more: its rows
            const ParticleCase pc = particle_case(p.size(), kGrid, mixed_boundary(kGrid));
            const std::size_t i = p.add(pc.scale, pc.material, pc.values);
            p.set_field(i, [&](const ibd::Vec3& x) { return initial_field(pc, x); });
            p.set_sources(i, pc.sources);
        });
        EXPECT_GT(grown, 0.0);
        EXPECT_LT(grown, 0.25 * whole);
        const double removed = both([](ibd::ParticlePool<double>& p) { p.remove(2); });  // the last into 2
        EXPECT_GT(removed, 0.0);
        EXPECT_LT(removed, 0.5 * whole);
        EXPECT_EQ(both(none), 0.0);
        std::printf("%s: table bytes of %g whole: watts %g, a source %g, a particle %g, one removed %g\n", mode,
                    whole, hotter, added, grown, removed);
    }
}

// Two pools of different patch maps advanced in turn by one engine: each has its own geometry
// tables (metric, map) and plan tables on the device, so after the first round nothing is
// uploaded again, and each pool steps with its own map (equal to the CPU engine). An entry no
// advance used for 64 advances is dropped: the engine then holds one geometry again.
TEST(OpenClEngine, PoolsOfDifferentPatchMapsKeepTheirTables) {
    SKIP_WITHOUT_OPENCL();
    using ibd::PatchBc;
    using ibd::PatchSelector;
    const ibd::Boundary other = ibd::Boundary::from_rules(
        kGrid, {{PatchSelector::MinusY, PatchBc::dirichlet(380.0)}, {PatchSelector::PlusZ, PatchBc::robin(50.0, 290.0)}});
    for (const char* mode : {"resident", "swapped"}) {
        SCOPED_TRACE(mode);
        auto cpu_a = make_pool<double>(kGrid, 10), a = make_pool<double>(kGrid, 10);
        auto cpu_b = make_pool<double>(kGrid, 7, other), b = make_pool<double>(kGrid, 7, other);
        ASSERT_NE(a->map().id(), b->map().id());
        ibd::CpuPoolEngine<double> c(1);
        ibd::ocl::OpenClEngine<double> e(table_test_options(mode)), single(table_test_options(mode));
        const double dt = 3.0 * a->substep_limit(0) * 0.999;
        ASSERT_TRUE(single.advance(*make_pool<double>(kGrid, 2), dt).ok);
        const std::size_t one_geometry = single.info().fixed_device_bytes;
        EXPECT_GT(one_geometry, 0u);
        for (int round = 0; round < 3; ++round) {
            for (auto [cpu, ocl] : {std::pair{cpu_a.get(), a.get()}, std::pair{cpu_b.get(), b.get()}}) {
                ASSERT_TRUE(c.advance(*cpu, dt).ok);
                const ibd::PoolAdvanceReport rep = e.advance(*ocl, dt);
                ASSERT_TRUE(rep.ok);
                EXPECT_LT(max_rel_diff(*ocl, *cpu), 1e-12) << "round " << round;
                if (round == 0) EXPECT_GT(rep.bytes_tables, plan_table_bytes(ocl->plan(dt, ibd::Scheme::Euler)));
                else EXPECT_EQ(rep.bytes_tables, 0.0) << "round " << round;
            }
        }
        EXPECT_GT(max_rel_diff(*b, *make_pool<double>(kGrid, 7, other)), 1e-3);  // b's fields moved
        EXPECT_EQ(e.info().fixed_device_bytes, 2 * one_geometry);
        for (int k = 0; k < 65; ++k) ASSERT_TRUE(e.advance(*a, 0.1 * dt).ok);
        EXPECT_EQ(e.info().fixed_device_bytes, one_geometry);  // b's geometry was dropped
        const ibd::PoolAdvanceReport back = e.advance(*b, dt);  // uploads b's tables whole again
        EXPECT_GT(back.bytes_tables, plan_table_bytes(b->plan(dt, ibd::Scheme::Euler)));
    }
}

// The memory a resident advance adds: with zero copy on a host-unified device (pocl) the fields
// exist once (the resident set grows by far less than a copy of them); with zero_copy no the
// device copy, which pocl keeps in host memory, shows up as a second set of fields.
template <class Real> double resident_growth_per_field_byte(bool zero_copy, std::size_t particles) {
    ibd::ocl::EngineOptions o;
    o.zero_copy = zero_copy;
    ibd::ocl::OpenClEngine<Real> engine(o);
    auto warm = make_pool<Real>(16, 2), pool = make_pool<Real>(16, particles);
    const double dt = pool->substep_limit(0) * 0.999;
    EXPECT_TRUE(engine.advance(*warm, dt).ok);  // programs, geometry tables, queues
    const double before = static_cast<double>(ibd::resident_memory_bytes());
    EXPECT_TRUE(engine.advance(*pool, dt).ok);
    EXPECT_TRUE(engine.advance(*pool, dt).ok);
    const double grown = static_cast<double>(ibd::resident_memory_bytes()) - before;
    std::printf("zero_copy %s: resident set grew by %.3g x the fields (%zu bytes)\n",
                zero_copy ? "yes" : "no", grown / pool->field_bytes(), pool->field_bytes());
    return grown / static_cast<double>(pool->field_bytes());
}

TEST(OpenClEngine, ZeroCopyHoldsNoSecondFieldCopy) {
    SKIP_WITHOUT_OPENCL();
    if (ibd::resident_memory_bytes() == 0) GTEST_SKIP() << "no /proc/self/statm here";
    {
        ibd::ocl::OpenClEngine<double> probe(ibd::ocl::EngineOptions{});
        auto tiny = make_pool<double>(kGrid, 1);
        probe.advance(*tiny, tiny->substep_limit(0) * 0.5);
        if (!probe.info().zero_copy) GTEST_SKIP() << "device does not share host memory";
    }
    constexpr std::size_t kBig = 800;  // 800 x 16^3 doubles = 26 MB
    EXPECT_LT(resident_growth_per_field_byte<double>(true, kBig), 0.15);
    EXPECT_GT(resident_growth_per_field_byte<double>(false, kBig), 0.9);
}

TEST(OpenClEngine, PoisonModeInvalidatesHostCopiesWhileOnDevice) {
    SKIP_WITHOUT_OPENCL();
    for (const char* mode : {"resident", "swapped"}) {
        for (bool poison : {true, false}) {
            SCOPED_TRACE(std::string(mode) + (poison ? " poison" : " plain"));
            auto pool = make_pool<double>(kGrid, 6);
            ibd::ocl::EngineOptions o;
            o.mode = mode;
            o.packet = 2;
            o.poison = poison;
            long calls = 0, nan_seen = 0, finite_seen = 0;
            o.on_device = [&](std::size_t first, std::size_t count) {
                ++calls;
                for (std::size_t i = first; i < first + count; ++i) {
                    const double v = pool->field(i)[pool->cells() / 2];
                    (std::isnan(v) ? nan_seen : finite_seen) += 1;
                }
            };
            ibd::ocl::OpenClEngine<double> e(o);
            ASSERT_TRUE(e.advance(*pool, 3.0 * pool->substep_limit(0)).ok);
            EXPECT_EQ(calls, std::string(mode) == "swapped" ? 3 : 1);
            EXPECT_EQ(nan_seen, poison ? 6 : 0);
            EXPECT_EQ(finite_seen, poison ? 0 : 6);
            EXPECT_LT(ibd::first_bad_particle(*pool), 0);  // all restored afterwards
        }
    }
}

TEST(OpenClEngine, RegisteredInTheBackendTableWithKeywords) {
    SKIP_WITHOUT_OPENCL();
    ibd::ocl::register_backend();
    auto engine = ibd::make_pool_engine<double>(
        "opencl", {{"mode", "swapped"}, {"packet", "3"}, {"queues", "2"}, {"poison", "yes"}});
    EXPECT_EQ(engine->name(), "opencl");
    auto cpu = make_pool<double>(kGrid, 7), ocl = make_pool<double>(kGrid, 7);
    const double dt = 6.0 * cpu->substep_limit(0);
    ibd::CpuPoolEngine<double>(1).advance(*cpu, dt);
    ASSERT_TRUE(engine->advance(*ocl, dt).ok);
    EXPECT_LT(max_rel_diff(*ocl, *cpu), 1e-12);
    EXPECT_EQ(static_cast<ibd::ocl::OpenClEngine<double>&>(*engine).info().packet, 3u);
    EXPECT_THROW(ibd::make_pool_engine<double>("opencl", {{"packets", "3"}}), std::invalid_argument);
    EXPECT_THROW(ibd::make_pool_engine<double>("opencl", {{"mode", "fast"}}), std::invalid_argument);
}

TEST(OpenClEngine, SwapMemoryTooSmallIsAClearError) {
    SKIP_WITHOUT_OPENCL();
    auto pool = make_pool<double>(kGrid, 4);
    ibd::ocl::EngineOptions o;
    o.mode = "swapped";
    o.swap_memory = 100;  // less than one field
    ibd::ocl::OpenClEngine<double> e(o);
    try {
        e.advance(*pool, pool->substep_limit(0));
        FAIL() << "expected std::invalid_argument";
    } catch (const std::invalid_argument& err) {
        EXPECT_NE(std::string(err.what()).find("swap_memory"), std::string::npos) << err.what();
    }
}

TEST(OpenClEngine, UnknownDeviceNameIsAClearError) {
    SKIP_WITHOUT_OPENCL();
    ibd::ocl::EngineOptions o;
    o.device = "no-such-device-xyz";
    try {
        ibd::ocl::OpenClEngine<float> e(o);
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& err) {
        EXPECT_NE(std::string(err.what()).find("no OpenCL device matches"), std::string::npos)
            << err.what();
    }
}

// Skipping a platform by name (here: every platform present, via IBD_OPENCL_SKIP) prints a
// message naming it and leaves a clear error; an explicit index still selects it.
TEST(OpenClEngine, PlatformsAreSkippedByNameWithAMessage) {
    SKIP_WITHOUT_OPENCL();
    const std::vector<std::string> devices = ibd::ocl::list_devices();
    ASSERT_FALSE(devices.empty());
    std::string all;
    for (const std::string& d : devices) {  // "P:D platform / device"
        const std::size_t a = d.find(' ') + 1, b = d.find(" / ");
        all += (all.empty() ? "" : ",") + d.substr(a, b - a);
    }
    setenv("IBD_OPENCL_SKIP", all.c_str(), 1);
    testing::internal::CaptureStderr();
    std::string what;
    try {
        ibd::ocl::OpenClEngine<float> e(ibd::ocl::EngineOptions{});
    } catch (const std::runtime_error& err) {
        what = err.what();
    }
    const std::string log = testing::internal::GetCapturedStderr();
    ibd::ocl::EngineOptions by_index;
    by_index.device = "0:0";
    EXPECT_NO_THROW(ibd::ocl::OpenClEngine<float> e(by_index));
    unsetenv("IBD_OPENCL_SKIP");
    EXPECT_NE(log.find("skipping platform"), std::string::npos) << log;
    EXPECT_NE(log.find("IBD_OPENCL_SKIP"), std::string::npos) << log;
    EXPECT_NE(what.find("no usable OpenCL device"), std::string::npos) << what;
}

TEST(OpenClEngine, ProgramsAreCachedBySourceAndOptions) {
    SKIP_WITHOUT_OPENCL();
    ibd::ocl::EngineOptions o;
    ibd::ocl::OpenClEngine<float> first(o);
    const std::size_t builds = ibd::ocl::program_builds();
    ibd::ocl::OpenClEngine<float> second(o);  // its own context: a new build
    EXPECT_EQ(ibd::ocl::program_builds(), builds + 1);
}

TEST(OpenClKernels, EveryClFileCompilesOnItsOwn) {
    SKIP_WITHOUT_OPENCL();
    DIR* dir = opendir(ibd::ocl::kernel_dir().c_str());
    ASSERT_NE(dir, nullptr) << ibd::ocl::kernel_dir();
    int files = 0;
    while (dirent* e = readdir(dir)) {
        const std::string name = e->d_name;
        if (name.size() < 3 || name.substr(name.size() - 3) != ".cl") continue;
        for (const char* precision : {"float", "double"}) {
            SCOPED_TRACE(name + " " + precision);
            EXPECT_NO_THROW(ibd::ocl::compile_kernel_file(name, precision));
        }
        ++files;
    }
    closedir(dir);
    EXPECT_GE(files, 1);
}

TEST(OpenClKernels, MissingFileIsNamed) {
    SKIP_WITHOUT_OPENCL();
    try {
        ibd::ocl::compile_kernel_file("does_not_exist.cl", "float");
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& err) {
        EXPECT_NE(std::string(err.what()).find("does_not_exist.cl"), std::string::npos);
    }
}

// A kernel directory (IBD_KERNEL_DIR) with a broken .cl file: the error names the file, the
// options and carries the compiler's CL_PROGRAM_BUILD_LOG.
TEST(OpenClKernels, BuildFailureNamesFileOptionsAndLog) {
    SKIP_WITHOUT_OPENCL();
    char tmpl[] = "/tmp/ibd_cl_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    const std::string dir = tmpl;
    const char* headers[] = {"ibd_kernel.h", "ibd_cl_prelude.h"};  // a kernel directory has both
    {
        for (const char* h : headers) {
            std::ifstream header(ibd::ocl::kernel_dir() + "/" + h);
            std::ofstream copy(dir + "/" + h);
            copy << header.rdbuf();
        }
        std::ofstream bad(dir + "/broken.cl");
        bad << "#include \"ibd_kernel.h\"\n__kernel void k(__global float* x) { x[0] = y; }\n";
    }
    const char* old = std::getenv("IBD_KERNEL_DIR");
    const std::string saved = old ? old : "";
    setenv("IBD_KERNEL_DIR", dir.c_str(), 1);
    std::string what;
    try {
        ibd::ocl::compile_kernel_file("broken.cl", "float");
    } catch (const std::runtime_error& err) {
        what = err.what();
    }
    if (old) setenv("IBD_KERNEL_DIR", saved.c_str(), 1);
    else unsetenv("IBD_KERNEL_DIR");
    for (const char* h : headers) std::remove((dir + "/" + h).c_str());
    std::remove((dir + "/broken.cl").c_str());
    rmdir(dir.c_str());
    EXPECT_NE(what.find(dir + "/broken.cl"), std::string::npos) << what;
    EXPECT_NE(what.find("options: -cl-std=CL1.2"), std::string::npos) << what;
    EXPECT_NE(what.find("CL_PROGRAM_BUILD_LOG"), std::string::npos) << what;
    const std::size_t log = what.find("CL_PROGRAM_BUILD_LOG:\n");
    EXPECT_GT(what.size(), log + 30) << "empty build log: " << what;  // the compiler's words
}



// ---- rkl2, euler-fct and auto on the engine against the CPU backend (ParticleSolver)

namespace schemes_on_engine {

constexpr int kSchemeGrid = 8;
constexpr std::size_t kSchemeParticles = 12;
constexpr int kThermalSteps = 100;

// Contact heat of particle i at thermal step k: the fixture's sources, their watts varying
// from step to step (as contact sources do).
std::vector<ibd::PointSource> contact_sources(std::size_t i, int k, const ibd::Boundary& b) {
    std::vector<ibd::PointSource> s = particle_case(i, kSchemeGrid, b).sources;
    for (std::size_t q = 0; q < s.size(); ++q) s[q].watts *= 1.0 + 0.5 * std::sin(0.3 * k + q + i);
    return s;
}

// 100 thermal steps of dt = `limits` x particle 0's euler sub-step on the engine (scheme) and
// on ParticleSolvers with cpu_scheme (default: the same; "per-particle": the scheme the
// engine's plan names for each particle); returns the largest relative cell difference.
template <class Real>
double engine_vs_cpu_backend(ibd::PoolEngine<Real>& engine, const std::string& scheme, double limits,
                             ibd::Precision precision, std::string cpu_scheme = "") {
    if (cpu_scheme.empty()) cpu_scheme = scheme;
    ibd::Scheme id = ibd::Scheme::Euler;
    EXPECT_TRUE(ibd::parse_scheme(scheme, id)) << scheme;
    const int n = kSchemeGrid;
    auto pool = make_pool<Real>(n, kSchemeParticles);
    const ibd::Boundary b = mixed_boundary(n);
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers = make_solvers(precision, n, kSchemeParticles);
    engine.set_scheme(id);
    const double dt = limits * pool->substep_limit(0);
    for (int k = 0; k < kThermalSteps; ++k) {
        for (std::size_t i = 0; i < kSchemeParticles; ++i) {
            pool->set_sources(i, contact_sources(i, k, b));
            solvers[i]->set_sources(contact_sources(i, k, b));
        }
        const ibd::PoolPlan<Real> plan = pool->plan(dt, id);
        const ibd::PoolAdvanceReport rep = engine.advance(*pool, dt);
        EXPECT_TRUE(rep.ok) << rep.message;
        for (std::size_t i = 0; i < kSchemeParticles; ++i) {
            const std::string how = cpu_scheme != "per-particle" ? cpu_scheme
                : ibd::pool_scheme_name(static_cast<ibd::PoolScheme>(plan.info[i * ibd::kPoolInfoStride + 5]));
            const ibd::AdvanceResult r = solvers[i]->advance(dt, how);
            EXPECT_TRUE(r.ok) << r.message;
        }
    }
    double worst = 0, moved = 0;
    for (std::size_t i = 0; i < kSchemeParticles; ++i) {
        for (std::size_t c = 0; c < pool->cells(); ++c) {
            const double x = pool->field(i)[c], y = solvers[i]->value(c);
            worst = std::max(worst, std::isfinite(x) ? std::fabs(x - y) / std::fabs(y) : INFINITY);
        }
        moved = std::max(moved, std::fabs(pool->stats(i).mean_T - particle_case(i, n, b).t_base));
        // Ledger: the engine's source heat is exact, its boundary heat the energy balance.
        const ibd::Ledger& a = pool->ledger(i);
        const ibd::Ledger& e = solvers[i]->ledger();
        EXPECT_NEAR(a.source_J, e.source_J, 1e-9 * std::fabs(e.source_J) + 1e-12);
        EXPECT_NEAR(a.boundary_J, e.boundary_J, (sizeof(Real) == 8 ? 1e-8 : 1e-3) * std::fabs(e.boundary_J) + 1e-12);
    }
    EXPECT_GT(moved, 0.1);  // the fields really evolved
    std::printf("%s %s: max rel diff engine vs cpu backend %.3g\n", scheme.c_str(),
                sizeof(Real) == 8 ? "double" : "float", worst);
    return worst;
}

// local: work-items per particle of the resident run (the swapped one takes the default).
template <class Real>
void expect_scheme_matches(const std::string& scheme, double limits, double tol, std::size_t local = 0,
                           const std::string& cpu_scheme = "") {
    const ibd::Precision precision = sizeof(Real) == 8 ? ibd::Precision::Double : ibd::Precision::Float;
    ibd::ocl::EngineOptions ro;
    ro.chunk = 5;  // chunks that do not divide the pool
    ro.local_size = local;
    ibd::ocl::OpenClEngine<Real> resident(ro);
    EXPECT_LT(engine_vs_cpu_backend(resident, scheme, limits, precision, cpu_scheme), tol);
    ibd::ocl::EngineOptions so;  // swapped, 2 particles per packet, 1 (super-)step per residency
    so.mode = "swapped";
    so.packet = 2;
    so.residency_substeps = 1;
    ibd::ocl::OpenClEngine<Real> swapped(so);
    EXPECT_LT(engine_vs_cpu_backend(swapped, scheme, limits, precision, cpu_scheme), tol);
}

}  // namespace schemes_on_engine

TEST(OpenClSchemes, Rkl2EqualsCpuBackendDouble) {
    SKIP_WITHOUT_OPENCL();
    schemes_on_engine::expect_scheme_matches<double>("rkl2", 20.0, 1e-12, 4);
}

TEST(OpenClSchemes, Rkl2EqualsCpuBackendFloat) {
    SKIP_WITHOUT_OPENCL();
    schemes_on_engine::expect_scheme_matches<float>("rkl2", 20.0, 1e-5);
}

TEST(OpenClSchemes, EulerFctEqualsCpuBackendDouble) {
    SKIP_WITHOUT_OPENCL();
    schemes_on_engine::expect_scheme_matches<double>("euler-fct", 3.7, 1e-12, 4);
}

TEST(OpenClSchemes, EulerFctEqualsCpuBackendFloat) {
    SKIP_WITHOUT_OPENCL();
    schemes_on_engine::expect_scheme_matches<float>("euler-fct", 3.7, 1e-5);
}

TEST(OpenClSchemes, AutoPicksEulerOrRkl2) {
    SKIP_WITHOUT_OPENCL();
    // dt = 3 euler sub-steps: auto picks euler on both backends.
    schemes_on_engine::expect_scheme_matches<double>("auto", 3.0, 1e-12);
    // dt = 20 euler sub-steps: the CPU's auto picks implicit-be for some particles at grid 8
    // (its accuracy rule); the engine runs explicit schemes only and takes rkl2 there, euler
    // where auto would (docs/opencl.md).
    {
        auto pool = make_pool<double>(schemes_on_engine::kSchemeGrid, schemes_on_engine::kSchemeParticles);
        const ibd::PoolPlan<double> plan = pool->plan(20.0 * pool->substep_limit(0), ibd::Scheme::Auto);
        EXPECT_EQ(plan.schemes, 3u);  // both euler and rkl2 particles
    }
    schemes_on_engine::expect_scheme_matches<double>("auto", 20.0, 1e-12, 0, "per-particle");
}

TEST(OpenClSchemes, ImplicitSchemesAreRefusedWithTheSchemesItRuns) {
    SKIP_WITHOUT_OPENCL();
    ibd::ocl::OpenClEngine<double> engine({});
    try {
        engine.set_scheme(ibd::Scheme::Implicit);
        FAIL() << "implicit accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("does not run scheme 'implicit'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("euler|rkl2|euler-fct|auto"), std::string::npos) << e.what();
    }
    ibd::CpuPoolEngine<double> cpu;
    EXPECT_THROW(cpu.set_scheme(ibd::Scheme::Rkl2), std::invalid_argument);
}

}  // namespace
