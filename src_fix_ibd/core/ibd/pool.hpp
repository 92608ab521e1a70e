// ParticlePool: many particles of one metric (shape + grid) and one boundary patch map, with
// their fields in the layout the engines (CPU and OpenCL) consume, and the CPU engine. A pool
// slot is the one home of a particle's state: a ParticleSolver made with a PoolRegistry (the
// fix) is a view of one slot (docs/opencl.md "Pool layout").
//
// Layout (docs/opencl.md "Pool layout"): particle-major, cells contiguous,
//     field(i)[c] = data()[i * cells() + c],  c = (x * n + y) * n + z  (kernels/ibd_kernel.h).
// Per-particle values are kept in flat arrays as well: the packed patch table (4 numbers per
// patch, the kernel's `patch` argument), scale, material, ledger, step limits, and point sources
// as compact (cell, watts) vectors.
//
// Typical use from an adapter (one pool per shape + grid + rule list):
//     auto pool = std::make_shared<ibd::ParticlePool<double>>(metric, boundary.map);
//     std::size_t i = pool->add(scale, material, boundary.values);   // index held by the atom
//     pool->fill(i, 300.0);
//     pool->set_sources(i, {{cell, watts}, ...});                     // each thermal step
//     ibd::CpuPoolEngine<double> engine(threads);   // or ibd::ocl::make_engine (opencl/engine.hpp)
//     ibd::PoolAdvanceReport rep = engine.advance(*pool, dt);
//     ibd::Stats st = pool->stats(i);
// Indices are dense: remove(i) moves the last particle into slot i (returns its old index) and
// tells that particle's owner (add's `owner`) its new index.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "ibd/aligned.hpp"
#include "ibd/boundary.hpp"
#include "ibd/metric.hpp"
#include "ibd/object_id.hpp"
#include "ibd/operator.hpp"
#include "ibd/scheme_id.hpp"
#include "ibd/solver.hpp"

