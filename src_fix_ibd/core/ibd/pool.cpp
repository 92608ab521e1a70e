#include "ibd/pool.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "ibd/fct.hpp"
#include "ibd/integrator.hpp"
#include "ibd/schemes.hpp"
#include "ibd/kernel.hpp"
#include "ibd/sweep.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ibd {

template <class Real>
ParticlePool<Real>::ParticlePool(std::shared_ptr<const Metric> metric,
                                 std::shared_ptr<const PatchMap> map)
    : metric_(std::move(metric)), map_(std::move(map)), cells_(0) {
    if (!metric_ || !map_) throw std::invalid_argument("pool needs a metric and a patch map");
    if (map_->n() != metric_->n())
        throw std::invalid_argument("pool: boundary map grid does not match the metric grid");
    cells_ = metric_->cells();
    for (const double v : metric_->volume()) volume_sum_ += v;  // field_stats' `total`
}

template <class Real>
std::size_t ParticlePool<Real>::add(double scale, const Material& material,
                                    const std::vector<PatchBc>& values, std::size_t* owner) {
    const std::string bad = material.validate();
    if (!bad.empty()) throw std::invalid_argument(bad);
    if (!(scale > 0)) throw std::invalid_argument("particle scale must be > 0");
    if (values.size() != patch_count())
        throw std::invalid_argument("pool: " + std::to_string(values.size()) +
                                    " patch values given, the map has " +
                                    std::to_string(patch_count()) + " (adiabatic + one per rule)");
    const std::size_t i = size();
    before_growth(i + 1);
    const Real* before = field_.data();
    field_.resize((i + 1) * cells_, Real(0));
    note_storage(before);
    patch_.resize((i + 1) * patch_count() * IBD_PATCH_STRIDE, Real(0));
    scale_.push_back(scale);
    limits_.emplace_back();
    material_.push_back(material);
    boundary_.push_back({map_, {}});
    sources_.emplace_back();
    ledger_.emplace_back();
    owner_.push_back(owner);
    on_host_.push_back(0);
    written_.push_back(write_epoch_);
    state_.emplace_back();
    set_patch_values(i, values);  // also computes the limits
    return i;
}

template <class Real> std::size_t ParticlePool<Real>::remove(std::size_t i) {
    const std::size_t last = size() - 1;
    release(i);  // its field goes: not fetched
    if (i != last && held(last)) {  // moved on the device: the slot is held as `last` was
        device_->move_field(last, i);
        state_[i] = std::move(state_[last]);  // held, with its summary and cells
        state_[i].uniform = false;
        ++held_count_;
        written_[i] = written_[last];
        release(last);
    } else if (i != last) {
        const Real* from = field_.data() + last * cells_;
        std::copy(from, from + cells_, overwrite(i));
        state_[i].summary = state_[last].summary;  // the same field
        state_[i].summary_valid = state_[last].summary_valid;
    }
    if (i != last) {
        const std::size_t ps = patch_count() * IBD_PATCH_STRIDE;
        std::copy(patch_.begin() + last * ps, patch_.begin() + (last + 1) * ps,
                  patch_.begin() + i * ps);
        scale_[i] = scale_[last];
        limits_[i] = limits_[last];
        material_[i] = material_[last];
        boundary_[i] = std::move(boundary_[last]);
        sources_[i] = std::move(sources_[last]);
        ledger_[i] = ledger_[last];
        owner_[i] = owner_[last];
        on_host_[i] = on_host_[last];
        if (owner_[i]) *owner_[i] = i;
    }
    const Real* before = field_.data();
    field_.resize(last * cells_);
    note_storage(before);
    patch_.resize(last * patch_count() * IBD_PATCH_STRIDE);
    scale_.pop_back();
    limits_.pop_back();
    material_.pop_back();
    boundary_.pop_back();
    sources_.pop_back();
    ledger_.pop_back();
    owner_.pop_back();
    on_host_.pop_back();
    written_.pop_back();
    state_.pop_back();
    return last;
}

template <class Real> void ParticlePool<Real>::clear() {
    while (size() > 0) remove(size() - 1);
}

