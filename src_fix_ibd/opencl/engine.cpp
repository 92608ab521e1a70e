// The OpenCL engine: resident and swapped modes over kernels/ibd_diffusion.cl.
#include "opencl/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "ibd/kernel.hpp"
#include "ibd/sweep.hpp"
#include "opencl/ocl.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ibd::ocl {

namespace {

constexpr const char* kKernelFile = "ibd_diffusion.cl";  // two-pass Euler (any grid)
constexpr const char* kFusedFile = "ibd_fused.cl";       // fused Euler and RKL2 (per grid)
constexpr const char* kFctFile = "ibd_fct.cl";           // euler-fct (per grid)
constexpr const char* kStatsFile = "ibd_stats.cl";       // field summaries (per grid, fp64)
constexpr int kSummaryColumns = 6;                       // ibd_stats.cl's output columns
constexpr std::size_t kDefaultPacket = 64;
constexpr std::size_t kMaxChunk = 256;

template <class Real> cl::Buffer device_buffer(const cl::Context& ctx, std::size_t count) {
    return cl::Buffer(ctx, CL_MEM_READ_WRITE, std::max<std::size_t>(count, 1) * sizeof(Real));
}

// Copies `count` particles' fields between the pool and a staging buffer, OpenMP over
// particles; `poison` NaN-fills the source afterwards (debug mode).
template <class Real>
void copy_fields(const Real* from, Real* to, std::size_t count, std::size_t cells, int threads) {
    const long np = static_cast<long>(count);
#pragma omp parallel for schedule(static) num_threads(threads) if (np > 1)
    for (long i = 0; i < np; ++i)
        std::memcpy(to + i * cells, from + i * cells, cells * sizeof(Real));
}

template <class Real> void nan_fill(Real* x, std::size_t count, int threads) {
    const long n = static_cast<long>(count);
    const Real nan = std::numeric_limits<Real>::quiet_NaN();
#pragma omp parallel for schedule(static) num_threads(threads) if (n > 65536)
    for (long i = 0; i < n; ++i) x[i] = nan;
}

}  // namespace

// A resident pool's device fields and summaries, for the fields the pool's host copy lacks
// (ParticlePool::hold_on_device): reads on its own in-order queue, one at a time.
template <class Real> class HeldFields final : public DeviceFields<Real> {
public:
    HeldFields(cl::CommandQueue queue, const cl::Program& program, std::size_t cells, bool shares_storage)
        : queue_(std::move(queue)), gather_(program, "ibd_gather"), cells_(cells), shares_storage_(shares_storage) {}

    // The buffers of the pool's current storage (a resident buffer rebuilt after growth).
    void rebind(cl::Buffer fields, cl::Buffer summary, std::size_t stride) {
        std::lock_guard<std::mutex> lock(mutex_);
        fields_ = std::move(fields);
        summary_ = std::move(summary);
        stride_ = stride;
    }

    void move_field(std::size_t from, std::size_t to) override {
        const std::size_t row = cells_ * sizeof(Real);
        locked([&] {
            queue_.enqueueCopyBuffer(fields_, fields_, from * row, to * row, row);
            queue_.finish();
        });
    }

    bool shares_storage() const override { return shares_storage_; }

    double gather_cells(const std::vector<std::size_t>& index, Real* out) override {
        const std::vector<cl_long> at(index.begin(), index.end());
        locked([&] {
            const cl::Context context = queue_.getInfo<CL_QUEUE_CONTEXT>();
            cl::Buffer where(context, CL_MEM_READ_ONLY, at.size() * sizeof(cl_long));
            cl::Buffer values(context, CL_MEM_WRITE_ONLY, at.size() * sizeof(Real));
            queue_.enqueueWriteBuffer(where, CL_FALSE, 0, at.size() * sizeof(cl_long), at.data());
            gather_.setArg(0, fields_);
            gather_.setArg(1, where);
            gather_.setArg(2, static_cast<int>(at.size()));
            gather_.setArg(3, values);
            queue_.enqueueNDRangeKernel(gather_, cl::NullRange, cl::NDRange(at.size()), cl::NullRange);
            queue_.enqueueReadBuffer(values, CL_TRUE, 0, at.size() * sizeof(Real), out);
        });
        return static_cast<double>(at.size() * (sizeof(cl_long) + sizeof(Real)));
    }

    double fetch_fields(std::size_t first, std::size_t count, Real* to) override {
        const std::size_t row = cells_ * sizeof(Real);
        locked([&] { queue_.enqueueReadBuffer(fields_, CL_TRUE, first * row, count * row, to); });
        return static_cast<double>(count * row);
    }

    // The summaries of particles [first, first + count) (ibd_stats.cl's columns); the bytes moved.
    double fetch_summaries(std::size_t first, std::size_t count, FieldSummary* to) {
        std::vector<double> c[kSummaryColumns];
        locked([&] {
            for (int col = 0; col < kSummaryColumns; ++col) {
                c[col].resize(count);
                queue_.enqueueReadBuffer(summary_, CL_FALSE, (col * stride_ + first) * sizeof(double),
                                         count * sizeof(double), c[col].data());
            }
            queue_.finish();
        });
        for (std::size_t k = 0; k < count; ++k) to[k] = {c[0][k], c[1][k], c[2][k], c[3][k], c[4][k], c[5][k]};
        return static_cast<double>(kSummaryColumns * count * sizeof(double));
    }

private:
    // One command sequence on the queue at a time (threads of the fix may fetch at once); OpenCL
    // errors as std::runtime_error, as the engine's own.
    template <class F> void locked(F&& commands) {
        std::lock_guard<std::mutex> lock(mutex_);
        try {
            commands();
        } catch (const cl::Error& e) {
            throw std::runtime_error(describe(e));
        }
    }

    cl::CommandQueue queue_;
    cl::Kernel gather_;
    cl::Buffer fields_, summary_;
    std::size_t stride_ = 0, cells_;
    bool shares_storage_;
    std::mutex mutex_;
};

// One staging slot of the swapped mode: a pinned host buffer mapped once, the device packet
// buffer and the kernel scratch, on its own in-order queue.
template <class Real> struct Slot {
    cl::CommandQueue queue;
    cl::Buffer pinned, fields, scratch;  // scratch: Impl::scratch_values() reals
    Real* host = nullptr;
    std::size_t capacity = 0, scratch_capacity = 0;  // values
    cl::Event downloaded;
    long packet = -1;  // packet held, -1 none
    std::size_t first = 0, count = 0;
};

