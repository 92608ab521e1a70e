// ibd-bench: throughput of the pool engines (CPU, OpenCL resident/swapped). One JSON object on
// stdout, progress on stderr. See docs/opencl.md "ibd-bench".
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <new>
#include <stdexcept>
#include <vector>

#include "apps/cli.hpp"
#include "ibd/json.hpp"
#include "ibd/memory.hpp"
#include "ibd/pool.hpp"
#include "ibd/sweep.hpp"
#ifdef IBD_HAVE_OPENCL
#include "opencl/engine.hpp"
#endif

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

const char* kUsage =
    "usage: ibd-bench [--particles N] [--grid G] [--steps S] [--backend cpu|opencl]\n"
    "                 [--precision float|double] [--shape a,b,c,m] [--threads T]\n"
    "                 [--mode resident|swapped] [--packet P] [--queues Q] [--swap-memory BYTES]\n"
    "                 [--residency K] [--chunk C] [--local L] [--device SPEC] [--poison]\n"
    "                 [--copy-mib M] [--scheme euler|rkl2|euler-fct|auto] [--block-cells C]\n"
    "  Advances N particles by one thermal step of S forward Euler sub-steps (one advance\n"
    "  call, after a 1-step warm-up; other schemes: the same dt) and prints one JSON object.\n"
    "  --packet/--swap-memory imply --mode swapped; --scheme other than euler needs opencl.\n"
    "  --copy-mib: size of each buffer of the host copy-bandwidth probe (default 256).\n"
    "  --block-cells: cells of a plane the CPU sweep does at a time, in whole rows (default 0:\n"
    "  the built-in size); the numbers do not depend on it.\n";

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU seconds of all threads of this process: on a shared machine the timed advance's CPU time
// per update moves much less with the other jobs than its wall time does.
double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// 1-minute load average (/proc/loadavg), -1 where it cannot be read.
double load_average() {
    std::FILE* f = std::fopen("/proc/loadavg", "r");
    double v = -1;
    if (f) {
        if (std::fscanf(f, "%lf", &v) != 1) v = -1;
        std::fclose(f);
    }
    return v;
}

// Host copy bandwidth: best of 5 OpenMP-parallel copies of `mib` MiB, counting read + write
// (the STREAM "copy" convention: 2 x size bytes per copy).
double copy_gbps(std::size_t mib, int threads) {
    const std::size_t n = mib * (1u << 20) / sizeof(double);
    std::vector<double> a(n), b(n);
    const long ln = static_cast<long>(n);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (long i = 0; i < ln; ++i) {  // first touch by the threads that copy
        a[i] = 1.0;
        b[i] = 0.0;
    }
    double best = 0;
    for (int rep = 0; rep < 5; ++rep) {
        const auto t0 = Clock::now();
#pragma omp parallel num_threads(threads)
        {
#ifdef _OPENMP
            const long nt = omp_get_num_threads(), id = omp_get_thread_num();
#else
            const long nt = 1, id = 0;
#endif
            const long lo = ln * id / nt, hi = ln * (id + 1) / nt;
            std::memcpy(b.data() + lo, a.data() + lo, (hi - lo) * sizeof(double));
        }
        best = std::max(best, 2.0 * n * sizeof(double) / seconds_since(t0) / 1e9);
    }
    if (b[n / 2] != 1.0) std::fprintf(stderr, "copy probe: wrong result\n");
    return best;
}

// VmHWM of this process; ru_maxrss only where /proc is missing: across execve it keeps the
// high-water mark of the process image that ran before (a Python parent's ~10 MB, say).
long peak_rss_bytes() {
    if (const std::size_t hwm = ibd::peak_resident_memory_bytes(); hwm > 0) return static_cast<long>(hwm);
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss * 1024L;  // Linux: KiB
}

struct Settings {
    long particles, grid, steps, threads;
    std::string backend, precision, mode, device, scheme = "euler";
    ibd::Scheme scheme_id = ibd::Scheme::Euler;  // `scheme`, parsed at the command line
    ibd::Shape shape;
    long packet, queues, residency, chunk, local;
    double swap_memory;
    long copy_mib;
    long block_cells;
    bool poison;
    std::size_t baseline_rss;  // resident bytes before anything is allocated
};

