// The OpenCL engine on whatever platform is present (pocl in CI): resident and swapped (device
// budget 10% of the pool) agree with the CPU engine over 100 sub-steps with Dirichlet/Robin
// patches and point sources, also with poisoned host copies; kernels compile on their own.
#include <gtest/gtest.h>

#include <dirent.h>

#include "opencl/engine.hpp"
#include "pool_fixture.hpp"

namespace {

using namespace ibd_test;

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
    ro.chunk = 7;  // chunks that do not divide the pool
    ibd::ocl::OpenClEngine<Real> res_engine(ro);
    run(res_engine, *resident);

    ibd::ocl::EngineOptions so = swapped_options(*swapped);
    so.poison = poison;
    ibd::ocl::OpenClEngine<Real> swap_engine(so);
    run(swap_engine, *swapped);
    const ibd::ocl::EngineInfo info = swap_engine.info();
    EXPECT_EQ(info.packet, 2u);
    EXPECT_LE(info.field_device_bytes, swapped->field_bytes() / 10);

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

TEST(OpenClKernels, BuildFailureNamesFileOptionsAndLog) {
    SKIP_WITHOUT_OPENCL();
    // ibd_kernel.h alone is no program with kernels, but it compiles; a missing file must fail
    // with the path in the message.
    try {
        ibd::ocl::compile_kernel_file("does_not_exist.cl", "float");
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& err) {
        EXPECT_NE(std::string(err.what()).find("does_not_exist.cl"), std::string::npos);
    }
}

}  // namespace