template <class Real> struct OpenClEngine<Real>::Impl {
    EngineOptions opt;
    EngineMode mode = EngineMode::Resident;  // opt.mode, parsed once by the constructor
    DeviceChoice dev;
    ProgramCache programs;  // this engine's builds (its own context): freed with the engine
    std::string options;
    cl::Program program;
    cl::Kernel kernel, fill_nan, fill_value;
    // Per grid (built by prepare_programs): the fused Euler / RKL2 kernels and euler-fct.
    int grid = -1;
    bool fused = false;  // the fused kernels fit the device (local memory, n >= 3)
    std::string grid_options;
    cl::Kernel euler_fused, rkl2_fused, fct;
    std::size_t local_mem = 0;
    std::vector<Slot<Real>> slots;
    // A read-only device table and a host mirror of the bytes it holds, so that an advance
    // uploads only the elements that changed since the last one (upload_changes).
    struct Table {
        cl::Buffer buffer;
        std::vector<unsigned char> mirror;  // what the buffer holds
        std::size_t capacity = 0;           // bytes
    };
    // Geometry tables (metric + patch map), uploaded once per (Metric::id(), PatchMap::id()).
    struct Geometry {
        cl::Buffer kface, barea, bpatch, inv_vol, table;
        cl::Buffer volume;      // cell volumes in double (field summaries, ibd_stats.cl)
        int table_stride = 0, table_yoff = 0, table_zoff = 0;
        std::size_t bytes = 0;  // device bytes of these tables
        std::uint64_t used = 0; // the last advance (advances) that used it
    };
    // A pool's plan tables (PoolPlan), keyed by the pool's id() like `residents`.
    struct PlanTables {
        Table params, info, src_cell, src_watts, coef, acc;
        std::uint64_t used = 0;
    };
    // No hook tells the engine that a pool or geometry is gone: an entry no advance used for
    // the last kForgetAfter advances of this engine is dropped (a pool that comes back then
    // uploads its tables whole once, as on its first advance).
    static constexpr std::uint64_t kForgetAfter = 64;
    std::uint64_t advances = 0;
    std::map<std::pair<std::uint64_t, std::uint64_t>, Geometry> geometries;
    std::map<std::uint64_t, PlanTables> plan_tables;
    const Geometry* geo = nullptr;   // the advance in progress's pool's
    PlanTables* tables = nullptr;    // the advance in progress's pool's
    std::size_t fixed_bytes = 0;     // device bytes of all geometries
    double table_bytes = 0;          // host -> device this advance for tables (part of bytes)
    unsigned schemes = 0;            // PoolPlan::schemes of the advance in progress
    std::size_t scratch_per = 0;     // scratch reals per particle of the advance in progress
    std::vector<cl::Buffer> resident_scratch;  // resident mode, one per queue
    std::size_t packet = 0, chunk = 0, local = 0;
    double bytes = 0;  // host <-> device this advance
    // Resident mode: each pool's fields stay in a device buffer between advances, keyed by the
    // pool's id() and rebuilt (everything uploaded) when its storage_generation() changes. Per
    // advance only the slots written on the host since the last one go up, and the slots the
    // engine stepped come down, so the host copy is current after every advance. On a device
    // that shares host memory (CL_DEVICE_HOST_UNIFIED_MEMORY, pocl) the buffer wraps the pool's
    // own storage (CL_MEM_USE_HOST_PTR, zero copy): the same region writes and reads then name
    // the buffer's own host memory, which the driver need not copy (clEnqueueReadBuffer /
    // clEnqueueWriteBuffer on host_ptr + offset, all commands on the buffer finished), and no
    // second copy of the fields exists. Bytes are counted as a discrete device moves them.
    // With device summaries (ibd_stats.cl; fp64 devices) the stepped slots' fields stay on
    // the device after an advance instead: only their summaries come down, and the pool fetches
    // a field when the host reads it (ParticlePool::hold_on_device).
    struct Resident {
        cl::Buffer buffer;
        std::uint64_t generation = 0;
        std::size_t values = 0;         // the buffer covers the pool's capacity
        std::uint64_t synced_epoch = 0; // host writes stamped from here on are not uploaded yet
        cl::Buffer summary;             // kSummaryColumns columns of `stride` doubles
        std::size_t stride = 0;         // the pool's capacity in particles
        std::shared_ptr<HeldFields<Real>> held;
        std::uint64_t used = 0;         // the last advance that used it (forget_unused)
    };
    std::map<std::uint64_t, Resident> residents;
    bool zero_copy = false;
    Resident& resident_for(ParticlePool<Real>& pool);
    void upload_written(ParticlePool<Real>& pool, Resident& r);
    void download_stepped(ParticlePool<Real>& pool, Resident& r);
    void hold_stepped(ParticlePool<Real>& pool, Resident& r, const PoolPlan<Real>& plan);
    void ensure_resident_scratch();
    // Field summaries on the device (kernels/ibd_stats.cl): built per grid where the device has
    // cl_khr_fp64 (`summaries`), with each metric's cell volumes in double.
    bool summaries = false;
    cl::Kernel summary_kernel;

    void log(const std::string& s) const {
        if (opt.verbose) std::cerr << "ibd opencl: " << s << "\n";
    }
    int threads() const { return opt.host_threads > 0 ? opt.host_threads : omp_threads(); }
    static int omp_threads();

    template <class T> cl::Buffer upload_whole(const std::vector<T>& v);
    template <class T> void upload_changes(Table& t, const std::vector<T>& v);
    void forget_unused();

    void upload_geometry(const ParticlePool<Real>& pool);
    void prepare_programs(int n);
    void upload_plan(const ParticlePool<Real>& pool, const PoolPlan<Real>& plan);
    void launch_one(cl::CommandQueue& q, const ParticlePool<Real>& pool, int sch, const cl::Buffer& fields,
                    const cl::Buffer& scratch, std::size_t first, std::size_t count,
                    std::size_t field_first, long done, long steps, int stage, int pstride);
    int max_stages = 0;  // rkl2: most stages of any particle this advance
    std::size_t scratch_values() const { return std::max<std::size_t>(chunk * scratch_per, 1); }
    void size_packets(const ParticlePool<Real>& pool);
    void launch(cl::CommandQueue& q, const ParticlePool<Real>& pool, const cl::Buffer& fields,
                const cl::Buffer& scratch, std::size_t first, std::size_t count,
                std::size_t field_first, long done, long steps, int pstride);
    void run_resident(ParticlePool<Real>& pool, const PoolPlan<Real>& plan);
    void run_swapped(ParticlePool<Real>& pool, const PoolPlan<Real>& plan);
    void run_swapped_in_place(ParticlePool<Real>& pool, const PoolPlan<Real>& plan);
    // Swapped: K sub-steps per residency, the rounds of the advance, the packets of np particles.
    struct SwapRounds {
        long k, rounds, packets;
    };
    SwapRounds swap_rounds(const PoolPlan<Real>& plan, std::size_t np) const {
        const long k = opt.residency_substeps > 0 ? opt.residency_substeps : plan.max_substeps;
        return {k, (plan.max_substeps + k - 1) / k, static_cast<long>((np + packet - 1) / packet)};
    }
    void ensure_slot(Slot<Real>& s, std::size_t particles, std::size_t cells);
    void stage(Slot<Real>& s, ParticlePool<Real>& pool);
    void drain(Slot<Real>& s, ParticlePool<Real>& pool);
};