template <class Real> std::unique_ptr<ibd::ParticlePool<Real>> build_pool(const Settings& s) {
    using ibd::PatchBc;
    using ibd::PatchSelector;
    const ibd::ScaledShape ss = ibd::normalise(s.shape);
    const int n = static_cast<int>(s.grid);
    const ibd::Boundary b = ibd::Boundary::from_rules(
        n, {{PatchSelector::MinusX, PatchBc::dirichlet(400.0)},
            {PatchSelector::PlusX, PatchBc::robin(50.0, 300.0)}});
    // The bench builds one pool of one shape: its metric is the pool's own.
    auto pool = std::make_unique<ibd::ParticlePool<Real>>(std::make_shared<const ibd::Metric>(ss.unit, n), b.map);
    const ibd::Material mat{2.0, 2500.0, 800.0};
    const std::size_t cells = pool->cells();
    pool->reserve(static_cast<std::size_t>(s.particles));
    for (long i = 0; i < s.particles; ++i) {
        const std::size_t k = pool->add(ss.scale, mat, b.values);
        pool->fill(k, 300.0 + static_cast<double>(i % 10));
        pool->set_sources(k, {{(37 * k) % cells, 1e-3}, {(101 * k + 7) % cells, -5e-4}});
    }
    return pool;
}

template <class Real>
std::unique_ptr<ibd::PoolEngine<Real>> build_engine(const Settings& s, ibd::JsonObject& out) {
    if (s.backend == "cpu") return std::make_unique<ibd::CpuPoolEngine<Real>>(s.threads);
#ifdef IBD_HAVE_OPENCL
    ibd::ocl::EngineOptions o;
    o.mode = s.mode;
    o.device = s.device;
    o.packet = static_cast<std::size_t>(s.packet);
    o.queues = static_cast<int>(s.queues);
    o.swap_memory = static_cast<std::size_t>(s.swap_memory);
    o.residency_substeps = s.residency;
    o.chunk = static_cast<std::size_t>(s.chunk);
    o.local_size = static_cast<std::size_t>(s.local);
    o.poison = s.poison;
    o.host_threads = static_cast<int>(s.threads);
    o.verbose = true;
    (void)out;
    return ibd::ocl::make_engine<Real>(o);
#else
    (void)out;
    throw std::runtime_error("--backend opencl: this ibd-bench was built without OpenCL "
                             "(IBD_WITH_OPENCL=OFF or no OpenCL found)");
#endif
}

// What the run holds: one shape, the pool's fields, the CPU engine's sweep table and per-thread
// scratch (forward Euler); the OpenCL engine's host buffers are not counted.
template <class Real> ibd::MemoryRun memory_run(const Settings& s) {
    ibd::MemoryRun m;
    m.grid = static_cast<int>(s.grid);
    m.real_size = sizeof(Real);
    m.particles = static_cast<double>(s.particles);
    m.threads = static_cast<double>(s.threads);
    m.pool = true;
    return m;
}