template <class Real> void ParticlePool<Real>::set_scale(std::size_t i, double scale) {
    if (!(scale > 0)) throw std::invalid_argument("particle scale must be > 0");
    scale_[i] = scale;
    refresh_limits(i);
}

template <class Real> void ParticlePool<Real>::set_material(std::size_t i, const Material& m) {
    const std::string bad = m.validate();
    if (!bad.empty()) throw std::invalid_argument(bad);
    material_[i] = m;
    refresh_limits(i);
}

template <class Real>
void ParticlePool<Real>::set_patch_values(std::size_t i, const std::vector<PatchBc>& values) {
    if (values.size() != patch_count()) {
        std::ostringstream msg;
        msg << "pool: " << values.size() << " patch values given, the map has " << patch_count()
            << " (adiabatic + one per rule)";
        throw std::invalid_argument(msg.str());
    }
    boundary_[i].values = values;
    const std::vector<Real> packed = boundary_[i].template packed<Real>();
    std::copy(packed.begin(), packed.end(), patch_.begin() + i * packed.size());
    refresh_limits(i);
}

template <class Real>
void ParticlePool<Real>::set_sources(std::size_t i, std::vector<PointSource> s) {
    for (const PointSource& p : s)
        if (p.cell >= cells_) throw std::out_of_range("point source cell outside the grid");
    sources_[i] = std::move(s);
}

template <class Real> void ParticlePool<Real>::clear_sources() {
    for (auto& s : sources_) s.clear();
}

template <class Real> void ParticlePool<Real>::refresh_limits(std::size_t i) {
    // The limits ParticleSolver uses (operator.hpp step_limits), so sub-step counts agree.
    limits_[i] = step_limits(*metric_, boundary_[i], material_[i].k, material_[i].diffusivity(), scale_[i]);
}

template <class Real> long ParticlePool<Real>::substeps(std::size_t i, double dt) const {
    return std::max(1L, static_cast<long>(std::ceil(dt / substep_limit(i) * (1.0 - 1e-12))));
}

template <class Real> double ParticlePool<Real>::mass_scale(std::size_t i) const {
    return material_[i].rho * material_[i].cp * scale_[i] * scale_[i] * scale_[i];
}

template <class Real> OperatorView<Real> ParticlePool<Real>::view(std::size_t i) const {
    return make_view<Real>(*metric_, *map_, patch_.data() + i * patch_count() * IBD_PATCH_STRIDE,
                           material_[i].k, scale_[i]);
}

template <class Real> void ParticlePool<Real>::fill(std::size_t i, double t0) {
    Real* t = overwrite(i);
    std::fill(t, t + cells_, static_cast<Real>(t0));
    state_[i].uniform = true;
    state_[i].uniform_value = static_cast<Real>(t0);
    restart_ledger(i);
}

template <class Real>
void ParticlePool<Real>::set_field(std::size_t i, const std::function<double(const Vec3&)>& f) {
    Real* t = overwrite(i);
    for (std::size_t c = 0; c < cells_; ++c) {
        Vec3 x = metric_->cell_centre(c);
        for (double& v : x) v *= scale_[i];
        t[c] = static_cast<Real>(f(x));
    }
    restart_ledger(i);
}

template <class Real> void ParticlePool<Real>::restart_ledger(std::size_t i) {
    ledger_[i] = Ledger{};
    ledger_[i].initial_J = energy(i);
}

template <class Real> double ParticlePool<Real>::energy(std::size_t i) const {
    if (const FieldSummary* s = summary(i)) return s->weighted * mass_scale(i);  // field_energy's product
    return field_energy(*metric_, field(i), mass_scale(i));
}

// The same statistics as ParticleSolver::stats() (one function serves both). A field a device
// holds gives them from its summary, formed there as field_stats forms them.
template <class Real> Stats ParticlePool<Real>::stats(std::size_t i) const {
    double src = 0;
    for (const PointSource& p : sources_[i]) src += p.watts;
    if (const FieldSummary* s = summary(i)) {
        Stats st;
        st.mean_T = s->weighted / volume_sum_;
        st.min_T = s->min_T;
        st.max_T = s->max_T;
        st.center_T = s->center_T;
        st.surface_T = s->surface_T;
        st.heat_rate_W = s->boundary_rate_W + src;
        st.energy_J = s->weighted * mass_scale(i);
        return st;
    }
    return field_stats(*metric_, view(i), field(i), src, mass_scale(i));
}