template <class Real> int OpenClEngine<Real>::Impl::omp_threads() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

template <class Real> OpenClEngine<Real>::OpenClEngine(const EngineOptions& o) : impl_(new Impl) {
    Impl& m = *impl_;
    m.opt = o;
    if (!parse_engine_mode(o.mode, m.mode))
        throw std::invalid_argument("opencl mode must be resident or swapped, not '" + o.mode + "'");
    if (o.queues < 1) throw std::invalid_argument("opencl queues must be >= 1");
    try {
        m.dev = select_device(o.device, &std::cerr);
        const bool dbl = sizeof(Real) == sizeof(double);
        if (dbl && !m.dev.has_fp64)
            throw std::runtime_error("OpenCL device '" + m.dev.device_name +
                                     "' has no cl_khr_fp64: use --precision float");
        m.options = build_options(dbl, o.contract);
        m.program = m.programs.get(m.dev, kKernelFile, m.options);
        m.local_mem = m.dev.device.template getInfo<CL_DEVICE_LOCAL_MEM_SIZE>();
        m.kernel = cl::Kernel(m.program, "ibd_euler_packet");
        m.fill_nan = cl::Kernel(m.program, "ibd_fill_nan");
        m.fill_value = cl::Kernel(m.program, "ibd_fill_value");
        m.slots.resize(static_cast<std::size_t>(o.queues));
        for (Slot<Real>& s : m.slots) s.queue = cl::CommandQueue(m.dev.context, m.dev.device);
        // CPU devices (pocl): one work-item per particle measured fastest (docs/opencl.md).
        m.local = o.local_size ? o.local_size : (m.dev.is_gpu ? 128 : 1);
        // Poison NaN-fills the host copy while the device works: that needs a separate copy. So
        // does IBD_OPENCL_ZERO_COPY=no, which lets the fix's tests run a separate device buffer
        // (the path of a discrete device) on a host-unified one.
        const char* env = std::getenv("IBD_OPENCL_ZERO_COPY");
        const bool env_off = env && (std::strcmp(env, "no") == 0 || std::strcmp(env, "0") == 0 ||
                                     std::strcmp(env, "off") == 0);
        m.zero_copy = o.zero_copy && !o.poison && !env_off &&
                      m.dev.device.template getInfo<CL_DEVICE_HOST_UNIFIED_MEMORY>() == CL_TRUE;
        m.log("device " + m.dev.platform_name + " / " + m.dev.device_name + ", options " +
              m.options);
    } catch (const cl::Error& e) {
        throw std::runtime_error(describe(e));
    }
}

template <class Real> OpenClEngine<Real>::~OpenClEngine() {
    if (!impl_) return;
    try {
        for (Slot<Real>& s : impl_->slots) {
            if (s.host) s.queue.enqueueUnmapMemObject(s.pinned, s.host);
            s.queue.finish();
        }
    } catch (const cl::Error&) {
        // nothing useful to do while destroying
    }
}

template <class Real> EngineInfo OpenClEngine<Real>::info() const {
    const Impl& m = *impl_;
    EngineInfo i;
    i.platform = m.dev.platform_name;
    i.device = m.dev.device_name;
    i.mode = m.opt.mode;
    i.packet = m.packet;
    i.chunk = m.chunk;
    i.local_size = m.local;
    i.queues = m.opt.queues;
    i.residency_substeps = m.opt.residency_substeps;
    i.build_options = m.options;
    i.fixed_device_bytes = m.fixed_bytes;
    i.zero_copy = m.zero_copy;
    if (m.mode == EngineMode::Swapped)
        for (const Slot<Real>& s : m.slots) i.field_device_bytes += s.capacity * sizeof(Real);
    else
        for (const auto& entry : m.residents) i.field_device_bytes += entry.second.values * sizeof(Real);
    return i;
}

// A fresh read-only buffer holding `v` (one element when `v` is empty: kernels need a buffer).
template <class Real>
template <class T>
cl::Buffer OpenClEngine<Real>::Impl::upload_whole(const std::vector<T>& v) {
    cl::Buffer buf(dev.context, CL_MEM_READ_ONLY, std::max<std::size_t>(v.size(), 1) * sizeof(T));
    if (!v.empty()) {
        slots[0].queue.enqueueWriteBuffer(buf, CL_TRUE, 0, v.size() * sizeof(T), v.data());
        bytes += static_cast<double>(v.size() * sizeof(T));
        table_bytes += static_cast<double>(v.size() * sizeof(T));
    }
    return buf;
}

