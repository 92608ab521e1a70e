// One particle's temperature field and its time stepping. The state lives in one slot of a
// ParticlePool (pool.hpp): the solver is a view of that slot.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ibd/boundary.hpp"
#include "ibd/generation.hpp"
#include "ibd/lumped.hpp"
#include "ibd/metric.hpp"
#include "ibd/scheme_id.hpp"

namespace ibd {

struct Material {
    double k = 1;    // W/(m K)
    double rho = 1;  // kg/m^3
    double cp = 1;   // J/(kg K)
    double diffusivity() const { return k / (rho * cp); }
    std::string validate() const;  // empty when valid
};

// A heat source (or sink, watts < 0) in one cell: the hook for contact heat.
struct PointSource {
    std::size_t cell = 0;
    double watts = 0;
};

// Per-particle temperature statistics (the fix's per-atom columns, in this order).
struct Stats {
    double mean_T = 0, min_T = 0, max_T = 0, center_T = 0, surface_T = 0;
    double heat_rate_W = 0;  // net heat entering (boundary + sources) at the current field
    double energy_J = 0;     // sum rho c_p V T
};

// Heat bookkeeping since the field was set.
struct Ledger {
    double initial_J = 0;   // stored heat when the field was set
    double boundary_J = 0;  // entered through the boundary
    double source_J = 0;    // entered through point sources
    double generated_J = 0; // generated inside (HeatGeneration: volumetric and Arrhenius)
    double heat_in() const { return boundary_J + source_J + generated_J; }
};

// Most kernel sweeps (sub-steps x stages) one advance may take. A step that would need more is
// refused with the number, before any work: the counts cannot overflow, and an absurd dt (or a
// t_end of 1e20) ends with a message instead of one huge step or a run that never ends.
constexpr long kDefaultMaxSweeps = 10000000;

// How a particle is treated in one advance: stepped on its grid, left as it is (quiescent), or
// advanced as one lumped temperature (StepEconomy). The order is that of the fix's counts
// f_ID[7..9] (resolved, skipped, lumped).
enum class StepPlan { Resolved, Skip, Lumped };

struct AdvanceResult {
    long substeps = 0;  // time steps taken
    long sweeps = 0;    // operator applications
    double dt_sub = 0;  // last sub-step
    bool ok = true;     // false: non-finite value found
    long bad_cell = -1;
    long bad_substep = -1;
    std::string message;
    // Implicit schemes: Krylov iterations summed over the sub-steps, and the largest relative
    // linear residual ||rhs - L x|| / ||rhs|| of any sub-step (0 for explicit schemes).
    long linear_iterations = 0;
    double linear_rel_residual = 0;
    // Implicit schemes: solves that needed a recovery (breakdown restart, stronger ILUT, split
    // step); what was done is in `message`.
    long linear_recoveries = 0;
    bool skipped = false;  // quiescent: the field was left as it is (StepEconomy)
    bool lumped = false;   // advanced as one lumped temperature (StepEconomy)
    StepPlan plan() const { return skipped ? StepPlan::Skip : lumped ? StepPlan::Lumped : StepPlan::Resolved; }
};

// Work a particle may leave out (docs/performance.md). The defaults change nothing:
// a skip with tolerance 0 happens only when every scheme would leave the field exactly as it is.
struct StepEconomy {
    // Not stepped while quiescent: no point source, internal spread max - min <= skip_tolerance
    // (K), and no boundary face driving heat by more than skip_tolerance (Boundary::holds_within).
    // The frozen field then differs from the stepped one by at most the spread (maximum principle).
    bool skip = true;
    double skip_tolerance = 0;
    // > 0: a particle whose Biot number (LumpedCoefficients::biot) is below this is advanced as one
    // uniform temperature (lumped capacitance, exact exponential step). 0 = always resolved.
    double lumped_biot = 0;
    std::string validate() const;  // empty when valid
};

// [properties hook] Temperature-dependent k(T), c_p(T) tables (ibd/properties.hpp).
struct PropertyTables;

enum class Precision { Double, Float };
bool parse_precision(const std::string& word, Precision& out);

class PoolRegistry;

// A particle: one slot of a ParticlePool (pool.hpp), which holds its field, ledger, scale,
// material, patch values and sources. Made with a registry (the fix), the slot is in the
// registry's pool of its (metric, patch map, precision), so that a pool engine advances the
// particles where they are; without one, in a pool of its own (ibd-solo, tests, copies).
class ParticleSolver {
public:
    static std::unique_ptr<ParticleSolver> create(Precision precision,
                                                  std::shared_ptr<const Metric> metric,
                                                  double scale, const Material& material,
                                                  const Boundary& boundary,
                                                  std::shared_ptr<PoolRegistry> pools = nullptr);
    virtual ~ParticleSolver() = default;
    ParticleSolver(const ParticleSolver&) = delete;
    ParticleSolver& operator=(const ParticleSolver&) = delete;