template <class Real>
void ParticlePool<Real>::hold_on_device(const std::shared_ptr<DeviceFields<Real>>& device, std::size_t i,
                                        const FieldSummary& s) {
    if (device_ && device_ != device) fetch_all();  // held by another device
    device_ = device;
    copy_fetches_.owner = this;
    SlotState& st = state_[i];
    if (!st.held) ++held_count_;
    st.held = true;
    st.summary = s;
    st.summary_valid = true;
    st.gathered.clear();  // cells of the field before
}

template <class Real>
void ParticlePool<Real>::request_cells(std::size_t i, const std::vector<std::size_t>& cells) const {
    if (held(i)) state_[i].requested.insert(state_[i].requested.end(), cells.begin(), cells.end());
}

template <class Real> void ParticlePool<Real>::gather_requested() const {
    if (held_count_ == 0) return;
    std::lock_guard<std::mutex> lock(*fetch_lock_.m);
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < size(); ++i) {
        std::vector<std::size_t>& r = state_[i].requested;
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
        if (!held(i)) r.clear();
        for (const std::size_t c : r) index.push_back(i * cells_ + c);
    }
    if (index.empty()) return;
    std::vector<Real> values(index.size());
    fetched_bytes_ += device_->gather_cells(index, values.data());
    std::size_t k = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        for (const std::size_t c : state_[i].requested) state_[i].gathered.push_back({c, values[k++]});
        state_[i].requested.clear();
    }
}

template <class Real> Real ParticlePool<Real>::cell_value(std::size_t i, std::size_t cell) const {
    if (held(i))
        for (const auto& [c, v] : state_[i].gathered)
            if (c == cell) return v;
    return field(i)[cell];  // fetches a held field not gathered
}

template <class Real> void ParticlePool<Real>::fetch_held(std::size_t i) const {
    std::lock_guard<std::mutex> lock(*fetch_lock_.m);
    if (!held(i)) return;  // another thread fetched it
    fetched_bytes_ += device_->fetch_fields(i, 1, const_cast<Real*>(field_.data()) + i * cells_);
    release(i);
}

template <class Real> void ParticlePool<Real>::fetch_all() const { fetch_all(true); }

template <class Real> void ParticlePool<Real>::fetch_all(bool counted) const {
    if (held_count_ == 0) return;
    std::lock_guard<std::mutex> lock(*fetch_lock_.m);
    const std::shared_ptr<DeviceFields<Real>> device = device_;  // release() drops device_
    for (const auto& [first, count] : slot_runs(size(), [&](std::size_t i) { return held(i); })) {
        const double moved = device->fetch_fields(first, count, const_cast<Real*>(field_.data()) + first * cells_);
        if (counted) fetched_bytes_ += moved;
        for (std::size_t i = first; i < first + count; ++i) release(i);
    }
}


template <class Real> void ParticlePool<Real>::pack(std::size_t i, double* out) const {
    const Real* t = field(i);
    for (std::size_t c = 0; c < cells_; ++c) out[c] = t[c];
    out[cells_ + 0] = ledger_[i].initial_J;
    out[cells_ + 1] = ledger_[i].boundary_J;
    out[cells_ + 2] = ledger_[i].source_J;
    out[cells_ + 3] = ledger_[i].generated_J;
}

template <class Real> void ParticlePool<Real>::unpack(std::size_t i, const double* in) {
    Real* t = overwrite(i);
    for (std::size_t c = 0; c < cells_; ++c) t[c] = static_cast<Real>(in[c]);
    ledger_[i].initial_J = in[cells_ + 0];
    ledger_[i].boundary_J = in[cells_ + 1];
    ledger_[i].source_J = in[cells_ + 2];
    ledger_[i].generated_J = in[cells_ + 3];
}

const char* pool_scheme_name(PoolScheme s) {
    switch (s) {
        case PoolScheme::Rkl2: return "rkl2";
        case PoolScheme::EulerFct: return "euler-fct";
        default: return "euler";
    }
}