// Brings table `t` to `v`, uploading the runs of elements that differ from the mirror (compared
// bytewise: a -0.0 for a 0.0 goes up) and, when `v` is longer, its tail. Runs closer than
// kMergeGap elements are written as one: fewer commands for a few bytes more. A buffer too small
// is replaced by one with headroom (a growing pool keeps it a while) that first takes the old
// contents on the device, which is no host <-> device traffic.
template <class Real>
template <class T>
void OpenClEngine<Real>::Impl::upload_changes(Table& t, const std::vector<T>& v) {
    constexpr std::size_t kMergeGap = 16;
    const std::size_t n = v.size() * sizeof(T);
    const auto* now = reinterpret_cast<const unsigned char*>(v.data());
    if (n > t.capacity || t.buffer() == nullptr) {
        const std::size_t capacity = std::max<std::size_t>(n + n / 2, sizeof(T));
        cl::Buffer grown(dev.context, CL_MEM_READ_ONLY, capacity);
        if (!t.mirror.empty()) {  // finished before any queue's kernels read the buffer
            slots[0].queue.enqueueCopyBuffer(t.buffer, grown, 0, 0, t.mirror.size());
            slots[0].queue.finish();
        }
        t.buffer = grown;
        t.capacity = capacity;
    }
    std::vector<std::pair<std::size_t, std::size_t>> runs;  // [first, end) in elements
    auto mark = [&](std::size_t first, std::size_t end) {
        if (!runs.empty() && first - runs.back().second < kMergeGap) runs.back().second = end;
        else runs.push_back({first, end});
    };
    const std::size_t common = std::min(n, t.mirror.size()) / sizeof(T);
    for (std::size_t i = 0; i < common; ++i)
        if (std::memcmp(now + i * sizeof(T), t.mirror.data() + i * sizeof(T), sizeof(T)) != 0) mark(i, i + 1);
    if (v.size() > common) mark(common, v.size());
    for (const auto& [first, end] : runs) {
        const std::size_t at = first * sizeof(T), len = (end - first) * sizeof(T);
        slots[0].queue.enqueueWriteBuffer(t.buffer, CL_TRUE, at, len, now + at);
        bytes += static_cast<double>(len);
        table_bytes += static_cast<double>(len);
    }
    t.mirror.assign(now, now + n);
}

// Drops the geometries and plan tables no advance used for kForgetAfter advances.
template <class Real> void OpenClEngine<Real>::Impl::forget_unused() {
    auto stale = [&](std::uint64_t used) { return used + kForgetAfter < advances; };
    for (auto it = geometries.begin(); it != geometries.end();)
        it = stale(it->second.used) ? geometries.erase(it) : std::next(it);
    for (auto it = plan_tables.begin(); it != plan_tables.end();)
        it = stale(it->second.used) ? plan_tables.erase(it) : std::next(it);
    // A pool's fields it still holds stay reachable (HeldFields keeps its buffers); a pool
    // that comes back gets a new buffer (resident_for).
    for (auto it = residents.begin(); it != residents.end();)
        it = stale(it->second.used) ? residents.erase(it) : std::next(it);
}

// The pool's geometry tables, uploaded on the first advance of its (metric, patch map).
template <class Real> void OpenClEngine<Real>::Impl::upload_geometry(const ParticlePool<Real>& pool) {
    ++advances;
    forget_unused();
    Geometry& e = geometries[{pool.metric().id(), pool.map().id()}];
    e.used = advances;
    geo = &e;
    if (e.kface() == nullptr) {
        const Metric& g = pool.metric();
        const std::vector<Real> kf = g.template kface<Real>(), ba = g.template barea<Real>(),
                                iv = g.template inv_volume<Real>();
        const std::vector<unsigned char>& ids = pool.map().ids();
        e.kface = upload_whole(kf);
        e.barea = upload_whole(ba);
        e.inv_vol = upload_whole(iv);
        e.bpatch = upload_whole(ids);
        // The fused kernels read the sweep's re-laid coefficients (sweep.hpp SweepTable).
        const std::shared_ptr<const SweepTable<Real>> st = sweep_table<Real>(pool.metric_ptr());
        const std::vector<Real> tab(st->plane(0), st->plane(0) + st->n() * st->plane_stride());
        e.table = upload_whole(tab);
        e.table_stride = static_cast<int>(st->plane_stride());
        e.table_yoff = static_cast<int>(st->y_offset());
        e.table_zoff = static_cast<int>(st->z_offset());
        e.bytes = (kf.size() + ba.size() + iv.size() + tab.size()) * sizeof(Real) + ids.size();
        if (dev.has_fp64) {
            e.volume = upload_whole(g.volume());
            e.bytes += g.volume().size() * sizeof(double);
        }
    }
    fixed_bytes = 0;
    for (const auto& entry : geometries) fixed_bytes += entry.second.bytes;
}

// The per-grid programs: grid and work-group size are compile-time constants of the fused
// kernels (-D IBD_GRID, -D IBD_LOCAL), so each grid a run uses is built once (and cached).
template <class Real> void OpenClEngine<Real>::Impl::prepare_programs(int n) {
    if (n == grid) return;
    // ibd_fused.cl's local arrays: planes (12 n^2 + n + 1) and boundary faces (24 n^2)
    const std::size_t planes_bytes = (36 * static_cast<std::size_t>(n) * n + n + 1) * sizeof(Real);
    fused = n >= 3 && planes_bytes + 1024 <= local_mem;
    std::ostringstream o;
    o << options << " -D IBD_GRID=" << n << " -D IBD_LOCAL=" << local;
    if (dev.has_fp64 && sizeof(Real) != sizeof(double)) o << " -D IBD_FP64=1";
    grid_options = o.str();
    if (fused) {
        cl::Program f = programs.get(dev, kFusedFile, grid_options);
        euler_fused = cl::Kernel(f, "ibd_euler_fused");
        rkl2_fused = cl::Kernel(f, "ibd_rkl2_stage");
    }
    fct = cl::Kernel();  // built when a plan first asks for euler-fct (upload_plan)
    summaries = dev.has_fp64 && opt.device_summaries;
    if (summaries)
        summary_kernel = cl::Kernel(programs.get(dev, kStatsFile, grid_options), "ibd_field_summary");
    grid = n;
    log("grid " + std::to_string(n) + ": " + (fused ? "fused kernels" : "two-pass euler kernel") +
        ", options " + grid_options);
}

