#include "ibd/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "ibd/integrator.hpp"
#include "ibd/kernel.hpp"
#include "ibd/lumped.hpp"
#include "ibd/operator.hpp"
#include "ibd/pool.hpp"
#include "ibd/properties.hpp"  // [properties hook]
#include "ibd/sweep.hpp"

namespace ibd {

std::string Material::validate() const {
    std::ostringstream msg;
    if (!(k > 0) || !std::isfinite(k)) msg << "conductivity k = " << k << " must be > 0";
    else if (!(rho > 0) || !std::isfinite(rho)) msg << "density rho = " << rho << " must be > 0";
    else if (!(cp > 0) || !std::isfinite(cp)) msg << "heat capacity cp = " << cp << " must be > 0";
    return msg.str();
}

std::string StepEconomy::validate() const {
    std::ostringstream msg;
    if (!(skip_tolerance >= 0) || !std::isfinite(skip_tolerance))
        msg << "skip tolerance " << skip_tolerance << " must be >= 0 K";
    else if (!(lumped_biot >= 0) || !std::isfinite(lumped_biot))
        msg << "lumped Biot threshold " << lumped_biot << " must be >= 0";
    return msg.str();
}

const LumpedCoefficients& ParticleSolver::lumped() const {
    if (!lumped_valid_) {
        lumped_cache_ = lumped_coefficients(*metric_, boundary(), scale());
        lumped_valid_ = true;
    }
    return lumped_cache_;
}

double ParticleSolver::biot() const { return lumped().biot(material().k); }

void ParticleSolver::set_generation(const HeatGeneration& g) {
    const std::string bad = g.validate();
    if (!bad.empty()) throw std::invalid_argument(bad);
    generation_ = g;
}

GenerationCoefficients ParticleSolver::generation_coefficients() const {
    const double s = scale();
    const double volume = metric_->total_volume() * s * s * s;
    return ibd::generation_coefficients(generation_, material().rho, volume);
}

bool parse_precision(const std::string& word, Precision& out) {
    if (word == "double") out = Precision::Double;
    else if (word == "float") out = Precision::Float;
    else return false;
    return true;
}

Vec3 ParticleSolver::cell_position(std::size_t cell) const {
    Vec3 x = metric_->cell_centre(cell);
    for (double& v : x) v *= scale();
    return x;
}

double ParticleSolver::energy_rel_drift() const {
    const double stored = energy();
    const Ledger& l = ledger();
    const double in = l.heat_in();
    const double ref = std::max({std::fabs(l.initial_J), std::fabs(stored), std::fabs(in),
                                 std::numeric_limits<double>::min()});
    return (stored - l.initial_J - in) / ref;
}

namespace {
// Temperature at xi = 0: the central cell (odd n) or the mean of the 8 central cells.
template <class Real> double centre_value(int n, const Real* t) {
    if (n % 2 == 1) return t[cell_index(n, n / 2, n / 2, n / 2)];
    double sum = 0;
    for (int i = n / 2 - 1; i <= n / 2; ++i)
        for (int j = n / 2 - 1; j <= n / 2; ++j)
            for (int k = n / 2 - 1; k <= n / 2; ++k) sum += t[cell_index(n, i, j, k)];
    return sum / 8.0;
}
}  // namespace

template <class Real>
Stats field_stats(const Metric& metric, const OperatorView<Real>& op, const Real* t,
                  double source_watts, double mass_scale) {
    Stats st;
    const std::vector<double>& vol = metric.volume();
    double weighted = 0, total = 0;
    st.min_T = std::numeric_limits<double>::infinity();
    st.max_T = -st.min_T;
    for (std::size_t c = 0; c < metric.cells(); ++c) {
        const double v = t[c];
        weighted += vol[c] * v;
        total += vol[c];
        st.min_T = std::min(st.min_T, v);
        st.max_T = std::max(st.max_T, v);
    }
    st.mean_T = weighted / total;
    st.center_T = centre_value(metric.n(), t);
    st.surface_T = surface_mean_temperature(op, t);
    st.heat_rate_W = boundary_heat_rate(op, t) + source_watts;
    st.energy_J = weighted * mass_scale;  // field_energy's sum, in its order: the same bits
    return st;
}

template <class Real> double field_energy(const Metric& metric, const Real* t, double mass_scale) {
    const std::vector<double>& vol = metric.volume();
    double sum = 0;
    for (std::size_t c = 0; c < metric.cells(); ++c) sum += vol[c] * t[c];
    return sum * mass_scale;
}

template Stats field_stats<double>(const Metric&, const OperatorView<double>&, const double*, double, double);
template Stats field_stats<float>(const Metric&, const OperatorView<float>&, const float*, double, double);
template double field_energy<double>(const Metric&, const double*, double);
template double field_energy<float>(const Metric&, const float*, double);

namespace {

// A view of one slot of a ParticlePool<Real>: every per-particle number the pool stores (field,
// ledger, scale, material, patch values, sources, step limits) is read and written there; the
// solver keeps what only the host's advance uses (generation, economy, caches). The slot index
// is kept current by the pool (ParticlePool::add's owner), and field pointers are taken fresh
// from the pool at each use (its array may grow).
template <class Real> class ParticleSolverT final : public ParticleSolver {
public:
    ParticleSolverT(std::shared_ptr<const Metric> metric, double scale, const Material& material,
                    const Boundary& boundary, std::shared_ptr<PoolRegistry> pools)
        : ParticleSolver(std::move(metric)), pools_(std::move(pools)) {
        check_grid(boundary);
        join(pool_for(boundary.map), scale, material, boundary.values);
    }
    ~ParticleSolverT() override { pool_->remove(slot_); }

    Precision precision() const override {
        return sizeof(Real) == sizeof(double) ? Precision::Double : Precision::Float;
    }

    double scale() const override { return pool_->scale(slot_); }
    const Material& material() const override { return pool_->material(slot_); }
    const Boundary& boundary() const override { return pool_->boundary(slot_); }
    const std::vector<PointSource>& sources() const override { return pool_->sources(slot_); }
    const Ledger& ledger() const override { return pool_->ledger(slot_); }
    double stable_dt() const override {
        if (properties_)  // [properties hook] the largest k over the smallest rho c_p
            return property_step_limits(*metric_, boundary(), material(), *properties_, scale()).stable;
        return pool_->stable_dt(slot_);
    }
    void set_sources(std::vector<PointSource> s) override { pool_->set_sources(slot_, std::move(s)); }
    void set_engine_steps(bool on) override {
        if (on) materialize();  // the engine reads the cells from the pool
        pool_->set_on_host(slot_, !on);
    }
    Scheme auto_choice(double dt) const override { return pool_->auto_choice(slot_, dt); }
    void field_written() override { changed(kUnknown); }

    void set_material(const Material& m) override {
        pool_->set_material(slot_, m);
        lumped_valid_ = false;
    }

    void set_boundary(const Boundary& b) override {
        check_grid(b);
        if (b.map->id() == pool_->map().id()) pool_->set_patch_values(slot_, b.values);
        else move_to(pool_for(b.map), b.values);
        lumped_valid_ = false;
    }

    void fill(double t0) override {
        deferred_ = false;
        pool_->fill(slot_, t0);  // restarts the ledger
        changed(kUniform);
        book_initial_energy();
    }

    void set_field(const std::function<double(const Vec3&)>& f) override {
        deferred_ = false;
        pool_->set_field(slot_, f);  // restarts the ledger
        changed(kUnknown);
        book_initial_energy();
    }

    // The restarted ledger starts from this solver's stored heat, which a c_p table (enthalpy) or
    // the lumped mode (T C) count in their own way (energy()).
    void book_initial_energy() { pool_->ledger(slot_).initial_J = energy(); }

    double value(std::size_t cell) const override {
        if (deferred_) return deferred_value_;
        return pool_->cell_value(slot_, cell);
    }
    void request_cells(const std::vector<std::size_t>& cells) const override {
        if (!deferred_) pool_->request_cells(slot_, cells);
    }

    using ParticleSolver::advance;
    AdvanceResult advance(double dt, Scheme scheme) override {
        return last_advance_ = advance_once(dt, scheme);
    }

    AdvanceResult advance_once(double dt, Scheme scheme) {
        const SchemeEntry* entry = &scheme_entry(scheme);
        const StepPlan how = std::isfinite(dt) && dt > 0 ? plan() : StepPlan::Resolved;
        if (how == StepPlan::Skip) {
            AdvanceResult skipped;  // within the tolerance, no scheme would change the field
            skipped.skipped = true;
            skipped.message = "quiescent";
            return skipped;
        }
        if (properties_) {  // [properties hook] k(T), c_p(T): the explicit stepper of properties.cpp
            Stepper<Real> s = stepper();
            return advance_with_properties(s, *properties_, material(), *metric_, boundary(), scale(), dt, scheme);
        }
        if (how == StepPlan::Lumped) return advance_lumped(dt);
        if (generation_.arrhenius() && std::isfinite(dt) && dt > 0) return advance_with_source(dt, *entry);
        Stepper<Real> s = stepper();
        return run(*entry, s, dt);
    }

    static AdvanceResult run(const SchemeEntry& entry, Stepper<Real>& s, double dt) {
        if constexpr (sizeof(Real) == sizeof(double)) return entry.run_double(s, dt);
        else return entry.run_float(s, dt);
    }

    // A T-dependent source (Arrhenius): the advance is cut into pieces no longer than the source
    // step limit at the field each piece starts from (source_step_limit; docs/method.md, "Heat
    // generated inside particles"), so that a particle heating up takes ever shorter steps and
    // the linearised implicit systems stay positive definite. A runaway whose steps would exceed
    // the sweep limit stops with the hottest cell and its temperature (never with NaN).
    AdvanceResult advance_with_source(double dt, const SchemeEntry& entry) {
        AdvanceResult total;
        double done = 0;
        long pieces = 0;
        while (done < dt && total.ok) {
            Stepper<Real> s = stepper();
            double h = std::min(dt - done, s.dt_source);
            if (dt - done - h <= 1e-9 * dt) h = dt - done;  // no sliver at the end
            if (++pieces > max_sweeps_ || total.sweeps > max_sweeps_) return runaway(total, s.dt_source);
            const AdvanceResult r = run(entry, s, h);
            const long before = total.substeps;
            total.substeps += r.substeps;
            total.sweeps += r.sweeps;
            total.dt_sub = r.dt_sub;
            total.linear_iterations += r.linear_iterations;
            total.linear_rel_residual = std::max(total.linear_rel_residual, r.linear_rel_residual);
            total.linear_recoveries += r.linear_recoveries;
            if (!r.message.empty()) total.message = r.message;
            if (!r.ok) {
                total.ok = false;
                total.bad_cell = r.bad_cell;
                total.bad_substep = r.bad_substep >= 0 ? before + r.bad_substep : -1;
            }
            done += h;
        }
        return total;
    }

    AdvanceResult runaway(AdvanceResult total, double step_limit) const {
        const Real* t = field();
        std::size_t hot = 0;
        for (std::size_t c = 1; c < cells(); ++c)
            if (t[c] > t[hot]) hot = c;
        total.ok = false;
        total.bad_cell = static_cast<long>(hot);
        total.bad_substep = total.substeps;
        std::ostringstream msg;
        msg << "thermal runaway: the heat source's step limit fell to " << step_limit << " s with "
            << double(t[hot]) << " K in cell " << hot << " after " << total.substeps
            << " sub-steps and " << total.sweeps << " sweeps (the limit is " << max_sweeps_ << " per step)";
        total.message = msg.str();
        return total;
    }

    StepPlan plan() const override {
        if (economy_.skip && quiescent(economy_.skip_tolerance)) return StepPlan::Skip;
        if (lumps()) return StepPlan::Lumped;
        return StepPlan::Resolved;
    }

    Stats stats() const override {
        double src = 0;
        for (const PointSource& p : sources()) src += p.watts;
        if (lumped_and_uniform()) return lumped_stats(src);
        materialize();
        Stats st = pool_->stats(slot_);  // from the cells, or a device's summary of them
        if (properties_) {  // [properties hook] rho V H(T) with a c_p table; faces at k(T)
            st.energy_J = energy();
            st.heat_rate_W = src + property_boundary_heat_rate(view(), *metric_, boundary(), scale(), material().k,
                                                               *properties_, field());
        }
        return st;
    }

    // The cell sum, kept until the field or the material changes (a lumped particle asks for it
    // at the start and the end of every step, and the fix's ledger at every output). A lumped
    // particle's uniform field holds T C (heat_capacity): no pass over the cells, which the step
    // would otherwise make for it every time (the cell sum differs from T C by round-off only).
    double energy() const override {
        const double scale = mass_scale();
        if (!(energy_valid_ && energy_scale_ == scale)) {
            energy_ = properties_  // [properties hook] rho V H(T) with a c_p table
                          ? property_energy(*metric_, field(), scale, material().rho * this->scale() * this->scale() * this->scale(), *properties_)
                      : uniform_ == kUniform && lumps() ? static_cast<double>(front()) * heat_capacity()
                                                        : (materialize(), pool_->energy(slot_));
            energy_scale_ = scale;
            energy_valid_ = true;
        }
        return energy_;
    }

    // [properties hook] the tables change what energy() sums: its cache is dropped.
    void set_properties(std::shared_ptr<const PropertyTables> p) override {
        properties_ = p && p->any() ? std::move(p) : nullptr;
        changed(uniform_);
    }

    double generated_rate() const override {
        const GenerationCoefficients g = generation_coefficients();
        if (!g.active()) return 0;
        const double s = scale();
        return ibd::generated_rate(g, field(), metric_->inv_volume<Real>().data(), cells(), s * s * s);
    }

    void pack(double* out) const override {
        materialize();
        pool_->pack(slot_, out);
    }

    void unpack(const double* in) override {
        deferred_ = false;
        pool_->unpack(slot_, in);
        changed(kUnknown);
    }

    std::size_t bytes() const override {
        return pool_->bytes_per_particle() + sources().size() * sizeof(PointSource) + sizeof(*this);
    }

private:
    // Every access to the cells goes through here: a deferred uniform value is written first.
    Real* field() {
        materialize();
        return pool_->field(slot_);
    }
    const Real* field() const {
        materialize();
        return std::as_const(*pool_).field(slot_);  // a read: the slot is not marked written
    }

    // A lumped step leaves its uniform temperature in deferred_value_ instead of writing every
    // cell at every step (the step costs no pass then); the cells are written once something
    // reads or writes them (field(), pack, a move to another pool, an engine stepping it).
    void materialize() const {
        if (!deferred_) return;
        deferred_ = false;
        Real* t = pool_->field(slot_);
        std::fill(t, t + cells(), deferred_value_);
    }
    // The first cell, without writing a deferred field.
    Real front() const { return deferred_ ? deferred_value_ : std::as_const(*pool_).field(slot_)[0]; }

    void check_grid(const Boundary& b) const {
        if (b.map->n() != metric_->n())
            throw std::invalid_argument("boundary map grid does not match the metric grid");
    }

    // The registry's pool for this metric and `map`, or a pool of its own without a registry.
    std::shared_ptr<ParticlePool<Real>> pool_for(const std::shared_ptr<const PatchMap>& map) const {
        if (pools_) return pools_->pool<Real>(metric_, map);
        return std::make_shared<ParticlePool<Real>>(metric_, map);
    }

    void join(std::shared_ptr<ParticlePool<Real>> pool, double scale, const Material& material,
              const std::vector<PatchBc>& values) {
        if (pools_) pools_->before_add(*pool);
        slot_ = pool->add(scale, material, values, &slot_);
        pool_ = std::move(pool);
    }

    // To the pool of another patch map: the slot's state is copied once, the old slot freed.
    void move_to(std::shared_ptr<ParticlePool<Real>> to, const std::vector<PatchBc>& values) {
        materialize();
        const std::shared_ptr<ParticlePool<Real>> from = pool_;
        const std::size_t old = slot_;
        join(std::move(to), from->scale(old), from->material(old), values);
        std::copy(from->field(old), from->field(old) + cells(), field());
        pool_->ledger(slot_) = from->ledger(old);
        pool_->set_sources(slot_, from->sources(old));
        pool_->set_on_host(slot_, from->on_host(old));
        from->remove(old);
    }

    // No sources, a spread of at most `tol` and a boundary that drives nothing beyond `tol`
    // (StepEconomy). With tol = 0: a uniform field whose boundary exchanges nothing stays
    // exactly as it is (every flux is zero to the bit), so skipping it changes nothing.
    bool quiescent(double tol) const {
        for (const PointSource& p : sources())
            if (p.watts != 0) return false;
        if (generation_.active()) return false;
        const Boundary& b = boundary();
        // A field a device holds: its extremes (the same test; holds_within(lo, hi) implies it at
        // every temperature between them), rounded as the pass below rounds the spread.
        if (const FieldSummary* s = deferred_ ? nullptr : pool_->summary(slot_)) {
            const Real lo = static_cast<Real>(s->min_T), hi = static_cast<Real>(s->max_T);
            return hi - lo <= tol && b.holds_within(lo, hi, tol);
        }
        // Necessary (lo <= front <= hi), and it spares the pass over a field in a driving boundary.
        Real lo = front(), hi = lo;
        if (!b.holds_within(lo, lo, tol)) return false;
        if (uniform_ == kUniform) return b.holds_within(lo, hi, tol);  // spread 0, no pass
        const Real* t = field();
        for (std::size_t c = 0; c < cells(); ++c) {
            lo = std::min(lo, t[c]);
            hi = std::max(hi, t[c]);
            if (!(hi - lo <= tol)) return false;  // also false on NaN
        }
        return b.holds_within(lo, hi, tol);
    }

    // Lumped capacitance (ibd/lumped.hpp): the field is made uniform at its energy-equivalent
    // temperature and advanced exactly; the ledger books what the field gained.
    AdvanceResult advance_lumped(double dt) {
        const LumpedCoefficients& c = lumped();
        const double capacity = heat_capacity();
        double src = 0;
        for (const PointSource& p : sources()) src += p.watts;
        const double e0 = energy();
        AdvanceResult r;
        r.lumped = true;
        r.dt_sub = dt;
        double generated = 0;  // J
        double t1 = e0 / capacity;
        if (generation_.arrhenius()) {
            if (!lumped_with_source(c, capacity, src, dt, t1, generated, r)) return r;
        } else {  // a constant generated rate, the same in every cell
            generated = generated_rate() * dt;
            t1 = lumped_step(c, capacity, src + generated / dt, t1, dt);
            r.substeps = 1;
        }
        if (!std::isfinite(t1)) {
            r.ok = false;
            r.bad_cell = 0;
            r.bad_substep = 0;
            r.message = "non-finite lumped temperature";
            return r;
        }
        deferred_value_ = static_cast<Real>(t1);  // the cells are written when read (materialize)
        deferred_ = true;
        pool_->discard(slot_);  // a field a device held, and its summary, are superseded
        changed(kUniform);
        Ledger& ledger = pool_->ledger(slot_);
        ledger.source_J += src * dt;
        ledger.generated_J += generated;
        ledger.boundary_J += energy() - e0 - src * dt - generated;
        return r;
    }

    // Lumped with an Arrhenius source (docs/method.md 2.8, 5.8): pieces no longer than the source
    // step limit, each exact for the source linearised about the piece's start T0,
    //     C dT/dt = a C - k C T,  a C = D + S + G(T0) - G'(T0) T0,  k C = G_conv - G'(T0),
    // T(h) = T0 + (a - k T0) phi, phi = (1 - e^{-k h}) / k; the piece generates
    // [G(T0) - G'(T0) T0] h + G'(T0) int T dt. `t` enters as the start and leaves as the end.
    bool lumped_with_source(const LumpedCoefficients& c, double capacity, double src, double dt,
                            double& t, double& generated, AdvanceResult& r) const {
        const GenerationCoefficients g = generation_coefficients();
        const double s = scale();
        const double volume = metric_->total_volume() * s * s * s;
        double done = 0;
        while (done < dt) {
            const double rate = volume * Kernel<double>::generation_rate(g.q0, g.rho_qa, g.e_over_r, t);
            const double slope = volume * Kernel<double>::generation_slope(g.rho_qa, g.e_over_r, t);
            double h = std::min(dt - done, source_step_limit(slope / volume, capacity / volume));
            if (dt - done - h <= 1e-9 * dt) h = dt - done;
            if (++r.substeps > max_sweeps_) {
                r.ok = false;
                r.bad_cell = 0;
                r.bad_substep = r.substeps;
                std::ostringstream msg;
                msg << "thermal runaway (lumped): the heat source's step limit fell to " << h << " s at "
                    << t << " K after " << r.substeps << " sub-steps";
                r.message = msg.str();
                return false;
            }
            const double a = (c.drive + src + rate - slope * t) / capacity;
            const double k = (c.conductance - slope) / capacity;
            const double kh = k * h;
            const double phi = std::fabs(kh) < 1e-8 ? h * (1 - 0.5 * kh) : -std::expm1(-kh) / k;
            const double excess = std::fabs(kh) < 1e-6 ? h * h * (0.5 - kh / 6) : (h - phi) / k;  // (h - phi) / k
            const double integral = t * h + (a - k * t) * excess;  // int T dt over the piece
            generated += (rate - slope * t) * h + slope * integral;
            t += (a - k * t) * phi;
            done += h;
        }
        return true;
    }

    // A field the lumped mode holds (a function of the state alone, so that the columns do not
    // depend on where a particle has been stepped).
    bool lumped_and_uniform() const {
        if (!lumps()) return false;
        if (uniform_ == kUnknown) {
            uniform_ = kUniform;
            const Real* t = field();
            const Real t0 = t[0];
            for (std::size_t c = 0; c < cells(); ++c)
                if (t[c] != t0) {
                    uniform_ = kNotUniform;
                    break;
                }
        }
        return uniform_ == kUniform;
    }

    // What is known of the field without a pass over it: uniform (set by fill and the lumped
    // step), not uniform, or unknown (after anything else wrote it). The stored heat is kept
    // with it (energy()); both are dropped whenever the field changes.
    enum Uniformity : signed char { kUnknown, kUniform, kNotUniform };
    void changed(Uniformity u) {
        uniform_ = u;
        energy_valid_ = false;
    }

    // Statistics of a lumped (uniform) field without a pass over the boundary: every temperature
    // is T and the heat rate is the lumped model's own, D + S - G T (ibd/lumped.hpp).
    Stats lumped_stats(double source_watts) const {
        Stats st;
        const double t = front();
        st.mean_T = st.min_T = st.max_T = st.center_T = st.surface_T = t;
        const LumpedCoefficients& c = lumped();
        st.heat_rate_W = c.drive + source_watts - c.conductance * t;
        st.energy_J = heat_capacity() * t;  // informative; energy() sums cells
        return st;
    }

    double mass_scale() const override { return pool_->mass_scale(slot_); }

    OperatorView<Real> view() const { return pool_->view(slot_); }

    Stepper<Real> stepper() {
        changed(kUnknown);  // the stepper writes the field
        Stepper<Real> s;
        s.op = view();
        s.t = field();
        s.cells = cells();
        s.inv_vol = metric_->inv_volume<Real>().data();
        s.inv_mass_scale = 1.0 / mass_scale();
        s.sources = &pool_->sources(slot_);
        s.ledger = &pool_->ledger(slot_);
        s.generation = generation_coefficients();
        const double scale = this->scale();
        s.volume_scale = scale * scale * scale;
        s.dt_source = source_step_limit(max_generation_slope(s.generation, field(), cells()),
                                        material().rho * material().cp);
        const StepLimits& lim = pool_->limits(slot_);  // step_limits of this boundary and material
        s.dt_stable = lim.stable;
        s.dt_positive = lim.positive;
        s.parallel = parallel_inside_;
        s.max_sweeps = max_sweeps_;
        s.sweep = sweep_table<Real>(metric_);
        return s;
    }

    std::shared_ptr<PoolRegistry> pools_;   // null: pools of its own
    std::shared_ptr<ParticlePool<Real>> pool_;
    std::size_t slot_ = 0;                  // kept current by pool_ (remove moves slots)
    mutable Uniformity uniform_ = kUnknown;
    mutable bool deferred_ = false;  // the cells still have to be set to deferred_value_
    Real deferred_value_ = 0;
    mutable double energy_ = 0, energy_scale_ = 0;
    mutable bool energy_valid_ = false;
};

}  // namespace

AdvanceResult ParticleSolver::advance(double dt, const std::string& scheme) {
    Scheme id;
    if (!parse_scheme(scheme, id)) throw std::invalid_argument("unknown scheme '" + scheme + "'");
    return advance(dt, id);
}

// Material and scale are validated where they are stored (ParticlePool::add).
std::unique_ptr<ParticleSolver> ParticleSolver::create(Precision precision,
                                                       std::shared_ptr<const Metric> metric,
                                                       double scale, const Material& material,
                                                       const Boundary& boundary,
                                                       std::shared_ptr<PoolRegistry> pools) {
    if (precision == Precision::Float)
        return std::make_unique<ParticleSolverT<float>>(std::move(metric), scale, material, boundary,
                                                        std::move(pools));
    return std::make_unique<ParticleSolverT<double>>(std::move(metric), scale, material, boundary,
                                                     std::move(pools));
}

std::unique_ptr<ParticleSolver> make_solver(MetricCache& metrics, const Shape& shape, int n,
                                            const Material& material, const Boundary& boundary,
                                            Precision precision, const Mat3& k_ratio,
                                            std::shared_ptr<PoolRegistry> pools) {
    const std::string bad = shape.validate();
    if (!bad.empty()) throw std::invalid_argument(bad);
    const ScaledShape s = normalise(shape);
    return ParticleSolver::create(precision, metrics.get(s.unit, n, k_ratio), s.scale,
                                  material, boundary, std::move(pools));
}

}  // namespace ibd