namespace ibd {

// The schemes a pool engine may run (docs/opencl.md); ids as stored in the plan.
enum class PoolScheme : int { Euler = 0, Rkl2 = 1, EulerFct = 2 };
const char* pool_scheme_name(PoolScheme s);

// Per-particle parameters the kernels read, one row of `param_stride` numbers per particle
// (layout constants of kernels/ibd_kernel.h):
//   [0] flux_scale = k L h, [1] area_scale = L^2, [2] step_scale = h_sub / (rho c_p L^3),
//   [3] 1 / (rho c_p L^3), [IBD_PARAM_HEAD ..] the packed patch table (IBD_PATCH_STRIDE per patch).
// `info` holds IBD_INFO_STRIDE ints per particle: sub-steps this advance (rkl2: super-steps),
// first source, end of sources (sources sorted by cell, stable), first RKL2 coefficient in
// `coef`, RKL2 stages, scheme (PoolScheme).
template <class Real> struct PoolPlan {
    int param_stride = 0;
    long max_substeps = 0;
    long sweeps = 0;        // residual evaluations of all particles (rkl2: stages)
    unsigned schemes = 0;   // bit (1 << PoolScheme) for each scheme some particle runs
    std::vector<Real> params;
    std::vector<int> info;
    std::vector<int> src_cell;
    std::vector<Real> src_watts;
    std::vector<Real> coef;   // RKL2: mu~_1 tau, then per stage mu, nu, mu~ tau, gamma~ tau
    std::vector<double> acc;  // euler-fct: per particle h (s) and 1 / (rho c_p L^3)
    std::vector<double> h;    // sub-step (rkl2: super-step) of each particle, s
};
constexpr int kPoolParamHead = IBD_PARAM_HEAD;
constexpr int kPoolInfoStride = IBD_INFO_STRIDE;

// Runs [first, first + count) of consecutive slots i < n with keep(i): one transfer per run.
template <class Keep> std::vector<std::pair<std::size_t, std::size_t>> slot_runs(std::size_t n, Keep keep) {
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    for (std::size_t i = 0; i < n; ++i) {
        if (!keep(i)) continue;
        if (!runs.empty() && runs.back().first + runs.back().second == i) ++runs.back().second;
        else runs.push_back({i, 1});
    }
    return runs;
}

// What the host needs of a field an engine left on its device (ParticlePool::hold_on_device):
// the sums and extremes of field_stats, formed as it forms them (docs/opencl.md "Fields on the
// device"), from which stats() and energy() follow without the cells.
struct FieldSummary {
    double weighted = 0;  // sum over cells of unit-shape volume x T: stored heat / (rho c_p L^3)
    double min_T = 0, max_T = 0, center_T = 0, surface_T = 0;
    double boundary_rate_W = 0;  // heat rate through the boundary, sources not included
};

// An engine's device copy of a pool's fields, for the fields the host copy lacks (held slots).
// Thread-safe: several threads of the fix may fetch at once.
template <class Real> class DeviceFields {
public:
    virtual ~DeviceFields() = default;
    // Particles [first, first + count) into `to` (count x cells values); returns the bytes moved.
    virtual double fetch_fields(std::size_t first, std::size_t count, Real* to) = 0;
    // Copies slot `from`'s field into slot `to` on the device (ParticlePool::remove).
    virtual void move_field(std::size_t from, std::size_t to) = 0;
    // out[k] = value at index[k] of the pool's field array (slot * cells + cell); the bytes moved.
    virtual double gather_cells(const std::vector<std::size_t>& index, Real* out) = 0;
    // The device's buffer is the pool's own storage (zero copy): growth of the pool moves the
    // fields with the storage, and a fetch before it is a synchronisation, no transfer.
    virtual bool shares_storage() const = 0;
};

template <class Real> class ParticlePool {
public:
    ParticlePool(std::shared_ptr<const Metric> metric, std::shared_ptr<const PatchMap> map);

    const Metric& metric() const { return *metric_; }
    const std::shared_ptr<const Metric>& metric_ptr() const { return metric_; }
    const PatchMap& map() const { return *map_; }
    const std::shared_ptr<const PatchMap>& map_ptr() const { return map_; }
    int n() const { return metric_->n(); }
    std::size_t cells() const { return cells_; }
    std::size_t size() const { return scale_.size(); }
    std::size_t patch_count() const { return map_->rule_count() + 1; }  // id 0 = adiabatic

    // New particle with field 0; `values` has patch_count() entries (index 0: no rule).
    // `owner`, when given, is where the particle's index is kept: remove() updates it when the
    // particle moves to another slot.
    std::size_t add(double scale, const Material& material, const std::vector<PatchBc>& values,
                    std::size_t* owner = nullptr);
    // Room for `particles` fields in place: adding up to that many then never reallocates (a
    // reallocation holds the old and the new array at once, up to twice the fields).
    void reserve(std::size_t particles) {
        before_growth(particles);
        const Real* before = field_.data();
        field_.reserve(particles * cells_);
        patch_.reserve(particles * patch_count() * IBD_PATCH_STRIDE);
        note_storage(before);
    }
    std::size_t capacity() const { return field_.capacity() / cells_; }
    // Moves the last particle into slot i (and tells its owner); returns the index that moved
    // (size() before - 1).
    std::size_t remove(std::size_t i);
    void clear();

    void set_scale(std::size_t i, double scale);
    void set_material(std::size_t i, const Material& m);
    void set_patch_values(std::size_t i, const std::vector<PatchBc>& values);
    void set_sources(std::size_t i, std::vector<PointSource> s);
    void clear_sources();  // all particles

    double scale(std::size_t i) const { return scale_[i]; }
    const Material& material(std::size_t i) const { return material_[i]; }
    const std::vector<PatchBc>& patch_values(std::size_t i) const { return boundary_[i].values; }
    const std::vector<PointSource>& sources(std::size_t i) const { return sources_[i]; }
    const Boundary& boundary(std::size_t i) const { return boundary_[i]; }

    // Particles an engine leaves as they are this advance (zero sub-steps in plan()): the fix
    // advances skipped, lumped and heat-generating particles on the host (docs/opencl.md).
    void set_on_host(std::size_t i, bool on) { on_host_[i] = on ? 1 : 0; }
    bool on_host(std::size_t i) const { return on_host_[i] != 0; }

    // Writable access marks the slot written on the host (see written_since). Every access
    // brings a field held on a device to the host first (hold_on_device).
    Real* field(std::size_t i) {
        fetch(i);
        return overwrite(i);
    }
    const Real* field(std::size_t i) const {
        fetch(i);
        return field_.data() + i * cells_;
    }
    Real* data() {
        fetch_all();
        std::fill(written_.begin(), written_.end(), write_epoch_);
        for (SlotState& s : state_) s.summary_valid = s.uniform = false;
        return field_.data();
    }
    const Real* data() const {
        fetch_all();
        return field_.data();
    }

    // Fields held on a device (docs/opencl.md "Fields on the device"). An engine that keeps the
    // fields on its device between advances may leave a stepped slot's newer field there: it
    // hands the pool its summary and `device`, which can fetch it. The host copy of a held slot
    // is stale; every host access to its cells (field, data, pack) fetches it first, so no host
    // code can read a stale field. The summary serves energy() and stats() without the cells
    // while the field is unchanged. remove() moves a held field on the device, and growth keeps
    // the holds (the device's own buffer does not move; a buffer that is the storage is
    // synchronised first), so neither brings fields to the host.
    // A slot held by another device is fetched before `device` takes the pool.
    void hold_on_device(const std::shared_ptr<DeviceFields<Real>>& device, std::size_t i,
                        const FieldSummary& summary);
    bool held(std::size_t i) const { return held_count_ > 0 && state_[i].held; }
    std::size_t held_count() const { return held_count_; }
    // The summary of the field as it is now (set by hold_on_device), or null once it changed.
    const FieldSummary* summary(std::size_t i) const {
        return state_[i].summary_valid ? &state_[i].summary : nullptr;
    }
    void fetch_all() const;  // every held field to the host
    // Cells of a held field the host is about to read (a contact patch's probe cells): requested
    // per slot (thread-safe for distinct slots), brought down in one batch per pool by
    // gather_requested, then served by cell_value; a cell not gathered fetches the whole field.
    void request_cells(std::size_t i, const std::vector<std::size_t>& cells) const;
    void gather_requested() const;
    Real cell_value(std::size_t i, std::size_t cell) const;
    // Slot i's field is about to be replaced (a lumped particle's deferred value): a held field
    // is dropped unfetched, the summary forgotten, the slot marked written.
    void discard(std::size_t i) { overwrite(i); }
    // Bytes of fields fetched from a device so far.
    double fetched_bytes() const { return fetched_bytes_; }

    // Host writes, for an engine that keeps the fields on a device between advances: every
    // writable access (field(i), data(), fill, set_field, unpack, add, the slot remove() fills)
    // stamps the slot with the current write epoch. An engine syncing the device takes
    // `since = its last epoch`, uploads the slots written_since(i, since) and keeps
    // next_write_epoch() for the next sync; several engines may sync the same pool.
    bool written_since(std::size_t i, std::uint64_t epoch) const { return written_[i] >= epoch; }
    // The last write of slot i was fill(i, value) and no engine has taken it since: the engine
    // that syncs the slot may set it on the device from the one value instead of uploading the
    // cells. Taking clears it (after an engine steps the slot the field is no longer that value;
    // another engine then uploads the cells).
    bool take_uniform(std::size_t i, Real& value) {
        value = state_[i].uniform_value;
        const bool uniform = state_[i].uniform;
        state_[i].uniform = false;
        return uniform;
    }
    std::uint64_t next_write_epoch() { return ++write_epoch_; }
    void mark_written(std::size_t i) { written_[i] = write_epoch_; }  // still to be uploaded
    // The field array for an engine's own transfers: does not mark slots written.
    Real* storage() { return field_.data(); }

    // Set a field (and restart its ledger).
    void fill(std::size_t i, double t0);
    void set_field(std::size_t i, const std::function<double(const Vec3& body_x)>& f);

    // The kernel's view of particle i (patch table inside the pool).
    OperatorView<Real> view(std::size_t i) const;
    double mass_scale(std::size_t i) const;  // rho c_p L^3
    // Largest explicit sub-step, step_limits(...).explicit_step() (as the euler scheme).
    double substep_limit(std::size_t i) const { return limits_[i].explicit_step(); }
    double stable_dt(std::size_t i) const { return limits_[i].stable; }
    // The scheme `auto` picks for particle i and an advance by dt (schemes::auto_choice, the
    // same choice as ParticleSolver::advance with "auto"): an engine runs euler and rkl2 itself.
    Scheme auto_choice(std::size_t i, double dt) const;
    // step_limits(metric, boundary(i), k, alpha, scale), kept current by the setters.
    const StepLimits& limits(std::size_t i) const { return limits_[i]; }
    // Sub-step count and size for an advance by dt (the euler scheme's rule).
    long substeps(std::size_t i, double dt) const;

    // From the summary while there is one (hold_on_device), else from the cells.
    Stats stats(std::size_t i) const;
    double energy(std::size_t i) const;

    Ledger& ledger(std::size_t i) { return ledger_[i]; }
    const Ledger& ledger(std::size_t i) const { return ledger_[i]; }

    // Migration / restart: field + ledger as doubles (the layout of ParticleSolver::pack, which
    // calls these).
    std::size_t state_size() const { return cells_ + ParticleSolver::kLedgerDoubles; }
    void pack(std::size_t i, double* out) const;
    void unpack(std::size_t i, const double* in);

    // The tables an engine uploads for one advance by dt: per particle the sub-steps of the
    // scheme's rule (euler: the euler scheme's; rkl2 / euler-fct: as advance_rkl2 /
    // advance_euler_fct; auto: `auto_choice`, where it names a scheme the engine cannot run
    // (trbdf2, implicit-be) rkl2).
    PoolPlan<Real> plan(double dt, Scheme scheme = Scheme::Euler) const;

    std::size_t field_bytes() const { return field_.size() * sizeof(Real); }

    // An engine that keeps state for this pool between advances (a device buffer over the
    // fields) keys it by id() and storage_generation(): id() is unique for the process (a copy
    // gets a new one) and the generation changes whenever the field array moves (growth), so
    // neither is ever confused with a reused address.
    std::uint64_t id() const { return id_.value; }
    std::uint64_t storage_generation() const { return generation_; }
    // Bytes held per particle (field + patch table + scalars), metric and sources not included.
    std::size_t bytes_per_particle() const;

private:
    void refresh_limits(std::size_t i);
    void restart_ledger(std::size_t i);
    void note_storage(const Real* before) {
        if (field_.data() != before) ++generation_;
    }
    // Slot i's cells for writing them all: a held field is dropped, not fetched.
    Real* overwrite(std::size_t i) {
        release(i);
        written_[i] = write_epoch_;
        state_[i].summary_valid = state_[i].uniform = false;
        return field_.data() + i * cells_;
    }
    void fetch(std::size_t i) const {
        if (held(i)) fetch_held(i);
    }
    void fetch_held(std::size_t i) const;
    void release(std::size_t i) const {  // the host copy is current (or about to be overwritten)
        if (!held(i)) return;
        state_[i].held = false;
        state_[i].gathered.clear();
        state_[i].requested.clear();
        if (--held_count_ > 0) return;
        device_.reset();
        copy_fetches_.owner = nullptr;
    }
    // Growth moves the field array: fields held in a buffer that is the storage itself are
    // synchronised first (the move then carries them); a device's own buffer keeps its fields.
    void before_growth(std::size_t particles) {
        if (held_count_ > 0 && particles > capacity() && device_->shares_storage()) fetch_all(false);
    }
    void fetch_all(bool counted) const;

    // Declared first, so copied first: a copy of a pool holding fields on a device fetches
    // them into the original before the other members are copied (the copy holds nothing).
    struct CopyFetches {
        const ParticlePool* owner = nullptr;  // set while fields are held
        CopyFetches() = default;
        CopyFetches(const CopyFetches& o) {
            if (o.owner) o.owner->fetch_all();
        }
        CopyFetches& operator=(const CopyFetches& o) {
            if (o.owner) o.owner->fetch_all();
            return *this;
        }
    };
    mutable CopyFetches copy_fetches_;
    struct UniqueId {  // a fresh value for every pool, copies and assigned pools included
        std::uint64_t value;
        UniqueId() : value(next_object_id()) {}
        UniqueId(const UniqueId&) : UniqueId() {}
        UniqueId& operator=(const UniqueId&) {
            value = next_object_id();
            return *this;
        }
    };
    UniqueId id_;
    std::uint64_t generation_ = 0;
    std::vector<std::uint64_t> written_;  // per slot: write epoch of the last host write
    std::uint64_t write_epoch_ = 1;

    std::shared_ptr<const Metric> metric_;
    std::shared_ptr<const PatchMap> map_;
    std::size_t cells_;
    AlignedVector<Real> field_;  // 64-byte aligned: whole cache lines for the sweep
    std::vector<Real> patch_;  // [particle][patch_count * IBD_PATCH_STRIDE]
    std::vector<double> scale_;
    std::vector<StepLimits> limits_;
    std::vector<Material> material_;
    std::vector<Boundary> boundary_;  // map_ and the particle's patch values
    std::vector<std::vector<PointSource>> sources_;
    std::vector<Ledger> ledger_;
    std::vector<std::size_t*> owner_;  // add's `owner` (may be null)
    std::vector<char> on_host_;
    // Device holds (hold_on_device); mutable: a read of a held field fetches it.
    // Per slot: whether a device holds its field, the summary of the field as it is, the fill it
    // was last written with, and cells requested from / gathered off a held field. Mutable: a read
    // of a held field fetches it.
    struct SlotState {
        bool held = false;
        bool summary_valid = false;
        FieldSummary summary;
        bool uniform = true;  // take_uniform (a new slot is the zero field)
        Real uniform_value = 0;
        std::vector<std::size_t> requested;                   // request_cells
        std::vector<std::pair<std::size_t, Real>> gathered;   // cell, value
    };
    mutable std::vector<SlotState> state_;
    mutable std::size_t held_count_ = 0;
    mutable std::shared_ptr<DeviceFields<Real>> device_;
    mutable double fetched_bytes_ = 0;
    double volume_sum_ = 0;  // sum of the unit-shape cell volumes, in field_stats' order
    struct FetchLock {  // one fetch at a time (threads of the fix); copies get their own
        std::unique_ptr<std::mutex> m = std::make_unique<std::mutex>();
        FetchLock() = default;
        FetchLock(const FetchLock&) : FetchLock() {}
        FetchLock& operator=(const FetchLock&) { return *this; }
    };
    FetchLock fetch_lock_;
};

// The pools of one owner (the fix): one per (metric, patch map, precision), made on first use.
// Solvers made with a registry (ParticleSolver::create) live in its pools; a pool stays alive
// while a solver of it does.
class PoolRegistry {
public:
    template <class Real>
    std::shared_ptr<ParticlePool<Real>> pool(const std::shared_ptr<const Metric>& metric,
                                             const std::shared_ptr<const PatchMap>& map);
    // Every pool of this precision, by (metric id, map id).
    template <class Real> std::vector<std::shared_ptr<ParticlePool<Real>>> pools() const;
    // `count` particles are about to be added (the fix's create_missing): a pool that must grow
    // for one of them grows once for all that are still expected, so that no pool holds its old
    // and its grown array at once per doubling (room not yet written is not resident).
    void expect(std::size_t count) { expected_ = count; }
    // Called by a solver before it adds itself to `pool`.
    template <class Real> void before_add(ParticlePool<Real>& pool);
    std::size_t field_bytes() const;  // every pool's fields
    // Bytes fetched from devices so far, every pool (ParticlePool::hold_on_device), and every
    // held field to the host in one batch per pool (before a pass that reads many).
    double fetched_bytes() const;
    void fetch_all() const;
    void gather_requested() const;  // every pool's requested cells (ParticlePool::request_cells)

private:
    using Key = std::pair<std::uint64_t, std::uint64_t>;
    template <class Real> std::map<Key, std::shared_ptr<ParticlePool<Real>>>& table();
    template <class Real> const std::map<Key, std::shared_ptr<ParticlePool<Real>>>& table() const;
    std::map<Key, std::shared_ptr<ParticlePool<double>>> double_;
    std::map<Key, std::shared_ptr<ParticlePool<float>>> float_;
    std::size_t expected_ = 0;
};

// What one advance of a whole pool did.
struct PoolAdvanceReport {
    long max_substeps = 0;        // largest sub-step count of any particle
    long particle_substeps = 0;   // sum over particles
    double cell_updates = 0;      // particle_substeps * cells
    double bytes_host_device = 0; // bytes copied between host and device (0 on the CPU)
    double bytes_tables = 0;      // of those, the engine's plan and geometry tables (the rest: fields)
    bool ok = true;
    long bad_particle = -1;       // first particle with a non-finite value
    std::string message;
};

// Engine interface: advance(pool, dt) on some backend (docs/opencl.md).
template <class Real> class PoolEngine {
public:
    virtual ~PoolEngine() = default;
    virtual std::string name() const = 0;
    // Advances every particle by dt with the scheme set by set_scheme (default euler).
    virtual PoolAdvanceReport advance(ParticlePool<Real>& pool, double dt) = 0;
    // The schemes this engine runs (the fix checks its scheme keyword here).
    virtual std::vector<Scheme> schemes() const { return {Scheme::Euler}; }
    std::string scheme_list() const;  // "euler|..." for messages
    bool runs(Scheme scheme) const;
    // Throws std::invalid_argument naming the scheme and those the engine runs.
    void set_scheme(Scheme scheme);
    Scheme scheme() const { return scheme_; }

private:
    Scheme scheme_ = Scheme::Euler;
};

// The OpenMP CPU engine: forward Euler with each particle's own sub-cycling, OpenMP over
// particles with per-thread scratch, the same kernel calls as ParticleSolver::advance (results
// are bit-identical). threads <= 0: the OpenMP default. Updates each particle's ledger; leaves
// particles on_host() as they are.
template <class Real> class CpuPoolEngine final : public PoolEngine<Real> {
public:
    explicit CpuPoolEngine(int threads = 0) : threads_(threads) {}
    std::string name() const override { return "cpu"; }
    PoolAdvanceReport advance(ParticlePool<Real>& pool, double dt) override;

private:
    int threads_;
};

// Backends by keyword: "cpu" is built in; the OpenCL library adds "opencl"
// when ibd::ocl::register_backend() is called (opencl/engine.hpp). An adapter parses
// `backend NAME key value ...` into a name and keyword list and calls make_pool_engine.
using EngineKeywords = std::vector<std::pair<std::string, std::string>>;
template <class Real>
using EngineCreator = std::unique_ptr<PoolEngine<Real>> (*)(const EngineKeywords&);
struct PoolBackendEntry {
    std::string name;
    std::string keywords;  // for messages, e.g. "threads N"
    EngineCreator<double> make_double;
    EngineCreator<float> make_float;
};
void register_pool_backend(const PoolBackendEntry& entry);  // replaces one of the same name
const PoolBackendEntry* find_pool_backend(const std::string& name);
std::string pool_backend_names();  // "cpu|opencl"
// Throws std::invalid_argument naming an unknown backend or keyword.
template <class Real>
std::unique_ptr<PoolEngine<Real>> make_pool_engine(const std::string& backend,
                                                   const EngineKeywords& keywords = {});

// Index of the first particle with a non-finite value, or -1.
template <class Real> long first_bad_particle(const ParticlePool<Real>& pool);

}  // namespace ibd