// The plan's tables into the pool's own buffers: only what changed since its last advance.
template <class Real>
void OpenClEngine<Real>::Impl::upload_plan(const ParticlePool<Real>& pool, const PoolPlan<Real>& plan) {
    const std::size_t cells = pool.cells();
    tables = &plan_tables[pool.id()];
    tables->used = advances;
    upload_changes(tables->params, plan.params);
    upload_changes(tables->info, plan.info);
    upload_changes(tables->src_cell, plan.src_cell);
    upload_changes(tables->src_watts, plan.src_watts);
    schemes = plan.schemes;
    max_stages = 0;
    for (std::size_t i = 0; i < plan.info.size(); i += kPoolInfoStride) max_stages = std::max(max_stages, plan.info[i + 4]);
    const bool rkl2 = schemes & (1u << int(PoolScheme::Rkl2));
    const bool fct_used = schemes & (1u << int(PoolScheme::EulerFct));
    if (rkl2 && !fused)
        throw std::runtime_error("opencl: scheme rkl2 needs the fused kernel, which does not fit grid " +
                                 std::to_string(grid) + " on '" + dev.device_name + "' (local memory " +
                                 std::to_string(local_mem) + " B): use scheme euler or backend cpu");
    if (rkl2) upload_changes(tables->coef, plan.coef);
    if (fct_used && fct() == nullptr)
        fct = cl::Kernel(programs.get(dev, kFctFile, grid_options), "ibd_fct_packet");
    if (fct_used) {  // h and 1 / (rho c_p L^3) in the kernel's accumulation type
        if (dev.has_fp64) upload_changes(tables->acc, plan.acc);
        else upload_changes(tables->acc, std::vector<float>(plan.acc.begin(), plan.acc.end()));
    }
    const std::size_t block = static_cast<std::size_t>(grid + 1) * grid * grid;
    scratch_per = 0;
    if (schemes & 1u) scratch_per = fused ? 0 : IBD_SCRATCH_FIELDS * cells;
    if (rkl2) scratch_per = std::max<std::size_t>(scratch_per, IBD_RKL2_SCRATCH_FIELDS * cells);
    if (fct_used) scratch_per = std::max(scratch_per, IBD_FCT_SCRATCH_FIELDS * cells + 3 * block);
}

template <class Real> void OpenClEngine<Real>::Impl::size_packets(const ParticlePool<Real>& pool) {
    const std::size_t field = pool.cells() * sizeof(Real);
    const std::size_t q = slots.size();
    if (mode == EngineMode::Resident) {
        packet = std::max<std::size_t>(pool.size(), 1);
    } else if (opt.packet > 0) {
        packet = opt.packet;
        if (opt.swap_memory > 0 && packet * field * q > opt.swap_memory) {
            std::ostringstream msg;
            msg << "opencl swapped: packet " << packet << " x queues " << q << " x "
                << field << " B per field exceeds swap_memory " << opt.swap_memory << " B";
            throw std::invalid_argument(msg.str());
        }
    } else if (opt.swap_memory > 0) {
        packet = opt.swap_memory / (field * q);
        if (packet == 0) {
            std::ostringstream msg;
            msg << "opencl swapped: swap_memory " << opt.swap_memory << " B holds no packet: "
                << q << " queues need at least " << field * q << " B (one field each)";
            throw std::invalid_argument(msg.str());
        }
    } else {
        packet = kDefaultPacket;
    }
    packet = std::min(packet, std::max<std::size_t>(pool.size(), 1));
    chunk = opt.chunk ? std::min(opt.chunk, packet) : std::min(packet, kMaxChunk);
}

template <class Real>
void OpenClEngine<Real>::Impl::launch(cl::CommandQueue& q, const ParticlePool<Real>& pool,
                                      const cl::Buffer& fields, const cl::Buffer& scratch,
                                      std::size_t first, std::size_t count,
                                      std::size_t field_first, long done, long steps,
                                      int pstride) {
    // Kernel arguments are captured at enqueue time, so one kernel object serves all queues.
    if (opt.poison) {  // stale scratch must never be read: start every packet from NaN
        const std::size_t values = scratch_values();
        fill_nan.setArg(0, scratch);
        fill_nan.setArg(1, static_cast<int>(values));
        q.enqueueNDRangeKernel(fill_nan, cl::NullRange, cl::NDRange(values), cl::NullRange);
    }
    for (std::size_t c0 = 0; c0 < count; c0 += chunk) {
        const std::size_t c = std::min(chunk, count - c0);
        // Each kernel skips the particles of the other schemes.
        for (int sch = 0; sch < 3; ++sch) {
            if (!(schemes & (1u << sch))) continue;
            if (sch == int(PoolScheme::Rkl2)) {  // one launch per stage of each super-step
                for (long s = 0; s < steps; ++s)
                    for (int j = 1; j <= max_stages + 1; ++j)
                        launch_one(q, pool, sch, fields, scratch, first + c0, c, field_first + c0, done, s, j, pstride);
            } else {
                launch_one(q, pool, sch, fields, scratch, first + c0, c, field_first + c0, done, steps, 0, pstride);
            }
        }
    }
}

// One kernel of scheme `sch` over particles [first, first + count); `steps` sub-steps (rkl2: the
// super-step index and `stage` its stage, ibd_rkl2_stage).
template <class Real>
void OpenClEngine<Real>::Impl::launch_one(cl::CommandQueue& q, const ParticlePool<Real>& pool, int sch,
                                          const cl::Buffer& fields, const cl::Buffer& scratch,
                                          std::size_t first, std::size_t count, std::size_t field_first,
                                          long done, long steps, int stage, int pstride) {
    cl::Kernel& k = sch == int(PoolScheme::EulerFct) ? fct
                  : sch == int(PoolScheme::Rkl2)   ? rkl2_fused
                  : fused                          ? euler_fused
                                                   : kernel;
    const bool two_pass = sch == int(PoolScheme::Euler) && !fused;
    int a = 0;
    if (two_pass) k.setArg(a++, pool.n());
    k.setArg(a++, static_cast<int>(done));
    k.setArg(a++, static_cast<int>(steps));
    if (sch == int(PoolScheme::Rkl2)) k.setArg(a++, stage);
    k.setArg(a++, static_cast<int>(first));
    k.setArg(a++, fields);
    k.setArg(a++, static_cast<int>(field_first));
    if (sch != int(PoolScheme::Euler) || two_pass) k.setArg(a++, scratch);
    if (sch != int(PoolScheme::EulerFct) && !two_pass) {
        k.setArg(a++, geo->table);
        k.setArg(a++, geo->table_stride);
        k.setArg(a++, geo->table_yoff);
        k.setArg(a++, geo->table_zoff);
    }
    k.setArg(a++, geo->kface);
    k.setArg(a++, geo->barea);
    k.setArg(a++, geo->bpatch);
    k.setArg(a++, geo->inv_vol);
    k.setArg(a++, tables->params.buffer);
    k.setArg(a++, pstride);
    k.setArg(a++, tables->info.buffer);
    k.setArg(a++, tables->src_cell.buffer);
    k.setArg(a++, tables->src_watts.buffer);
    if (sch == int(PoolScheme::Rkl2)) k.setArg(a++, tables->coef.buffer);
    if (sch == int(PoolScheme::EulerFct)) k.setArg(a++, tables->acc.buffer);
    if (sch != int(PoolScheme::EulerFct) && !two_pass) {  // ibd_fused.cl IBD_LOCAL_ARGS
        const std::size_t n = static_cast<std::size_t>(grid), nn = n * n;
        for (const std::size_t reals : {6 * nn, nn, 2 * nn, nn + n, nn + 1, nn, 24 * nn})
            k.setArg(a++, cl::Local(reals * sizeof(Real)));
    }
    q.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(count * local), cl::NDRange(local));
}