template <class Real> std::string PoolEngine<Real>::scheme_list() const {
    std::string list;
    for (const Scheme s : schemes()) list += (list.empty() ? "" : "|") + std::string(scheme_name(s));
    return list;
}

template <class Real> bool PoolEngine<Real>::runs(Scheme scheme) const {
    const std::vector<Scheme> list = schemes();
    return std::find(list.begin(), list.end(), scheme) != list.end();
}

template <class Real> void PoolEngine<Real>::set_scheme(Scheme scheme) {
    if (!runs(scheme))
        throw std::invalid_argument("backend " + name() + " does not run scheme '" + scheme_name(scheme) +
                                    "' (it runs " + scheme_list() + ")");
    scheme_ = scheme;
}

namespace {

// The scheme particle i of `pool` takes for an advance by dt (ParticlePool::plan).
template <class Real>
PoolScheme particle_scheme(const ParticlePool<Real>& pool, std::size_t i, double dt, Scheme scheme) {
    switch (scheme) {
        case Scheme::Euler: return PoolScheme::Euler;
        case Scheme::Rkl2: return PoolScheme::Rkl2;
        case Scheme::EulerFct: return PoolScheme::EulerFct;
        case Scheme::Auto:  // trbdf2 / implicit-be (which the fix leaves to the host) become rkl2
            return pool.auto_choice(i, dt) == Scheme::Euler ? PoolScheme::Euler : PoolScheme::Rkl2;
        default: throw std::invalid_argument(std::string("pool: no engine runs scheme '") + scheme_name(scheme) + "'");
    }
}

}  // namespace

template <class Real> Scheme ParticlePool<Real>::auto_choice(std::size_t i, double dt) const {
    const OperatorView<Real> op = view(i);
    return schemes::auto_choice(dt, substep_limit(i), stable_dt(i), diffusion_rate(op, 1.0 / mass_scale(i)));
}

template <class Real> PoolPlan<Real> ParticlePool<Real>::plan(double dt, Scheme scheme) const {
    PoolPlan<Real> p;
    const std::size_t np = size();
    const std::size_t ps = patch_count() * IBD_PATCH_STRIDE;
    p.param_stride = static_cast<int>(kPoolParamHead + ps);
    p.params.assign(np * p.param_stride, Real(0));
    p.info.assign(np * kPoolInfoStride, 0);
    p.h.resize(np);
    p.acc.assign(2 * np, 0.0);
    std::vector<PointSource> sorted;
    for (std::size_t i = 0; i < np; ++i) {
        int* info = p.info.data() + i * kPoolInfoStride;
        if (on_host_[i]) {  // no sub-steps, no sources: the euler kernel's empty loop
            info[1] = info[2] = static_cast<int>(p.src_cell.size());
            info[5] = static_cast<int>(PoolScheme::Euler);
            continue;
        }
        const PoolScheme how = particle_scheme(*this, i, dt, scheme);
        const OperatorView<Real> op = view(i);
        long nsub = 0;
        if (how == PoolScheme::Rkl2) {  // advance_rkl2's plan (no T-dependent source here)
            const schemes::Rkl2Plan r = schemes::rkl2_plan(dt, stable_dt(i), std::numeric_limits<double>::infinity());
            nsub = r.super_steps;
            p.h[i] = r.tau;
            info[3] = static_cast<int>(p.coef.size());
            info[4] = r.stages;
            const std::vector<double> k = schemes::rkl2_coefficients(r.stages);
            // Real(mu), Real(nu), Real(mu~ tau), Real(gamma~ tau), as Rkl2Step::combine rounds
            p.coef.push_back(static_cast<Real>(k[0] * r.tau));
            for (std::size_t j = 1; j < k.size(); j += 4)
                p.coef.insert(p.coef.end(), {static_cast<Real>(k[j]), static_cast<Real>(k[j + 1]),
                                             static_cast<Real>(k[j + 2] * r.tau), static_cast<Real>(k[j + 3] * r.tau)});
            p.sweeps += nsub * r.stages;
        } else if (how == PoolScheme::EulerFct) {  // advance_euler_fct's sub-steps
            const double limit = std::min(fct_low_order_limit(op, metric_->inv_volume<Real>().data(), 1.0 / mass_scale(i)),
                                          stable_dt(i));
            nsub = static_cast<long>(std::max(1.0, std::ceil(dt / limit * (1.0 - 1e-12))));
            p.h[i] = dt / nsub;
            p.sweeps += nsub;
        } else {
            nsub = substeps(i, dt);
            p.h[i] = dt / nsub;
            p.sweeps += nsub;
        }
        p.acc[2 * i] = p.h[i];
        p.acc[2 * i + 1] = 1.0 / mass_scale(i);
        Real* row = p.params.data() + i * p.param_stride;
        row[0] = op.flux_scale;
        row[1] = op.area_scale;
        // Same rounding as advance_euler: Real(inv_mass_scale * h) (integrators.cpp).
        row[2] = static_cast<Real>(1.0 / mass_scale(i) * p.h[i]);
        row[3] = static_cast<Real>(1.0 / mass_scale(i));  // Stepper::rate's scale
        std::copy(op.patch, op.patch + ps, row + kPoolParamHead);
        info[0] = static_cast<int>(nsub);
        info[5] = static_cast<int>(how);
        p.schemes |= 1u << static_cast<int>(how);
        // Sorted by cell, stable: each cell adds its sources in the given order, as the sweeps do.
        sorted = sources_[i];
        std::stable_sort(sorted.begin(), sorted.end(),
                         [](const PointSource& a, const PointSource& b) { return a.cell < b.cell; });
        info[1] = static_cast<int>(p.src_cell.size());
        for (const PointSource& s : sorted) {
            p.src_cell.push_back(static_cast<int>(s.cell));
            p.src_watts.push_back(static_cast<Real>(s.watts));
        }
        info[2] = static_cast<int>(p.src_cell.size());
        p.max_substeps = std::max(p.max_substeps, nsub);
    }
    return p;
}