template <class Real> ibd::JsonObject run(const Settings& s) {
    ibd::JsonObject out;
    const std::string too_big = ibd::check_fits(memory_run<Real>(s), "--particles " + std::to_string(s.particles));
    if (!too_big.empty()) throw std::runtime_error(too_big);
    std::cerr << "ibd-bench: building " << s.particles << " particles, grid " << s.grid << "\n";
    auto pool = build_pool<Real>(s);
    ibd::set_sweep_block_cells(static_cast<int>(s.block_cells));
    auto engine = build_engine<Real>(s, out);
    engine->set_scheme(s.scheme_id);
    const double limit = pool->substep_limit(0);
    std::cerr << "ibd-bench: warm-up (1 sub-step)\n";
    engine->advance(*pool, limit * 0.999);
    std::cerr << "ibd-bench: timing " << s.steps << " sub-steps\n";
    const double load = load_average();
    const double cpu0 = process_cpu_seconds();
    const auto t0 = Clock::now();
    const ibd::PoolAdvanceReport rep = engine->advance(*pool, s.steps * limit * 0.999);
    const double secs = seconds_since(t0);
    const double cpu_secs = process_cpu_seconds() - cpu0;
    const long rss = peak_rss_bytes();  // before the probe allocates its buffers
    std::cerr << "ibd-bench: " << secs << " s; copy-bandwidth probe\n";
    const double gbps = copy_gbps(static_cast<std::size_t>(s.copy_mib), static_cast<int>(s.threads));

    const double updates = rep.cell_updates;
    const double ups = updates / secs;
    // Traffic models, bytes per node update: "must move" = read + write of the field once per
    // sub-step (metric tables are shared by all particles and stay in cache); "implementation"
    // = what the 4-pass sub-step touches if nothing stayed in cache: T read 3x + written 1x,
    // gradients written 3 + read 3 (of neighbours), residual written 1 + read 1.
    const double must_bytes = 2.0 * sizeof(Real), impl_bytes = 12.0 * sizeof(Real);
    out.add("backend", s.backend)
        .add("precision", s.precision)
        .add("particles", s.particles)
        .add("grid", s.grid)
        .add("cells", static_cast<long>(pool->cells()))
        .add("steps", rep.max_substeps)
        .add("threads", s.threads)
        .add("sweep_block_rows", ibd::sweep_block_rows(static_cast<int>(s.grid)));
    if (s.backend == "opencl") {
#ifdef IBD_HAVE_OPENCL
        const auto info = static_cast<ibd::ocl::OpenClEngine<Real>&>(*engine).info();
        out.add("mode", info.mode)
            .add("device", info.platform + " / " + info.device)
            .add("packet", static_cast<long>(info.packet))
            .add("queues", info.queues)
            .add("residency_substeps", info.residency_substeps)
            .add("chunk", static_cast<long>(info.chunk))
            .add("local_size", static_cast<long>(info.local_size))
            .add("swap_memory", s.swap_memory)
            .add("field_device_bytes", static_cast<double>(info.field_device_bytes))
            .add("zero_copy", info.zero_copy)
            .add("poison", s.poison)
            .add("build_options", info.build_options);
#endif
    }
    out.add("seconds", secs)
        .add("node_updates_per_s", ups)
        .add("ns_per_particle_step", secs * 1e9 / (static_cast<double>(s.particles) * rep.max_substeps))
        .add("bytes_moved_host_device", rep.bytes_host_device)
        // The timed advance is one thermal step (the fix's advance per `every` interval).
        .add("bytes_per_thermal_step", rep.bytes_host_device)
        .add("bytes_per_node_update", updates > 0 ? rep.bytes_host_device / updates : 0.0)
        .add("scheme", s.scheme)
        .add("sweeps_per_particle", static_cast<double>(updates) / (static_cast<double>(s.particles) * pool->cells()))
        .add("copy_GBps", gbps)
        .add("traffic_model", "2*sizeof(real) B per node update (field read+write once per sub-step)")
        .add("achieved_GBps", ups * must_bytes / 1e9)
        .add("roofline_fraction", ups * must_bytes / (gbps * 1e9))
        .add("roofline_fraction_impl_model", ups * impl_bytes / (gbps * 1e9))
        // Compute side (CPU engine): the fused sweep's floating-point operations per interior
        // cell update (ibd/sweep.hpp, kSweepFlopsPerCell) times the update rate.
        .add("flops_per_update", static_cast<long>(ibd::kSweepFlopsPerCell))
        .add("gflops", ups * ibd::kSweepFlopsPerCell / 1e9)
        .add("ns_per_update_per_thread", 1e9 * static_cast<double>(s.threads) / ups)
        // CPU time of the timed advance (all threads) and the load average before it: with
        // other jobs on the machine, ns_per_update_per_thread grows, cpu_ns_per_update much less.
        .add("cpu_seconds", cpu_secs)
        .add("cpu_ns_per_update", updates > 0 ? 1e9 * cpu_secs / updates : 0.0)
        .add("load_average_1min", load)
        .add("peak_rss_bytes", rss)
        .add("baseline_rss_bytes", static_cast<double>(s.baseline_rss))
        .add("memory_estimate_bytes", ibd::estimate_memory(memory_run<Real>(s)).peak())
        .add("pool_field_bytes", static_cast<double>(pool->field_bytes()))
        .add("bytes_per_particle", static_cast<long>(pool->bytes_per_particle()))
        .add("ok", rep.ok)
        .add("mean_T_particle0", pool->stats(0).mean_T);
    if (!rep.ok) out.add("message", rep.message);
    return out;
}