template <class Real> void OpenClEngine<Real>::Impl::ensure_resident_scratch() {
    resident_scratch.resize(slots.size());
    for (cl::Buffer& b : resident_scratch)
        if (b() == nullptr || b.getInfo<CL_MEM_SIZE>() < scratch_values() * sizeof(Real))
            b = device_buffer<Real>(dev.context, scratch_values());
}


// The device buffer of `pool`. A new pool (or one forgotten by forget_unused) starts from its host
// copy: every slot goes up, after whatever it holds on a device came back. After growth (the
// storage moved) a new buffer takes over from the old one without a transfer: on zero copy the
// storage moved the fields (the pool synchronised them first), otherwise the device copies them;
// the slots written since the last sync go up as usual, and held fields stay held.
template <class Real>
typename OpenClEngine<Real>::Impl::Resident& OpenClEngine<Real>::Impl::resident_for(ParticlePool<Real>& pool) {
    Resident& r = residents[pool.id()];
    r.used = advances;
    const std::size_t values = std::max<std::size_t>(pool.capacity(), 1) * pool.cells();
    if (r.buffer() != nullptr && r.generation == pool.storage_generation() && r.values >= pool.size() * pool.cells())
        return r;
    Resident old = std::move(r);
    if (old.buffer() == nullptr) pool.fetch_all();
    r = Resident{};
    r.used = advances;
    r.buffer = zero_copy ? cl::Buffer(dev.context, CL_MEM_READ_WRITE | CL_MEM_USE_HOST_PTR, values * sizeof(Real),
                                      pool.storage())
                         : device_buffer<Real>(dev.context, values);
    r.generation = pool.storage_generation();
    r.values = values;
    if (old.buffer() != nullptr) {
        r.synced_epoch = old.synced_epoch;
        const std::size_t kept = std::min(old.values, values);
        if (!zero_copy) slots[0].queue.enqueueCopyBuffer(old.buffer, r.buffer, 0, 0, kept * sizeof(Real));
        slots[0].queue.finish();
    }
    if (summaries) {
        r.stride = std::max<std::size_t>(pool.capacity(), 1);
        r.summary = device_buffer<double>(dev.context, kSummaryColumns * r.stride);
        r.held = old.held ? old.held
                          : std::make_shared<HeldFields<Real>>(cl::CommandQueue(dev.context, dev.device), program,
                                                               pool.cells(), zero_copy);
        r.held->rebind(r.buffer, r.summary, r.stride);
    }
    return r;
}

// Host -> device: the slots written on the host since the last sync (all after a rebuild).
template <class Real>
void OpenClEngine<Real>::Impl::upload_written(ParticlePool<Real>& pool, Resident& r) {
    const std::uint64_t since = r.synced_epoch;
    r.synced_epoch = pool.next_write_epoch();
    std::vector<char> up(pool.size(), 0);
    for (std::size_t i = 0; i < pool.size(); ++i) {
        if (!pool.written_since(i, since)) continue;
        if (pool.on_host(i)) pool.mark_written(i);  // not stepped here: goes up when it is
        else up[i] = 1;
    }
    const std::size_t row = pool.cells() * sizeof(Real);
    for (std::size_t i = 0; i < pool.size(); ++i) {  // uniform fields: one value each
        Real value;
        if (!up[i] || !pool.take_uniform(i, value)) continue;
        up[i] = 0;
        fill_value.setArg(0, r.buffer);
        fill_value.setArg(1, static_cast<cl_long>(i * pool.cells()));
        fill_value.setArg(2, static_cast<int>(pool.cells()));
        fill_value.setArg(3, value);
        slots[0].queue.enqueueNDRangeKernel(fill_value, cl::NullRange, cl::NDRange(pool.cells()), cl::NullRange);
        bytes += static_cast<double>(sizeof(Real));
    }
    for (const auto& [first, count] : slot_runs(pool.size(), [&](std::size_t i) { return up[i] != 0; })) {
        slots[0].queue.enqueueWriteBuffer(r.buffer, CL_TRUE, first * row, count * row,
                                          pool.storage() + first * pool.cells());
        bytes += static_cast<double>(count * row);
    }
    slots[0].queue.finish();
}

// Device -> host: the slots the engine stepped (the others' device copies did not change).
template <class Real>
void OpenClEngine<Real>::Impl::download_stepped(ParticlePool<Real>& pool, Resident& r) {
    const std::size_t row = pool.cells() * sizeof(Real);
    for (const auto& [first, count] : slot_runs(pool.size(), [&](std::size_t i) { return !pool.on_host(i); })) {
        slots[0].queue.enqueueReadBuffer(r.buffer, CL_TRUE, first * row, count * row,
                                         pool.storage() + first * pool.cells());
        bytes += static_cast<double>(count * row);
    }
}

// The stepped slots stay on the device: their summaries are formed there (ibd_stats.cl) and come
// down (the statistics columns the fix keeps current every thermal step), and the pool holds the
// fields (ParticlePool::hold_on_device).
template <class Real>
void OpenClEngine<Real>::Impl::hold_stepped(ParticlePool<Real>& pool, Resident& r, const PoolPlan<Real>& plan) {
    const auto stepped = slot_runs(pool.size(), [&](std::size_t i) { return !pool.on_host(i); });
    cl::Kernel& k = summary_kernel;
    for (const auto& [first, count] : stepped) {
        int a = 0;
        k.setArg(a++, static_cast<int>(first));
        k.setArg(a++, static_cast<int>(count));
        k.setArg(a++, r.buffer);
        k.setArg(a++, static_cast<int>(first));
        k.setArg(a++, geo->volume);
        k.setArg(a++, geo->kface);
        k.setArg(a++, geo->barea);
        k.setArg(a++, geo->bpatch);
        k.setArg(a++, tables->params.buffer);
        k.setArg(a++, plan.param_stride);
        k.setArg(a++, r.summary);
        k.setArg(a++, static_cast<int>(r.stride));
        slots[0].queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(count), cl::NullRange);
    }
    slots[0].queue.finish();
    for (const auto& [first, count] : stepped) {
        std::vector<FieldSummary> s(count);
        bytes += r.held->fetch_summaries(first, count, s.data());
        for (std::size_t m = 0; m < count; ++m) pool.hold_on_device(r.held, first + m, s[m]);
    }
}