template <class Real> std::size_t ParticlePool<Real>::bytes_per_particle() const {
    return cells_ * sizeof(Real) + patch_count() * IBD_PATCH_STRIDE * sizeof(Real) + sizeof(double) +
           sizeof(StepLimits) + sizeof(Material) + sizeof(Boundary) + patch_count() * sizeof(PatchBc) +
           sizeof(std::vector<PointSource>) + sizeof(Ledger) + sizeof(std::size_t*) + sizeof(char);
}

template <class Real> long first_bad_particle(const ParticlePool<Real>& pool) {
    for (std::size_t i = 0; i < pool.size(); ++i)
        if (first_non_finite(pool.field(i), pool.cells()) >= 0) return static_cast<long>(i);
    return -1;
}

namespace {

// Particles [first, first + count) by forward Euler, all with `nsub` sub-steps: per particle the
// operation sequence of advance_euler (integrators.cpp) on its fused-sweep path, so results are
// bit-identical to ParticleSolver::advance; swept together so that they share the reads of the
// metric's coefficients (EulerSweepGroup).
template <class Real>
void advance_group(ParticlePool<Real>& pool, std::size_t first, int count, long nsub, double dt,
                   const SweepTable<Real>& table) {
    const double h = dt / nsub;
    EulerSweepGroup<Real> group(table);
    Real* fields[kSweepGroup];
    double source_rate[kSweepGroup], heat[kSweepGroup];
    for (int m = 0; m < count; ++m) {
        const std::size_t i = first + m;
        const Real scale = static_cast<Real>(1.0 / pool.mass_scale(i) * h);
        group.add(pool.view(i), table.inv_volume(), scale, pool.sources(i));
        fields[m] = pool.field(i);
        source_rate[m] = 0;
        for (const PointSource& s : pool.sources(i)) source_rate[m] += s.watts;
    }
    for (long step = 0; step < nsub; ++step) {
        group.substep(fields, heat);
        for (int m = 0; m < count; ++m) {
            Ledger& ledger = pool.ledger(first + m);
            ledger.boundary_J += h * heat[m];
            ledger.source_J += h * source_rate[m];
        }
    }
}

// Runs of consecutive particles with the same sub-step count, sweep_group_size at most, and
// small enough that every thread gets at least two groups.
struct Group {
    std::size_t first;
    int count;
    long nsub;
};
template <class Real>
std::vector<Group> make_groups(const ParticlePool<Real>& pool, double dt, int threads) {
    std::vector<Group> groups;
    const long share = static_cast<long>(pool.size()) / (2L * std::max(1, threads));
    const int most = static_cast<int>(
        std::max(1L, std::min<long>(sweep_group_size(pool.n(), sizeof(Real)), share)));
    for (std::size_t i = 0; i < pool.size(); ++i) {
        if (pool.on_host(i)) continue;
        const long nsub = pool.substeps(i, dt);
        if (!groups.empty() && groups.back().first + groups.back().count == i &&
            groups.back().nsub == nsub && groups.back().count < most)
            ++groups.back().count;
        else
            groups.push_back({i, 1, nsub});
    }
    return groups;
}

}  // namespace