    virtual Precision precision() const = 0;
    const Metric& metric() const { return *metric_; }
    const std::shared_ptr<const Metric>& metric_ptr() const { return metric_; }
    virtual double scale() const = 0;
    virtual const Material& material() const = 0;
    virtual const Boundary& boundary() const = 0;
    std::size_t cells() const { return metric_->cells(); }

    // A boundary on another patch map moves the particle to that map's pool (one copy).
    virtual void set_boundary(const Boundary& b) = 0;
    virtual void set_material(const Material& m) = 0;
    void set_economy(const StepEconomy& e) { economy_ = e; }
    // Lumped view of the current boundary (cached until the boundary or material changes).
    const LumpedCoefficients& lumped() const;
    const StepEconomy& economy() const { return economy_; }
    // Biot number of the particle's current boundary (infinite with a Dirichlet face).
    double biot() const;
    // The lumped mode holds for this boundary (StepEconomy::lumped_biot): advance() treats the
    // particle as one temperature unless it is quiescent.
    bool lumps() const {  // never with property tables (properties.hpp)
        return economy_.lumped_biot > 0 && !properties_ && biot() < economy_.lumped_biot;
    }
    // rho c_p L^3 (the unit shape's cell volumes times this are the cells' heat capacities) and
    // rho c_p V of the whole grid, J/K.
    virtual double mass_scale() const = 0;
    double heat_capacity() const { return mass_scale() * metric_->total_volume(); }
    virtual void set_sources(std::vector<PointSource> s) = 0;
    virtual const std::vector<PointSource>& sources() const = 0;
    // Heat generated inside (generation.hpp); booked in Ledger::generated_J. Throws
    // std::invalid_argument on invalid values (HeatGeneration::validate).
    void set_generation(const HeatGeneration& g);
    const HeatGeneration& generation() const { return generation_; }
    // The kernel operands of generation() for this particle's density and volume.
    GenerationCoefficients generation_coefficients() const;
    // Heat generated per second at the current field, W.
    virtual double generated_rate() const = 0;
    // [properties hook] k(T), c_p(T) tables (ibd/properties.hpp; null: the Material's
    // constants). Set before fill()/set_field()/unpack(): with a c_p table the stored heat is
    // rho V H(T). Such a particle runs the schemes of property_scheme_error (others throw
    // std::invalid_argument) and is never lumped.
    virtual void set_properties(std::shared_ptr<const PropertyTables> p) = 0;
    const std::shared_ptr<const PropertyTables>& properties() const { return properties_; }

    // Set the field (and restart the ledger).
    virtual void fill(double t0) = 0;
    virtual void set_field(const std::function<double(const Vec3& body_x)>& f) = 0;
    virtual double value(std::size_t cell) const = 0;
    // Cells value() will be asked for soon (a contact patch's probe cells): where a device holds
    // the field, only these come to the host (PoolRegistry::gather_requested).
    virtual void request_cells(const std::vector<std::size_t>& cells) const = 0;
    // Body-frame position of a cell centre for this particle's size.
    Vec3 cell_position(std::size_t cell) const;