template <class Real>
void OpenClEngine<Real>::Impl::run_resident(ParticlePool<Real>& pool, const PoolPlan<Real>& plan) {
    ensure_resident_scratch();
    Resident& r = resident_for(pool);
    upload_written(pool, r);
    if (opt.poison)  // the stepped slots' host copies, which come back from the device
        for (const auto& [first, count] : slot_runs(pool.size(), [&](std::size_t i) { return !pool.on_host(i); }))
            nan_fill(pool.storage() + first * pool.cells(), count * pool.cells(), threads());
    if (opt.on_device) opt.on_device(0, pool.size());
    // Chunks round-robin over the queues (each queue has its own scratch).
    std::size_t k = 0;
    for (std::size_t first = 0; first < pool.size(); first += chunk, ++k) {
        const std::size_t count = std::min(chunk, pool.size() - first);
        launch(slots[k % slots.size()].queue, pool, r.buffer, resident_scratch[k % slots.size()],
               first, count, first, 0, plan.max_substeps, plan.param_stride);
    }
    for (Slot<Real>& s : slots) s.queue.finish();
    if (summaries) hold_stepped(pool, r, plan);
    else download_stepped(pool, r);
}

template <class Real>
void OpenClEngine<Real>::Impl::ensure_slot(Slot<Real>& s, std::size_t particles, std::size_t cells) {
    const std::size_t need = particles * cells;
    if (s.capacity >= need && s.scratch_capacity >= scratch_values()) return;
    if (s.capacity >= need) {  // only the scratch grows (a scheme with more of it)
        s.scratch = device_buffer<Real>(dev.context, scratch_values());
        s.scratch_capacity = scratch_values();
        return;
    }
    if (s.host) s.queue.enqueueUnmapMemObject(s.pinned, s.host);
    s.queue.finish();
    s.pinned = cl::Buffer(dev.context, CL_MEM_READ_WRITE | CL_MEM_ALLOC_HOST_PTR, need * sizeof(Real));
    s.host = static_cast<Real*>(s.queue.enqueueMapBuffer(
        s.pinned, CL_TRUE, CL_MAP_READ | CL_MAP_WRITE, 0, need * sizeof(Real)));
    s.fields = device_buffer<Real>(dev.context, need);
    s.scratch = device_buffer<Real>(dev.context, scratch_values());
    s.capacity = need;
    s.scratch_capacity = scratch_values();
}

// Pool -> pinned buffer (and poison the pool copy).
template <class Real> void OpenClEngine<Real>::Impl::stage(Slot<Real>& s, ParticlePool<Real>& pool) {
    const std::size_t cells = pool.cells();
    copy_fields(pool.field(s.first), s.host, s.count, cells, threads());
    if (opt.poison) nan_fill(pool.field(s.first), s.count * cells, threads());
}

// Wait for a slot's download, pinned buffer -> pool.
template <class Real> void OpenClEngine<Real>::Impl::drain(Slot<Real>& s, ParticlePool<Real>& pool) {
    if (s.packet < 0) return;
    s.downloaded.wait();
    const std::size_t cells = pool.cells();
    copy_fields(s.host, pool.field(s.first), s.count, cells, threads());
    if (opt.poison) nan_fill(s.host, s.count * cells, threads());
    s.packet = -1;
}

namespace {
// Some particle of [first, first + count) has sub-steps after the first `done` (swapped mode
// skips a packet with none left this round).
template <class Real>
bool substeps_after(const PoolPlan<Real>& plan, std::size_t first, std::size_t count, long done) {
    for (std::size_t i = first; i < first + count; ++i)
        if (plan.info[i * kPoolInfoStride] > done) return true;
    return false;
}
}  // namespace

// Swapped mode on a device that shares host memory (zero copy): the device memory a packet would
// be staged into is host memory, so the kernels run on the pool's own storage, packet by packet
// and round by round as below (a packet's rounds on one in-order queue), with no staging copy
// and no device field buffer at all. Bytes are counted as a discrete device moves them: each
// packet up and down once per residency.
template <class Real>
void OpenClEngine<Real>::Impl::run_swapped_in_place(ParticlePool<Real>& pool, const PoolPlan<Real>& plan) {
    const std::size_t cells = pool.cells(), np = pool.size();
    ensure_resident_scratch();
    const cl::Buffer storage(dev.context, CL_MEM_READ_WRITE | CL_MEM_USE_HOST_PTR,
                             np * cells * sizeof(Real), pool.storage());
    const auto [k, rounds, packets] = swap_rounds(plan, np);
    for (long round = 0; round < rounds; ++round)
        for (long pk = 0; pk < packets; ++pk) {
            const std::size_t first = pk * packet, count = std::min(packet, np - first);
            if (!substeps_after(plan, first, count, round * k)) continue;
            const std::size_t q = static_cast<std::size_t>(pk) % slots.size();
            launch(slots[q].queue, pool, storage, resident_scratch[q], first, count, first, round * k, k,
                   plan.param_stride);
            bytes += 2.0 * static_cast<double>(count * cells * sizeof(Real));
            if (opt.on_device) opt.on_device(first, count);
        }
    for (Slot<Real>& s : slots) s.queue.finish();
}