template <class Real>
PoolAdvanceReport CpuPoolEngine<Real>::advance(ParticlePool<Real>& pool, double dt) {
    PoolAdvanceReport rep;
    pool.fetch_all();  // fields another engine left on its device, in one batch
    const std::size_t cells = pool.cells();
    long total = 0, worst = 0;
    const std::shared_ptr<const SweepTable<Real>> table = sweep_table<Real>(pool.metric_ptr());
    int threads = threads_;
#ifdef _OPENMP
    if (threads <= 0) threads = omp_get_max_threads();
#else
    threads = 1;
#endif
    const std::vector<Group> groups = make_groups(pool, dt, threads);
    const long ng = static_cast<long>(groups.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1) reduction(+ : total) reduction(max : worst)
    for (long g = 0; g < ng; ++g) {  // scratch: the sweep's per-thread workspaces
        const Group& gr = groups[g];
        advance_group(pool, gr.first, gr.count, gr.nsub, dt, *table);
        total += gr.nsub * gr.count;
        worst = std::max(worst, gr.nsub);
    }
    rep.max_substeps = worst;
    rep.particle_substeps = total;
    rep.cell_updates = static_cast<double>(total) * static_cast<double>(cells);
    rep.bad_particle = first_bad_particle(pool);
    if (rep.bad_particle >= 0) {
        rep.ok = false;
        rep.message = "non-finite temperature in particle " + std::to_string(rep.bad_particle);
    }
    return rep;
}

namespace {

long keyword_integer(const std::string& key, const std::string& value, long min_value) {
    char* end = nullptr;
    const long v = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || *end != '\0' || v < min_value)
        throw std::invalid_argument("backend keyword " + key + ": '" + value +
                                    "' must be an integer >= " + std::to_string(min_value));
    return v;
}

template <class Real> std::unique_ptr<PoolEngine<Real>> make_cpu(const EngineKeywords& kw) {
    int threads = 0;
    for (const auto& [key, value] : kw) {
        if (key == "threads") threads = static_cast<int>(keyword_integer(key, value, 0));
        else throw std::invalid_argument("backend cpu: unknown keyword '" + key + "' (threads N)");
    }
    return std::make_unique<CpuPoolEngine<Real>>(threads);
}

std::mutex& backend_mutex() {
    static std::mutex m;
    return m;
}
std::vector<PoolBackendEntry>& backend_table() {
    static std::vector<PoolBackendEntry> table = {
        {"cpu", "threads N", &make_cpu<double>, &make_cpu<float>},
    };
    return table;
}

}  // namespace

void register_pool_backend(const PoolBackendEntry& entry) {
    std::lock_guard<std::mutex> lock(backend_mutex());
    for (PoolBackendEntry& e : backend_table())
        if (e.name == entry.name) {
            e = entry;
            return;
        }
    backend_table().push_back(entry);
}

const PoolBackendEntry* find_pool_backend(const std::string& name) {
    std::lock_guard<std::mutex> lock(backend_mutex());
    for (const PoolBackendEntry& e : backend_table())
        if (e.name == name) return &e;
    return nullptr;
}

std::string pool_backend_names() {
    std::lock_guard<std::mutex> lock(backend_mutex());
    std::string out;
    for (const PoolBackendEntry& e : backend_table()) out += (out.empty() ? "" : "|") + e.name;
    return out;
}