    // Forward Euler stability limit 2 / (Gershgorin bound), seconds.
    virtual double stable_dt() const = 0;
    // Advance by dt with the named scheme (see integrator.hpp), sub-cycling as the scheme needs.
    // Quiescent particles are left as they are and low-Biot ones lumped (StepEconomy, plan()).
    virtual AdvanceResult advance(double dt, Scheme scheme = Scheme::Euler) = 0;
    // The same by the user's word (tests and tools that name schemes); std::invalid_argument
    // "unknown scheme 'name'" for a name not in the table.
    AdvanceResult advance(double dt, const std::string& scheme);
    // How advance() will treat the particle now (pool engines stage only `Resolved` ones).
    using StepPlan = ibd::StepPlan;
    virtual StepPlan plan() const = 0;
    // A pool engine advancing this particle's pool (the fix's backend opencl) steps it only when
    // `on`; otherwise the host advances it with advance() (ParticlePool::set_on_host).
    virtual void set_engine_steps(bool on) = 0;
    // The scheme "auto" picks for this particle and an advance by dt (ParticlePool::auto_choice).
    virtual Scheme auto_choice(double dt) const = 0;
    // A pool engine wrote the field: what is known of it without a pass is dropped.
    virtual void field_written() = 0;

    // OpenMP over the cells of this one particle (ibd-solo); the fix parallelises over
    // particles instead and leaves this off.
    void set_parallel_inside(bool on) { parallel_inside_ = on; }
    // Most kernel sweeps one advance may take (default kDefaultMaxSweeps); a step that needs
    // more is refused with ok = false and the number.
    void set_max_sweeps(long n) { max_sweeps_ = n; }
    // The result of the last advance() (its message names the cause of a failure).
    const AdvanceResult& last_advance() const { return last_advance_; }

    virtual Stats stats() const = 0;
    virtual double energy() const = 0;
    virtual const Ledger& ledger() const = 0;
    // (stored - initial - boundary - source - generated) / scale, scale = max(|initial|, |stored|, heat in).
    double energy_rel_drift() const;

    // State for migration and restart: the field and the ledger, as doubles.
    std::size_t state_size() const { return cells() + kLedgerDoubles; }
    static constexpr std::size_t kLedgerDoubles = 4;  // initial, boundary, source, generated
    virtual void pack(double* out) const = 0;
    virtual void unpack(const double* in) = 0;
    // Bytes this particle owns (its pool slot, sources, the solver itself), metric not included.
    virtual std::size_t bytes() const = 0;

protected:
    explicit ParticleSolver(std::shared_ptr<const Metric> metric) : metric_(std::move(metric)) {}
    std::shared_ptr<const Metric> metric_;
    HeatGeneration generation_;
    std::shared_ptr<const PropertyTables> properties_;  // [properties hook]
    StepEconomy economy_;
    mutable LumpedCoefficients lumped_cache_;
    mutable bool lumped_valid_ = false;  // cleared by set_boundary / set_material
    bool parallel_inside_ = false;
    long max_sweeps_ = kDefaultMaxSweeps;
    AdvanceResult last_advance_;
};

// Statistics and stored heat of one particle's field (shared by ParticleSolver and the pool).
// `source_watts` is the particle's total point-source rate, `mass_scale` = rho c_p L^3.
template <class Real> struct OperatorView;
template <class Real>
Stats field_stats(const Metric& metric, const OperatorView<Real>& op, const Real* t,
                  double source_watts, double mass_scale);
template <class Real> double field_energy(const Metric& metric, const Real* t, double mass_scale);

// Solver for a shape (any size): finds or builds the shared metric in `metrics` (the caller's
// cache). `k_ratio`: an anisotropic conductivity K / material.k in the body frame
// (anisotropy.hpp), identity when isotropic. `pools`: the registry whose pools hold the
// particle (null: a pool of its own).
std::unique_ptr<ParticleSolver> make_solver(MetricCache& metrics, const Shape& shape, int n,
                                            const Material& material, const Boundary& boundary,
                                            Precision precision = Precision::Double,
                                            const Mat3& k_ratio = identity3(),
                                            std::shared_ptr<PoolRegistry> pools = nullptr);

}  // namespace ibd