template <class Real>
void OpenClEngine<Real>::Impl::run_swapped(ParticlePool<Real>& pool, const PoolPlan<Real>& plan) {
    const std::size_t cells = pool.cells(), np = pool.size();
    pool.fetch_all();  // packets are staged from the host copy
    if (zero_copy) return run_swapped_in_place(pool, plan);
    for (Slot<Real>& s : slots) ensure_slot(s, packet, cells);
    const auto [k, rounds, packets] = swap_rounds(plan, np);
    std::size_t next = 0;
    for (long round = 0; round < rounds; ++round) {
        for (long pk = 0; pk < packets; ++pk) {
            const std::size_t first = pk * packet, count = std::min(packet, np - first);
            if (!substeps_after(plan, first, count, round * k)) continue;
            for (Slot<Real>& s : slots)  // the packet may still be in flight from last round
                if (s.packet == pk) drain(s, pool);
            Slot<Real>& s = slots[next++ % slots.size()];
            drain(s, pool);
            s.packet = pk;
            s.first = first;
            s.count = count;
            stage(s, pool);
            const std::size_t b = count * cells * sizeof(Real);
            s.queue.enqueueWriteBuffer(s.fields, CL_FALSE, 0, b, s.host);
            launch(s.queue, pool, s.fields, s.scratch, first, count, 0, round * k, k, plan.param_stride);
            s.queue.enqueueReadBuffer(s.fields, CL_FALSE, 0, b, s.host, nullptr, &s.downloaded);
            s.queue.flush();
            bytes += 2.0 * static_cast<double>(b);
            if (opt.on_device) opt.on_device(first, count);
        }
        if (opt.verbose && rounds > 1)
            log("round " + std::to_string(round + 1) + "/" + std::to_string(rounds));
    }
    for (Slot<Real>& s : slots) drain(s, pool);
}

template <class Real>
PoolAdvanceReport OpenClEngine<Real>::advance(ParticlePool<Real>& pool, double dt) {
    Impl& m = *impl_;
    PoolAdvanceReport rep;
    if (pool.size() == 0) return rep;
    const PoolPlan<Real> plan = pool.plan(dt, this->scheme());
    // Stored heat at the start, for the ledger (see below).
    std::vector<double> e0(pool.size());
    for (std::size_t i = 0; i < pool.size(); ++i)
        if (!pool.on_host(i)) e0[i] = pool.energy(i);
    m.bytes = 0;
    m.table_bytes = 0;
    try {
        m.upload_geometry(pool);
        m.prepare_programs(pool.n());
        m.size_packets(pool);
        m.upload_plan(pool, plan);
        if (m.mode == EngineMode::Resident) m.run_resident(pool, plan);
        else m.run_swapped(pool, plan);
    } catch (const cl::Error& e) {
        throw std::runtime_error(describe(e));
    }
    for (std::size_t i = 0; i < pool.size(); ++i) {
        if (pool.on_host(i)) continue;  // not stepped here (its field came back as it went)
        const long nsub = plan.info[i * kPoolInfoStride];
        double src = 0;
        for (const PointSource& s : pool.sources(i)) src += s.watts;
        Ledger& l = pool.ledger(i);
        double source_in = 0;
        for (long s = 0; s < nsub; ++s) source_in += plan.h[i] * src;
        l.source_J += source_in;
        // The operator is conservative (interior fluxes cancel, kernels/ibd_kernel.h), so the
        // heat that came through the boundary is the change of stored heat minus the sources.
        const double e1 = pool.energy(i);
        l.boundary_J += e1 - e0[i] - source_in;
        rep.particle_substeps += nsub;
        // A non-finite cell makes the stored heat non-finite: the first such particle.
        if (rep.bad_particle < 0 && !std::isfinite(e1)) rep.bad_particle = static_cast<long>(i);
    }
    rep.max_substeps = plan.max_substeps;
    rep.cell_updates = static_cast<double>(plan.sweeps) * static_cast<double>(pool.cells());
    rep.bytes_host_device = m.bytes;
    rep.bytes_tables = m.table_bytes;
    if (rep.bad_particle >= 0) {
        rep.ok = false;
        rep.message = "non-finite temperature in particle " + std::to_string(rep.bad_particle);
    }
    return rep;
}

template class OpenClEngine<double>;
template class OpenClEngine<float>;

}  // namespace ibd::ocl

namespace ibd::ocl {

const char* const kOptionKeywords =
    "mode resident|swapped, device SPEC, packet P, queues Q, swap_memory BYTES, residency K, "
    "chunk C, local L, poison yes|no, contract yes|no, threads T, verbose yes|no, zero_copy yes|no, "
    "summaries yes|no";

namespace {

double number_or_throw(const std::string& key, const std::string& v, double min_value) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || !(x >= min_value) || !std::isfinite(x))
        throw std::invalid_argument("opencl keyword " + key + ": '" + v + "' must be a number >= " +
                                    std::to_string(static_cast<long>(min_value)));
    return x;
}

bool yes_no(const std::string& key, const std::string& v) {
    if (v == "yes" || v == "on" || v == "1") return true;
    if (v == "no" || v == "off" || v == "0") return false;
    throw std::invalid_argument("opencl keyword " + key + ": '" + v + "' must be yes or no");
}

template <class Real> std::unique_ptr<PoolEngine<Real>> make_from_keywords(const EngineKeywords& kw) {
    EngineOptions o;
    for (const auto& [key, value] : kw) set_option(o, key, value);
    return make_engine<Real>(o);
}

}  // namespace

void set_option(EngineOptions& o, const std::string& key, const std::string& v) {
    if (key == "mode") {
        if (EngineMode parsed; !parse_engine_mode(v, parsed))
            throw std::invalid_argument("opencl keyword mode: '" + v + "' must be resident or swapped");
        o.mode = v;
    } else if (key == "device") o.device = v;
    else if (key == "packet") o.packet = static_cast<std::size_t>(number_or_throw(key, v, 1));
    else if (key == "queues") o.queues = static_cast<int>(number_or_throw(key, v, 1));
    else if (key == "swap_memory") o.swap_memory = static_cast<std::size_t>(number_or_throw(key, v, 0));
    else if (key == "residency") o.residency_substeps = static_cast<long>(number_or_throw(key, v, 0));
    else if (key == "chunk") o.chunk = static_cast<std::size_t>(number_or_throw(key, v, 0));
    else if (key == "local") o.local_size = static_cast<std::size_t>(number_or_throw(key, v, 0));
    else if (key == "threads") o.host_threads = static_cast<int>(number_or_throw(key, v, 0));
    else if (key == "poison") o.poison = yes_no(key, v);
    else if (key == "contract") o.contract = yes_no(key, v);
    else if (key == "verbose") o.verbose = yes_no(key, v);
    else if (key == "zero_copy") o.zero_copy = yes_no(key, v);
    else if (key == "summaries") o.device_summaries = yes_no(key, v);
    else throw std::invalid_argument("opencl: unknown keyword '" + key + "' (" + kOptionKeywords + ")");
}

void register_backend() {
    register_pool_backend({"opencl", kOptionKeywords, &make_from_keywords<double>,
                           &make_from_keywords<float>});
}

}  // namespace ibd::ocl