template <class Real>
std::unique_ptr<PoolEngine<Real>> make_pool_engine(const std::string& backend,
                                                   const EngineKeywords& keywords) {
    const PoolBackendEntry* e = find_pool_backend(backend);
    if (!e)
        throw std::invalid_argument("unknown backend '" + backend + "' (" + pool_backend_names() +
                                    (backend == "opencl" ? "; this build has no OpenCL, or ibd::ocl::register_backend() "
                                                           "was not called"
                                                         : "") + ")");
    if constexpr (sizeof(Real) == sizeof(double)) return e->make_double(keywords);
    else return e->make_float(keywords);
}

template std::unique_ptr<PoolEngine<double>> make_pool_engine<double>(const std::string&,
                                                                      const EngineKeywords&);
template std::unique_ptr<PoolEngine<float>> make_pool_engine<float>(const std::string&,
                                                                    const EngineKeywords&);

template <class Real>
std::map<PoolRegistry::Key, std::shared_ptr<ParticlePool<Real>>>& PoolRegistry::table() {
    if constexpr (sizeof(Real) == sizeof(double)) return double_;
    else return float_;
}

template <class Real>
const std::map<PoolRegistry::Key, std::shared_ptr<ParticlePool<Real>>>& PoolRegistry::table() const {
    if constexpr (sizeof(Real) == sizeof(double)) return double_;
    else return float_;
}

template <class Real>
std::shared_ptr<ParticlePool<Real>> PoolRegistry::pool(const std::shared_ptr<const Metric>& metric,
                                                       const std::shared_ptr<const PatchMap>& map) {
    std::shared_ptr<ParticlePool<Real>>& p = table<Real>()[{metric->id(), map->id()}];
    if (!p) p = std::make_shared<ParticlePool<Real>>(metric, map);
    return p;
}

template <class Real> std::vector<std::shared_ptr<ParticlePool<Real>>> PoolRegistry::pools() const {
    std::vector<std::shared_ptr<ParticlePool<Real>>> out;
    for (const auto& entry : table<Real>()) out.push_back(entry.second);
    return out;
}

template <class Real> void PoolRegistry::before_add(ParticlePool<Real>& pool) {
    if (expected_ == 0) return;  // one at a time (exchange, restart): the vector's own growth
    if (pool.size() == pool.capacity()) pool.reserve(pool.size() + expected_);
    --expected_;
}

std::size_t PoolRegistry::field_bytes() const {
    std::size_t sum = 0;
    for (const auto& entry : double_) sum += entry.second->field_bytes();
    for (const auto& entry : float_) sum += entry.second->field_bytes();
    return sum;
}

void PoolRegistry::gather_requested() const {
    for (const auto& entry : double_) entry.second->gather_requested();
    for (const auto& entry : float_) entry.second->gather_requested();
}

void PoolRegistry::fetch_all() const {
    for (const auto& entry : double_) entry.second->fetch_all();
    for (const auto& entry : float_) entry.second->fetch_all();
}

double PoolRegistry::fetched_bytes() const {
    double sum = 0;
    for (const auto& entry : double_) sum += entry.second->fetched_bytes();
    for (const auto& entry : float_) sum += entry.second->fetched_bytes();
    return sum;
}

template std::shared_ptr<ParticlePool<double>> PoolRegistry::pool<double>(const std::shared_ptr<const Metric>&,
                                                                        const std::shared_ptr<const PatchMap>&);
template std::shared_ptr<ParticlePool<float>> PoolRegistry::pool<float>(const std::shared_ptr<const Metric>&,
                                                                      const std::shared_ptr<const PatchMap>&);
template std::vector<std::shared_ptr<ParticlePool<double>>> PoolRegistry::pools<double>() const;
template std::vector<std::shared_ptr<ParticlePool<float>>> PoolRegistry::pools<float>() const;
template void PoolRegistry::before_add<double>(ParticlePool<double>&);
template void PoolRegistry::before_add<float>(ParticlePool<float>&);

template class ParticlePool<double>;
template class ParticlePool<float>;
template class PoolEngine<double>;
template class PoolEngine<float>;
template class CpuPoolEngine<double>;
template class CpuPoolEngine<float>;
template long first_bad_particle<double>(const ParticlePool<double>&);
template long first_bad_particle<float>(const ParticlePool<float>&);

}  // namespace ibd