// Ranges of the integer flags: values that fit the int and size_t counts they become.
constexpr long kMaxInt = 2147483647;
constexpr long kMaxGrid = 1024;  // n^3 < 2^31: the kernels index cells with int
constexpr long kMaxThreads = 4096;

Settings parse(int argc, char** argv) {
    const ibd::cli::Args args(argc, argv,
                              {"--particles", "--grid", "--steps", "--backend", "--precision",
                               "--shape", "--threads", "--mode", "--packet", "--queues",
                               "--swap-memory", "--residency", "--chunk", "--local", "--device",
                               "--copy-mib", "--scheme", "--block-cells"},
                              {"--poison"}, kUsage);
    Settings s;
    s.baseline_rss = ibd::resident_memory_bytes();
    s.particles = args.integer("--particles", 100, 1, kMaxInt);
    s.grid = args.integer("--grid", 16, 4, kMaxGrid);
    s.steps = args.integer("--steps", 10, 1, kMaxInt);
#ifdef _OPENMP
    s.threads = args.integer("--threads", omp_get_max_threads(), 1, kMaxThreads);
#else
    s.threads = args.integer("--threads", 1, 1, kMaxThreads);
#endif
    s.backend = args.text("--backend", "cpu");
    if (s.backend != "cpu" && s.backend != "opencl") args.fail("--backend", "must be cpu or opencl");
    s.precision = args.text("--precision", "float");
    if (s.precision != "float" && s.precision != "double")
        args.fail("--precision", "must be float or double");
    if (args.has("--shape")) {
        const std::vector<double> v = args.numbers("--shape", 4);
        s.shape = {v[0], v[1], v[2], v[3]};
    } else {
        s.shape = {1e-3, 0.8e-3, 0.6e-3, 4.0};
    }
    const std::string bad = s.shape.validate();
    if (!bad.empty()) args.fail("--shape", bad);
    s.packet = args.integer("--packet", 0, 0, kMaxInt);
    s.queues = args.integer("--queues", 2, 1, 64);
    s.swap_memory = args.number("--swap-memory", 0);
    if (!(s.swap_memory >= 0 && s.swap_memory <= 9.2e18))
        args.fail("--swap-memory", "'" + args.text("--swap-memory", "") + "' is not a byte count in [0, 9.2e18]");
    s.residency = args.integer("--residency", 0, 0, kMaxInt);
    s.chunk = args.integer("--chunk", 0, 0, kMaxInt);
    s.local = args.integer("--local", 0, 0, 4096);
    s.device = args.text("--device", "");
    s.poison = args.has("--poison");
    s.copy_mib = args.integer("--copy-mib", 256, 1, 1 << 20);
    s.block_cells = args.integer("--block-cells", 0, 0, kMaxInt);
    s.scheme = args.text("--scheme", "euler");
    if (s.scheme != "euler" && s.scheme != "rkl2" && s.scheme != "euler-fct" && s.scheme != "auto")
        args.fail("--scheme", "'" + s.scheme + "' must be euler, rkl2, euler-fct or auto");
    ibd::parse_scheme(s.scheme, s.scheme_id);  // one of the four above
    if (s.scheme != "euler" && s.backend == "cpu")
        args.fail("--scheme", "'" + s.scheme + "' runs on --backend opencl only (the cpu pool engine runs euler)");
    const bool swap_hint = s.packet > 0 || s.swap_memory > 0;
    s.mode = args.text("--mode", swap_hint ? "swapped" : "resident");
    if (s.mode != "resident" && s.mode != "swapped") args.fail("--mode", "must be resident or swapped");
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    const Settings s = parse(argc, argv);
#ifdef _OPENMP
    omp_set_num_threads(static_cast<int>(s.threads));
#endif
    return ibd::cli::report_errors("the particles need", [&] {
        const ibd::JsonObject out = s.precision == "double" ? run<double>(s) : run<float>(s);
        std::printf("%s\n", out.str().c_str());
        return 0;
    });
}
