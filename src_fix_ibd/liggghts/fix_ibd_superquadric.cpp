#include "liggghts/fix_ibd_superquadric.h"

#include "ibd/anisotropy.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <climits>
#include <cstring>
#include <set>
#include <sstream>
#include <stdexcept>

#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"
#include "variable.h"
#include "liggghts/collective.hpp"
#include "liggghts/contact_pairs.hpp"
#include "liggghts/restart_record.hpp"
#include "liggghts/wall_keys.hpp"
#include "ibd/integrator.hpp"
#include "ibd/memory.hpp"

using namespace LAMMPS_NS;

namespace {

namespace record = ibd::lig::record;  // the per-atom record of restart and exchange

// What `count` new particles on this rank add (ibd/memory.hpp): their fields, and while no
// metric exists yet the tables of every shape, the stable-step assembly, the scheme's scratch per
// thread; for an implicit scheme the systems of `sizes` particle sizes.
ibd::MemoryRun memory_run(const ibd::lig::FixConfig& cfg, const ibd::MetricCache& metrics,
                          const ibd::lig::ThermalBodies& bodies, int count, double sizes) {
    ibd::MemoryRun m;
    m.grid = cfg.grid;
    m.real_size = cfg.precision == ibd::Precision::Double ? sizeof(double) : sizeof(float);
    m.particles = count;
    const bool first = metrics.size() == 0;
    m.shapes = first ? bodies.new_shapes(count) : 0;
    m.scheme = cfg.scheme_id;
#ifdef _OPENMP
    m.threads = first ? omp_get_max_threads() : 0;
#else
    m.threads = first ? 1 : 0;
#endif
    m.implicit_sizes = sizes;  // new sizes may need new systems even after the first
    return m;
}

}  // namespace

FixIbdSuperquadric::FixIbdSuperquadric(LAMMPS* lammps, int narg, char** arg) : Fix(lammps, narg, arg) {
    if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
        fail("needs per-atom radius, rmass and omega: use atom_style granular (or sphere)");
    const std::vector<std::string> words(arg + 3, arg + narg);
    cfg_.shapes_from_atoms = ibd::lig::sq::host_has_shapes(atom);
    if (const std::string bad = ibd::lig::parse_fix_args(words, atom->ntypes, cfg_); !bad.empty())
        fail(bad);
    bodies_ = ibd::lig::make_thermal_bodies(atom, error, cfg_);
    if (cfg_.contact_model != "none") model_ = ibd::make_contact_model(cfg_.contact_model);
    scheme_rings_ = ibd::scheme_entry(cfg_.scheme_id).rings;
    exchange_.configure({model_.get(), cfg_.contact_reuse, scheme_rings_});
    if (cfg_.density == ibd::lig::DensitySource::Atom && !atom->density_flag)
        fail("keyword 'density atom' needs per-atom density (atom_style granular)");
    resolve_regions();
    fetch_material();
    if (const std::string bad = walls_.count(modify); !bad.empty()) fail(bad);
    wall_J_.assign(walls_.size(), 0.0);

    scalar_flag = vector_flag = 1;
    size_vector = first_estimate_entry() + estimate_entries();
    global_freq = 1;
    extscalar = 1;
    extvector = -1;  // per component: energies are extensive, the relative imbalance is not
    extlist = new int[size_vector];
    std::fill(extlist, extlist + size_vector, 1);
    extlist[5] = extlist[kVector - 1] = 0;  // imbalance / largest term, bytes per particle
    std::fill(extlist + first_estimate_entry(), extlist + size_vector, 0);  // error estimates, K
    peratom_flag = 1;
    size_peratom_cols = kColumns;
    peratom_freq = 1;
    restart_global = restart_peratom = 1;
    create_attribute = 1;
    nevery = 1;
    comm_forward = kColumns + (model_ ? kSlotColumns : 0);  // per-atom columns (+ contact slots)

    grow_arrays(atom->nmax);
    atom->add_callback(0);
    atom->add_callback(1);
    comm->maxexchange_fix += state_doubles();
}

FixIbdSuperquadric::~FixIbdSuperquadric() {
    atom->delete_callback(id, 0);
    atom->delete_callback(id, 1);
    // No comm here: LAMMPS::destroy deletes comm before modify (pre_delete gives the share back).
    // Last slots first: a pool fills the hole of a removed particle with its last one.
    for (std::size_t i = solvers_.size(); i-- > 0;) solvers_[i].reset();
    memory->destroy(stats_);
    delete[] extlist;
}

// `unfix` (unfixflag): Comm is alive, so this fix's share of the exchange headroom is given back.
// At exit (Modify's destructor, unfixflag false) comm is already deleted and is not touched.
void FixIbdSuperquadric::pre_delete(bool unfixflag) {
    if (unfixflag) comm->maxexchange_fix -= state_doubles();
}

void FixIbdSuperquadric::fail(const std::string& msg) {
    // Kept in a member: LIGGGHTS may print the message again while unwinding from error->all.
    error_text_ = "fix ibd/superquadric: " + msg;
    error->all(FLERR, error_text_.c_str());
    throw std::logic_error(msg);  // not reached: error->all ends the run
}

int FixIbdSuperquadric::setmask() { return FixConst::END_OF_STEP; }

int FixIbdSuperquadric::state_doubles() const {
    return record::kHeader + cfg_.grid * cfg_.grid * cfg_.grid + static_cast<int>(ibd::ParticleSolver::kLedgerDoubles) + contact_doubles();
}

// One value per atom type from `fix property/global NAME peratomtype ...` (as fix heat/gran).
void FixIbdSuperquadric::fetch_per_type(const char* name, std::vector<double>& dst) {
    const int nt = atom->ntypes;
    Fix* f = modify->find_fix_property(name, "property/global", "peratomtype", nt, 0, style, false);
    if (!f)
        fail(std::string("missing 'fix property/global ") + name + " peratomtype' with " +
             std::to_string(nt) + " values (define it before this fix)");
    dst.resize(nt);
    for (int t = 0; t < nt; ++t) dst[t] = static_cast<FixPropertyGlobal*>(f)->compute_vector(t);
}

// Conductivity and heat capacity per atom type, checked for the types that have a shape.
void FixIbdSuperquadric::fetch_material() {
    fetch_per_type("thermalConductivity", conductivity_);
    fetch_per_type("thermalCapacity", capacity_);
    for (const auto& [type, shape] : cfg_.shapes) {
        if (!(conductivity_[type - 1] > 0))
            fail("thermalConductivity of atom type " + std::to_string(type) + " must be > 0");
        if (!(capacity_[type - 1] > 0))
            fail("thermalCapacity of atom type " + std::to_string(type) + " must be > 0");
    }
}

void FixIbdSuperquadric::init() {
    resolve_regions();
    if (const std::string bad = walls_.resolve(modify, atom, cfg_, conductivity_, model_ != nullptr); !bad.empty())
        fail(bad);
    resolve_area_correction();
    find_properties();
    check_generation_variables();
    if (model_) {  // a full list: each owner sees all its partners, local or ghost
        const int irequest = neighbor->request(this);
        neighbor->requests[irequest]->pair = 0;
        neighbor->requests[irequest]->fix = 1;
        neighbor->requests[irequest]->half = 0;
        neighbor->requests[irequest]->full = 1;
    }
    // Restart records that failed their check (unpack_restart): the lowest atom id of all ranks,
    // with the reason its rank found (error->all prints on rank 0).
    if (const long lowest = ibd::lig::lowest_tag(world, bad_restart_atom_))
        fail(ibd::lig::from_owner(world, lowest, bad_restart_atom_, bad_restart_why_));
    if (!cfg_.t0_variable.empty()) {
        const int iv = input->variable->find(const_cast<char*>(cfg_.t0_variable.c_str()));
        if (iv < 0) fail("keyword 'initial_temperature': variable '" + cfg_.t0_variable + "' does not exist");
        if (!input->variable->equalstyle(iv) && !input->variable->atomstyle(iv))
            fail("keyword 'initial_temperature': variable '" + cfg_.t0_variable +
                 "' is neither equal- nor atom-style");
    }
    vtk_.configure(cfg_.vtk_prefix, cfg_.vtk_every, world);
    if (const std::string bad = vtk_.check_prefix(); !bad.empty()) fail(bad);
    create_engine();
    if (cfg_.convection_rule >= 0) {
        fix_h_ = static_cast<FixPropertyAtom*>(modify->find_fix_property(
            cfg_.h_property.c_str(), "property/atom", "scalar", 0, 0, style, false));
        fix_tinf_ = static_cast<FixPropertyAtom*>(modify->find_fix_property(
            cfg_.tinf_property.c_str(), "property/atom", "scalar", 0, 0, style, false));
        if (!fix_h_ || !fix_tinf_)
            fail("keyword 'convection property/atom': no scalar 'fix property/atom' named '" +
                 (fix_h_ ? cfg_.tinf_property : cfg_.h_property) + "'");
    }
}

void FixIbdSuperquadric::setup(int) {
    fold_tallies();
    // LIGGGHTS sets a just-created property/atom to its default in the first setup after its
    // creation: then Temp is rewritten from the fields (a restart), not read as a `set`.
    if (temp_synced_) apply_external_temperatures();
    temp_synced_ = true;
    create_missing();
    for (int i = 0; i < atom->nlocal; ++i) refresh_stats(i);
    comm->forward_comm_fix(this);
    if (fix_temp_) fix_temp_->do_forward_comm();
    write_vtk();
    timing_.reset();  // the breakdown covers the run's loop, as LIGGGHTS' own sections
    engine_traffic_ = {};
    engine_traffic_.fetched_seen = pools_->fetched_bytes();
    ledger_.invalidate();
}

void FixIbdSuperquadric::post_run() {
    fold_tallies();  // the global vector is summed anew
    report_estimates();
    report_engine_traffic();
    report_contact_bound();
    timing_.report(world, id, screen, logfile);
}

// Where the bound binds, a contact's rate follows the thermal step, not the model: said once per
// run so that a user sees it (shorter thermal steps, or for Crank-Nicolson an L-stable scheme).
void FixIbdSuperquadric::report_contact_bound() {
    const double local[2] = {contact_bound_.evaluations, contact_bound_.bounded};
    double sum[2] = {0, 0}, worst = 1;
    MPI_Reduce(local, sum, 2, MPI_DOUBLE, MPI_SUM, 0, world);
    MPI_Reduce(&contact_bound_.worst, &worst, 1, MPI_DOUBLE, MPI_MAX, 0, world);
    contact_bound_ = ibd::lig::ContactBound{};
    if (comm->me != 0 || sum[1] == 0) return;
    char line[400];
    std::snprintf(line, sizeof line,
                  "fix %s: the contact exchange bound limited %.3g %% of %.0f contact evaluations this run "
                  "(rate cut by up to %.3gx): there the contact heat follows the thermal step (every x timestep), "
                  "not contact_model %s; shorten it%s (docs/contacts.md)\n",
                  id, 100.0 * sum[1] / sum[0], sum[0], worst, cfg_.contact_model.c_str(),
                  scheme_rings_ ? " or use trbdf2 / implicit-be (Crank-Nicolson's bound is stricter)" : "");
    if (screen) std::fputs(line, screen);
    if (logfile) std::fputs(line, logfile);
}

// One DEM step: orientations every step; the thermal step every `every` steps; particles that
// appeared this step start at the next thermal step.
void FixIbdSuperquadric::end_of_step() {
    const auto timed = timing_.entry();
    rotate_orientations();
    if (update->ntimestep % cfg_.every == 0) thermal_step();
    timing_.begin(ibd::lig::kCommunication);
    fold_tallies();
    timing_.end();
    create_missing();
    timing_.begin(ibd::lig::kOutput);
    write_vtk();
    timing_.end();
    ledger_.invalidate();
}

// ---------------------------------------------------------------- particles appear and leave

ibd::Material FixIbdSuperquadric::material_of(int i, const ibd::Shape& shape) const {
    const int t = atom->type[i] - 1;
    const double rho = cfg_.density == ibd::lig::DensitySource::Atom ? atom->density[i]
                                                                      : atom->rmass[i] / shape.volume();
    return {conductivity_[t], rho, capacity_[t]};
}

std::unique_ptr<ibd::ParticleSolver> FixIbdSuperquadric::build_solver(int i) {
    ibd::Shape shape;
    if (!bodies_->shape(i, shape)) return nullptr;
    try {
        ibd::Material material = material_of(i, shape);
        ibd::ConductivityTensor tensor;  // conductivity_tensor (docs/sources.md); else isotropic k
        if (const auto k = cfg_.conductivity_tensors.find(atom->type[i]); k != cfg_.conductivity_tensors.end()) {
            ibd::split_conductivity(k->second, tensor);  // validated by the parser
            material.k = tensor.k;
        }
        auto solver = ibd::make_solver(metrics_, shape, cfg_.grid, material, regions_.choice(regions_.mask(atom->x[i])).boundary,
                                       cfg_.precision, tensor.ratio, pools_);
        solver->set_economy(cfg_.economy);
        if (const auto g = cfg_.generation.find(atom->type[i]); g != cfg_.generation.end())
            solver->set_generation(g->second);  // heat_generation (docs/sources.md)
        if (const auto p = cfg_.property_tables.find(atom->type[i]); p != cfg_.property_tables.end())
            solver->set_properties(p->second);  // [properties hook] k_table, cp_table (docs/sources.md)
        return solver;
    } catch (const std::exception& e) {
        error_text_ = "fix ibd/superquadric: atom " + std::to_string(atom->tag[i]) + ": " + e.what();
        error->one(FLERR, error_text_.c_str());
    }
    return nullptr;
}

// Start solvers for owned group atoms that have none (create_atoms, fix insert/*, read_data).
void FixIbdSuperquadric::create_missing() {
    for (std::size_t j = atom->nlocal; j < solvers_.size(); ++j) retire(static_cast<int>(j));
    int counts[2] = {0, 0}, global[2];  // any new atom, largest atom type without a shape
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!(atom->mask[i] & groupbit) || solvers_[i]) continue;
        ++counts[0];
        counts[1] = std::max(counts[1], bodies_->unshaped_type(atom->type[i]));
    }
    MPI_Allreduce(counts, global, 2, MPI_INT, MPI_MAX, world);
    if (global[1])
        fail("keyword 'shape': no shape given for atom type " + std::to_string(global[1]) +
             " (an atom of that type is in the fix group)");
    if (!global[0]) return;
    check_memory(counts[0]);
    check_new_atoms();
    const std::vector<double> t0 = initial_temperatures();
    pools_->expect(counts[0]);  // each pool grows once for the new particles (peak memory)
    for (int i = 0; i < atom->nlocal; ++i)
        if ((atom->mask[i] & groupbit) && !solvers_[i])
            create_for(i, initial_temperature_of(i, t0.empty() ? cfg_.t0 : t0[i]));
    pools_->expect(0);
}

// Stop before allocating grids for `count` new particles on this rank that would not fit
// (collective: every rank learns the fullest rank's need and stops with the same message).
void FixIbdSuperquadric::check_memory(int count) {
    // Distinct (type, radius) of the new particles: each needs its own implicit system.
    std::set<std::pair<int, double>> sizes;
    for (int i = 0; i < atom->nlocal && sizes.size() < 16; ++i)
        if ((atom->mask[i] & groupbit) && !solvers_[i]) sizes.insert({atom->type[i], atom->radius[i]});
    const double nsizes = static_cast<double>(std::max<std::size_t>(sizes.size(), 1));
    const std::string mine = ibd::check_fits(memory_run(cfg_, metrics_, *bodies_, count, nsizes), "");
    int worst[2] = {mine.empty() ? 0 : count, comm->me}, global[2];
    MPI_Allreduce(worst, global, 1, MPI_2INT, MPI_MAXLOC, world);
    if (!global[0]) return;
    const std::string why = ibd::check_fits(memory_run(cfg_, metrics_, *bodies_, global[0], nsizes), "");
    fail("keyword 'grid " + std::to_string(cfg_.grid) + "'" +
         (why.empty() ? ": too little memory on rank " + std::to_string(global[1]) : why) +
         " (on rank " + std::to_string(global[1]) + ")");
}

// Collective; names the lowest offending atom id on every rank.
void FixIbdSuperquadric::check_new_atoms() {
    long local = 0;
    std::string why;
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!(atom->mask[i] & groupbit) || solvers_[i] || (local && atom->tag[i] >= local)) continue;
        std::string msg = bodies_->shape_problem(i);
        const int t = atom->type[i] - 1;
        if (msg.empty() && !(conductivity_[t] > 0 && capacity_[t] > 0))
            msg = "atom " + std::to_string(atom->tag[i]) + ": thermalConductivity and thermalCapacity of atom type " +
                  std::to_string(t + 1) + " must be > 0";
        if (msg.empty()) continue;
        local = static_cast<long>(atom->tag[i]);
        why = msg;
    }
    if (const long lowest = ibd::lig::lowest_tag(world, local)) fail(ibd::lig::from_owner(world, lowest, local, why));
}

// Initial temperatures per local atom when initial_temperature names a variable (collective).
std::vector<double> FixIbdSuperquadric::initial_temperatures() {
    if (cfg_.t0_variable.empty()) return {};
    Variable* v = input->variable;
    const int iv = v->find(const_cast<char*>(cfg_.t0_variable.c_str()));
    std::vector<double> out(std::max(atom->nlocal, 1));
    if (v->equalstyle(iv)) std::fill(out.begin(), out.end(), v->compute_equal(iv));
    else v->compute_atom(iv, igroup, out.data(), 1, 0);
    return out;
}

void FixIbdSuperquadric::create_for(int i, double t0) {
    solvers_[i] = build_solver(i);
    solvers_[i]->fill(t0);
    ledger_.invalidate();
    quat_[i] = bodies_->initial_orientation(i);
    refresh_stats(i);
}

// A particle leaves for good (deleted, or its slot is reused): its heat goes to the ledger.
void FixIbdSuperquadric::retire(int j) {
    if (!solvers_[j]) return;
    pending_.add(*solvers_[j], +1);
    solvers_[j].reset();
    ledger_.invalidate();
}

void FixIbdSuperquadric::fold_tallies() {
    double local[3] = {pending_.energy, pending_.initial, pending_.boundary}, sum[3];
    MPI_Allreduce(local, sum, 3, MPI_DOUBLE, MPI_SUM, world);
    removed_.energy += sum[0];
    removed_.initial += sum[1];
    removed_.boundary += sum[2];
    pending_ = Tally{};
    ledger_.invalidate();  // collective: every rank sums the global vector anew
}

// ---------------------------------------------------------------- the thermal step

void FixIbdSuperquadric::thermal_step() {
    const double dt = cfg_.every * update->dt;
    const int n = atom->nlocal;
    restat_.assign(n, 0);
    timing_.begin(ibd::lig::kBoundaryConds);
    apply_external_temperatures();
    apply_boundaries();
    timing_.end();
    gather_sources();
    estimate_errors(dt);
    plan_counts_.clear();
    std::vector<long> bad_cell(n, -1);
    const std::vector<double> generated_before = generated_heat();
    timing_.begin(ibd::lig::kSolve);
    if (engine_double_) {
        advance_on_engine(*engine_double_, dt, bad_cell);
    } else if (engine_float_) {
        advance_on_engine(*engine_float_, dt, bad_cell);
    } else {
        std::vector<ibd::AdvanceResult> results(n);
#pragma omp parallel for schedule(dynamic, 4) if (n >= 16)
        for (int i = 0; i < n; ++i)
            if (solvers_[i]) results[i] = solvers_[i]->advance(dt, cfg_.scheme_id);
        for (int i = 0; i < n; ++i) {
            if (!solvers_[i]) continue;
            if (!results[i].ok) bad_cell[i] = std::max(results[i].bad_cell, 0L);
            count_plan(results[i], i);
        }
    }
    timing_.end();
    timing_.begin(ibd::lig::kCommunication);
    check_finite(bad_cell);
    timing_.end();
    book_generated_heat(generated_before);
    timing_.begin(ibd::lig::kStatistics);
    // A skipped particle's field, sources and boundary are as they were: its columns stand. Fields
    // an engine holds give theirs from the summaries it brought down (ParticlePool::hold_on_device).
#pragma omp parallel for schedule(dynamic, 16) if (n >= 64)
    for (int i = 0; i < n; ++i)
        if (restat_[i]) refresh_stats(i);
    timing_.end();
    timing_.begin(ibd::lig::kCommunication);
    check_runaway();
    comm->forward_comm_fix(this);
    if (fix_temp_) fix_temp_->do_forward_comm();
    timing_.end();
}

// Heat generated inside (heat_generation) goes into f_ID[12] with heatSource's, as the solvers
// booked it in their ledgers (Ledger::generated_J) during the step.
std::vector<double> FixIbdSuperquadric::generated_heat() const {
    std::vector<double> g(atom->nlocal, 0.0);
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) g[i] = solvers_[i]->ledger().generated_J;
    return g;
}

void FixIbdSuperquadric::book_generated_heat(const std::vector<double>& before) {
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) booked_J_[kGeneratedJ] += solvers_[i]->ledger().generated_J - before[i];
}

void FixIbdSuperquadric::count_plan(const ibd::AdvanceResult& r, int i) {
    plan_counts_.add(r.plan());
    if (!r.skipped) restat_[i] = 1;
}

// backend opencl: the engine of the core backend table (ibd/pool.hpp), made once per run.
void FixIbdSuperquadric::create_engine() {
    if (cfg_.backend == "cpu" || engine_double_ || engine_float_) return;
    try {
        if (cfg_.precision == ibd::Precision::Double) {
            engine_double_ = ibd::make_pool_engine<double>(cfg_.backend, cfg_.backend_options);
            engine_double_->set_scheme(cfg_.scheme_id);
        } else {
            engine_float_ = ibd::make_pool_engine<float>(cfg_.backend, cfg_.backend_options);
            engine_float_->set_scheme(cfg_.scheme_id);
        }
    } catch (const std::exception& e) {
        fail("keyword 'backend " + cfg_.backend + "': " + e.what());
    }
}

// One thermal step on a pool engine: the engine advances the fix's pools where the particles
// live (PoolRegistry: one pool per shape, patch map and precision), with the fix's scheme (euler,
// rkl2, euler-fct or auto: set in create_engine). Skipped, lumped and heat-generating particles
// are advanced here on the host and get no sub-steps in the engine's plan (set_engine_steps).
template <class Real>
void FixIbdSuperquadric::advance_on_engine(ibd::PoolEngine<Real>& engine, double dt,
                                           std::vector<long>& bad_cell) {
    for (std::size_t j = atom->nlocal; j < solvers_.size(); ++j)  // not yet retired: left alone
        if (solvers_[j]) solvers_[j]->set_engine_steps(false);
    std::vector<int> stepped;  // atoms the engine advances
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!solvers_[i]) continue;
        ibd::ParticleSolver& s = *solvers_[i];
        // Particles generating heat inside (heat_generation) stay on the host: the engines run
        // the diffusion kernel without it.
        // Particles with k(T) / c_p(T) tables too: their stepper runs on the host. So do those
        // for which `auto` picks a scheme the engine does not run (trbdf2, implicit-be): `auto`
        // then gives the same results on both backends.
        const bool generates = s.generation().active() || s.properties();  // [properties hook]
        const bool host_scheme = generates || (cfg_.scheme_id == ibd::Scheme::Auto && !engine.runs(s.auto_choice(dt)));
        const bool on_host = host_scheme || s.plan() != ibd::StepPlan::Resolved;
        s.set_engine_steps(!on_host);
        if (on_host) {
            const ibd::AdvanceResult r = s.advance(dt, host_scheme ? cfg_.scheme_id : ibd::Scheme::Euler);
            if (!r.ok) bad_cell[i] = 0;
            count_plan(r, i);
            continue;
        }
        stepped.push_back(i);
        ++plan_counts_[static_cast<int>(ibd::StepPlan::Resolved)];
        restat_[i] = 1;
    }
    ++engine_traffic_.thermal_steps;
    count_fetched_bytes();  // fields and summaries the host fetched since the last advance
    bool failed = false;
    for (const std::shared_ptr<ibd::ParticlePool<Real>>& pool : pools_->pools<Real>()) {
        bool any = false;
        for (std::size_t k = 0; k < pool->size() && !any; ++k) any = !pool->on_host(k);
        if (!any) continue;
        const ibd::PoolAdvanceReport report = engine.advance(*pool, dt);
        engine_traffic_.bytes += report.bytes_host_device;
        engine_traffic_.table_bytes += report.bytes_tables;
        engine_traffic_.field_bytes += static_cast<double>(pool->field_bytes());
        failed = failed || !report.ok;
    }
    for (const int i : stepped) {
        solvers_[i]->field_written();
        if (failed && !std::isfinite(solvers_[i]->energy())) bad_cell[i] = 0;  // a non-finite cell
    }
}

// What the host fetched from fields and summaries a device holds (ParticlePool::hold_on_device)
// counts as traffic too.
void FixIbdSuperquadric::count_fetched_bytes() {
    const double fetched = pools_->fetched_bytes(), since = fetched - engine_traffic_.fetched_seen;
    engine_traffic_.bytes += since;
    engine_traffic_.fetched_bytes += since;
    engine_traffic_.fetched_seen = fetched;
}

// End of a run on a pool engine: bytes moved between host and device per thermal step, summed
// over ranks, against the bytes of the fields the engine advanced (2 = every field up and down),
// and the parts of them that were the engine's tables and fields the host read back.
void FixIbdSuperquadric::report_engine_traffic() {
    if (!engine_double_ && !engine_float_) return;
    count_fetched_bytes();
    const double local[4] = {engine_traffic_.bytes, engine_traffic_.field_bytes, engine_traffic_.table_bytes,
                             engine_traffic_.fetched_bytes};
    double sum[4] = {0, 0, 0, 0};
    MPI_Reduce(local, sum, 4, MPI_DOUBLE, MPI_SUM, 0, world);
    if (comm->me != 0 || engine_traffic_.thermal_steps == 0) return;
    const double steps = static_cast<double>(engine_traffic_.thermal_steps);
    const double fields = sum[1] > 0 ? sum[1] : 1;
    char line[512];
    std::snprintf(line, sizeof line,
                  "fix %s backend %s: %.4g bytes host<->device per thermal step over %ld thermal steps, "
                  "%.3g x the fields advanced on the device (%.4g bytes per thermal step), "
                  "of which %.4g tables (%.3g x the fields), %.4g fields read back by the host (%.3g x)\n",
                  id, cfg_.backend.c_str(), sum[0] / steps, engine_traffic_.thermal_steps, sum[0] / fields,
                  sum[1] / steps, sum[2] / steps, sum[2] / fields, sum[3] / steps, sum[3] / fields);
    if (screen) std::fputs(line, screen);
    if (logfile) std::fputs(line, logfile);
}

// ---------------------------------------------------------------- boundaries

// Region IDs of surface_temperature / surface_flux rules (the parser took them as IDs).
void FixIbdSuperquadric::resolve_regions() {
    if (const std::string bad = regions_.resolve(cfg_, domain); !bad.empty()) fail(bad);
}

// Before each thermal step: region rules follow the particle centres, and Robin coefficients
// come from fix property/atom (convection property/atom HNAME TNAME).
void FixIbdSuperquadric::apply_boundaries() {
    if (!regions_.any_region() && cfg_.convection_rule < 0) return;
    regions_.prematch();
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!solvers_[i]) continue;
        const ibd::lig::RegionBoundaries::Choice& choice = regions_.choice(regions_.mask(atom->x[i]));
        ibd::Boundary b = choice.boundary;
        if (choice.convection_slot > 0)
            b.values[choice.convection_slot] =
                ibd::PatchBc::robin(fix_h_->vector_atom[i], fix_tinf_->vector_atom[i]);
        const ibd::Boundary& now = solvers_[i]->boundary();
        if (now.map != b.map || now.values != b.values) {
            solvers_[i]->set_boundary(b);
            restat_[i] = 1;  // the heat rate column changes even where the field does not
        }
    }
}

void FixIbdSuperquadric::init_list(int, NeighList* list) { list_ = list; }

// Contact heat as boundary sources per particle (ParticleSolver::set_sources); docs/contacts.md.
// With contact_model none nothing is touched (the behaviour without contacts, bit for bit).
void FixIbdSuperquadric::gather_sources() {
    const double dt = cfg_.every * update->dt;
    {
        const auto timed = timing_.section(ibd::lig::kBoundaryConds);
        evaluate_generation_variables();
    }
    if (!model_) {  // heatSource / convectiveHeatFlux / heat_generation total only
        if (!has_property_sources()) return;
        const auto timed = timing_.section(ibd::lig::kContactModels);
        for (int i = 0; i < atom->nlocal; ++i) {
            if (!solvers_[i]) continue;
            std::vector<ibd::PointSource> sources;
            add_property_sources(i, sources, dt);
            if (!sources.empty() || !solvers_[i]->sources().empty()) restat_[i] = 1;
            solvers_[i]->set_sources(std::move(sources));
        }
        return;
    }
    // Contact start times are absolute: step * dt survives read_restart (update->atime does not).
    const double now = static_cast<double>(update->ntimestep) * update->dt;
    timing_.begin(ibd::lig::kContactSearch);
    walls_.find_mesh_hits(atom, [this](int i) { return solvers_[i] != nullptr; }, *bodies_);
    find_contacts(now, dt);
    timing_.end();
    timing_.begin(ibd::lig::kCommunication);
    comm->forward_comm_fix(this);
    timing_.end();
    timing_.begin(ibd::lig::kContactModels);
    evaluate_contacts(dt);
    timing_.end();
}

// Phase 1 (owner): touching partners of each owned particle from the full list, sorted by
// partner (the order of sources, hence results, does not depend on the decomposition); each
// contact's history (found by partner) gets this step's area; the slots describe this side.
void FixIbdSuperquadric::find_contacts(double now, double dt) {
    std::vector<Touching> touching = touching_pairs();
    for (int i = 0; i < atom->nlocal; ++i) {
        exchange_.slots(i).clear();
        if (solvers_[i]) walls_.touching(i, atom, *bodies_, touching[i]);
        std::sort(touching[i].begin(), touching[i].end());
        // One contact per partner: a second periodic image of the same partner is left out.
        touching[i].erase(std::unique(touching[i].begin(), touching[i].end(),
                                      [](const auto& a, const auto& b) { return a.first == b.first; }),
                          touching[i].end());
        if (touching[i].size() > static_cast<std::size_t>(kMaxContacts)) {
            error_text_ = "fix ibd/superquadric: atom " + std::to_string(atom->tag[i]) + " has " +
                          std::to_string(touching[i].size()) + " contacts (at most " +
                          std::to_string(kMaxContacts) + ")";
            error->one(FLERR, error_text_.c_str());
        }
    }
    // Each particle's contacts, patches and slots are its own (the patches are the costly part).
    const bool threaded = bodies_->threaded_contacts();
#pragma omp parallel for schedule(dynamic, 16) if (threaded && atom->nlocal >= 64)
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!solvers_[i]) {
            exchange_.set_contacts(i, {});
            continue;
        }
        const auto geometry = [this, i](Partner p, int j, ibd::lig::Offset& offset) {
            return contact_geometry(i, p, j, offset);
        };
        const auto inherit = [this, i](const std::vector<Contact>& old, Contact& c) { walls_.inherit(i, old, c); };
        exchange_.update(i, touching[i], now, dt, *solvers_[i], quat_[i], geometry, inherit);
    }
    // The patches' probe cells of fields an engine holds come down in one batch per pool.
    pools_->gather_requested();
#pragma omp parallel for schedule(dynamic, 16) if (threaded && atom->nlocal >= 64)
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) exchange_.read_patch_temperatures(i, *solvers_[i]);
}

// (partner, index) of the group atoms whose bodies overlap each owned atom with a field.
std::vector<FixIbdSuperquadric::Touching> FixIbdSuperquadric::touching_pairs() {
    const int nlocal = atom->nlocal;
    double** x = atom->x;
    const double* r = atom->radius;
    std::vector<Touching> touching(nlocal);
    bodies_->begin_pairs();
    for (int ii = 0; ii < list_->inum; ++ii) {
        const int i = list_->ilist[ii];
        if (i >= nlocal || !solvers_[i]) continue;
        for (int jj = 0; jj < list_->numneigh[i]; ++jj) {
            const int j = list_->firstneigh[i][jj] & NEIGHMASK;
            if (!(atom->mask[j] & groupbit) || atom->tag[j] == atom->tag[i]) continue;
            const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
            const double sum = r[i] + r[j];
            if (dx * dx + dy * dy + dz * dz < sum * sum && bodies_->pair_touches(i, j))
                touching[i].emplace_back(Partner::atom(atom->tag[j]), j);
        }
    }
    return touching;
}

// Contact area of atom i with `partner` (atom index j, or for a triangle its mesh hit) and the
// contact point as an offset (world frame) from the centre of i (thermal_bodies.hpp).
double FixIbdSuperquadric::contact_geometry(int i, Partner partner, int j, ibd::lig::Offset& offset) const {
    if (partner.is_wall()) return walls_.geometry(i, partner, j, *bodies_, area_rule_, offset);
    return bodies_->pair_geometry(i, partner.tag(), j, area_rule_, offset);
}

// Phase 3 (owner): each owner's contact heat (ContactExchange::evaluate), with its sources.
void FixIbdSuperquadric::evaluate_contacts(double dt) {
    const auto wall_side_of = [this](Partner wall, const ibd::lig::ContactSlot& own) { return walls_.side(wall, own); };
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!solvers_[i]) continue;
        std::vector<ibd::PointSource> sources;
        exchange_.evaluate(i, atom->tag[i], dt, wall_side_of, wall_J_, contact_bound_, sources);
        add_property_sources(i, sources, dt);
        if (!sources.empty() || !solvers_[i]->sources().empty()) restat_[i] = 1;
        solvers_[i]->set_sources(std::move(sources));
    }
}

// A failed thermal step stops the run on every rank with the lowest failing atom id, the step,
// the scheme and the solver's own reason (AdvanceResult::message: non-finite value, divergence
// outside the data range, a refused step, a linear solve that did not converge).
void FixIbdSuperquadric::check_finite(const std::vector<long>& bad_cell) {
    long local = 0, global = 0;
    int owner = -1;
    // Temperatures are absolute (inputs are checked >= 0 K): a particle whose minimum (column 2,
    // from the previous thermal step) went below 0 K is a divergence the per-step guard of the
    // core cannot see, e.g. Crank-Nicolson's undamped stiff modes fed by explicit contact heat.
    auto below_zero = [&](int i) { return solvers_[i] && stats_[i][1] < 0; };
    for (int i = 0; i < static_cast<int>(bad_cell.size()); ++i)
        if ((bad_cell[i] >= 0 || below_zero(i)) && (local == 0 || atom->tag[i] < local))
            local = atom->tag[i], owner = i;
    global = ibd::lig::lowest_tag(world, local);
    if (global == 0) return;
    std::string why;
    if (owner >= 0 && global == local) {
        const ibd::AdvanceResult& r = solvers_[owner]->last_advance();
        // A pool engine does not fill last_advance(): its failures are non-finite values.
        why = !r.ok && !r.message.empty() ? r.message
                                          : "non-finite temperature in cell " + std::to_string(bad_cell[owner]);
        if (bad_cell[owner] < 0) {
            char text[400];
            std::snprintf(text, sizeof text,
                          "temperature %g K below absolute zero at the previous thermal step: an "
                          "undershoot or a divergence of the scheme (Crank-Nicolson, scheme "
                          "implicit, rings at steps far above the explicit limit and can diverge "
                          "with explicit contact heat: use trbdf2 or implicit-be)", stats_[owner][1]);
            why = text;
        }
    }
    const std::string reason = ibd::lig::from_owner(world, global, local, why);
    char step[64];
    std::snprintf(step, sizeof step, "%g s = every x timestep", cfg_.every * update->dt);
    fail("thermal step failed for atom id " + std::to_string(global) + " at step " +
         std::to_string(update->ntimestep) + " (scheme " + cfg_.scheme + ", thermal step " + step +
         "): " + reason);
}

// stop_above T: a particle whose hottest cell passed T after this thermal step (its statistics
// were just refreshed) stops the run as a thermal runaway, with the lowest such atom id.
void FixIbdSuperquadric::check_runaway() {
    if (!std::isfinite(cfg_.stop_above)) return;
    long local = 0;
    int owner = -1;
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i] && stats_[i][2] > cfg_.stop_above && (local == 0 || atom->tag[i] < local))
            local = atom->tag[i], owner = i;
    const long global = ibd::lig::lowest_tag(world, local);
    if (global == 0) return;
    char text[200] = "";
    if (owner >= 0 && global == local)
        std::snprintf(text, sizeof text, "hottest cell %g K (mean %g K, surface %g K)", stats_[owner][2],
                      stats_[owner][0], stats_[owner][4]);
    char limit[64];
    std::snprintf(limit, sizeof limit, " is above stop_above %g K", cfg_.stop_above);
    fail("thermal runaway of atom id " + std::to_string(global) + " at step " +
         std::to_string(update->ntimestep) + ": " + ibd::lig::from_owner(world, global, local, text) + limit);
}

void FixIbdSuperquadric::rotate_orientations() {
    // A lumped particle's orientation is not integrated: its field is uniform and its contacts
    // take heat as a whole, so nothing reads it (it resumes when the particle is resolved again).
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) bodies_->orient(i, solvers_[i]->lumps(), update->dt, quat_[i]);
}

void FixIbdSuperquadric::refresh_stats(int i) {
    if (!solvers_[i]) {
        std::fill(stats_[i], stats_[i] + kColumns, 0.0);
        return;
    }
    const ibd::Stats s = solvers_[i]->stats();
    const double v[kColumns] = {s.mean_T, s.min_T, s.max_T, s.center_T, s.surface_T, s.heat_rate_W};
    std::copy(v, v + kColumns, stats_[i]);
    write_properties(i);
}

// ---------------------------------------------------------------- outputs

double FixIbdSuperquadric::compute_scalar() {
    const auto timed = timing_.entry();
    const auto thermo = timing_.section(ibd::lig::kOutput);
    return global_vector()[0];  // stored heat
}

// The global vector (ledger_totals.hpp, docs/liggghts.md): stored = inserted + 2 + 11 - removed,
// to round-off; the error estimates after it are this rank's copy of a collective result.
double FixIbdSuperquadric::compute_vector(int k) {
    const auto timed = timing_.entry();
    const auto thermo = timing_.section(ibd::lig::kOutput);
    if (k >= first_estimate_entry()) return estimate_entry(k - first_estimate_entry());
    return global_vector()[k];
}

// Summed once per step and state: every rank agrees whether its copy is stale (a particle
// arrived, left or changed on some rank), then all sum anew in one reduction or none does.
const std::vector<double>& FixIbdSuperquadric::global_vector() {
    const long step = static_cast<long>(update->ntimestep);
    int stale = ledger_.fresh(step) ? 0 : 1, any = 0;
    MPI_Allreduce(&stale, &any, 1, MPI_INT, MPI_MAX, world);
    if (!any) return ledger_.values();
    ibd::lig::LedgerTerms terms(static_cast<int>(walls_.size()));
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) terms.add_particle(*solvers_[i]);
    terms.add_pending(pending_);
    terms.set_plans(plan_counts_);
    terms.set_booked(booked_J_);
    terms.set_walls(wall_J_);
    std::vector<double> sum(terms.data().size());
    MPI_Allreduce(terms.data().data(), sum.data(), static_cast<int>(sum.size()), MPI_DOUBLE, MPI_SUM, world);
    ledger_.keep(step, ibd::lig::global_vector(sum, removed_));
    return ledger_.values();
}

// Internal fields as VTK (vtk_series.hpp).
void FixIbdSuperquadric::write_vtk() {
    const bigint step = update->ntimestep;
    if (!vtk_.due(step)) return;
    pools_->fetch_all();  // one batch per pool for fields an engine holds
    std::vector<ibd::io::FieldBlock> blocks;
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i])
            blocks.push_back({solvers_[i].get(), {{atom->x[i][0], atom->x[i][1], atom->x[i][2]}, quat_[i]},
                              static_cast<long>(atom->tag[i])});
    if (const std::string bad = vtk_.write(step, update->dt, blocks); !bad.empty()) fail(bad);
}

// ---------------------------------------------------------------- per-atom data

void FixIbdSuperquadric::grow_arrays(int nmax) {
    const int old = static_cast<int>(solvers_.size());
    solvers_.resize(std::max(nmax, old));
    quat_.resize(solvers_.size(), cfg_.q_fixed);
    memory->grow(stats_, static_cast<int>(solvers_.size()), kColumns, "ibd/superquadric:stats");
    exchange_.resize(solvers_.size());
    for (int i = old; i < static_cast<int>(solvers_.size()); ++i)
        std::fill(stats_[i], stats_[i] + kColumns, 0.0);
    array_atom = stats_;
}

// Atom i moves into slot j (sort, or filling the hole a deleted/leaving atom left). A solver
// still in slot j belongs to a deleted atom (a leaving one was packed and cleared already).
void FixIbdSuperquadric::copy_arrays(int i, int j, int delflag) {
    if (i == j) {
        if (delflag) retire(j);
        return;
    }
    retire(j);
    ledger_.invalidate();  // the order of the particles, hence of the sums, changes
    solvers_[j] = std::move(solvers_[i]);
    quat_[j] = quat_[i];
    std::copy(stats_[i], stats_[i] + kColumns, stats_[j]);
    exchange_.move(i, j);
}

int FixIbdSuperquadric::pack_comm(int n, int* list, double* buf, int, int*) {
    const int m = comm_forward;
    for (int k = 0; k < n; ++k) {
        std::copy(stats_[list[k]], stats_[list[k]] + kColumns, buf + k * m);
        if (model_) exchange_.slots(list[k]).pack(buf + k * m + kColumns);
    }
    return m;  // LIGGGHTS 3.8 Comm::forward_comm_fix wants datums per atom
}

void FixIbdSuperquadric::unpack_comm(int n, int first, double* buf) {
    const int m = comm_forward;
    for (int k = 0; k < n; ++k) {
        std::copy(buf + k * m, buf + k * m + kColumns, stats_[first + k]);
        if (model_) exchange_.slots(first + k).unpack(buf + k * m + kColumns);
    }
}

namespace {

// What the fix defines for atom i, in the terms of its per-atom record.
record::Definition record_definition(const ibd::lig::FixConfig& cfg, const ibd::lig::ThermalBodies& bodies,
                                     int i) {
    record::Definition d;
    d.grid = cfg.grid;
    d.precision = cfg.precision;
    d.contact_model = cfg.contact_model;
    d.max_contacts = FixIbdSuperquadric::kMaxContacts;
    d.has_shape = bodies.shape(i, d.shape);
    return d;
}

}  // namespace

// The record of restart_record.hpp: header, then field and ledger, then the contact records.
int FixIbdSuperquadric::pack_state(int i, double* buf) const {
    const ibd::ParticleSolver* s = solvers_[i].get();
    record::write_header(buf, record_definition(cfg_, *bodies_, i), s != nullptr, quat_[i]);
    if (s) s->pack(buf + record::kHeader);
    int n = record::kHeader + (s ? static_cast<int>(s->state_size()) : 0);
    if (s && model_) {  // contact records: partner key + area history, kMaxContacts of them
        ibd::lig::pack_contacts(exchange_.contacts(i), buf + n);
        n += kContactBlock;
    }
    return record::seal(buf, n);
}

// Nothing of a record is used before record::check has passed it. A damaged restart record is
// reported by init() (collectively, lowest atom id first), unless its length entry cannot be
// trusted: the fixes stored after it (fix contacthistory) would look for their data in the
// wrong place, so the run stops here. A damaged record from another rank is a bug: stop too.
void FixIbdSuperquadric::unpack_state(int i, const double* buf, long room) {
    ledger_.invalidate();
    solvers_[i].reset();
    exchange_.forget(i);
    const std::string why = record::check(buf, room > 0 ? room : state_doubles(), record_definition(cfg_, *bodies_, i));
    if (!why.empty()) {
        const long tag = static_cast<long>(atom->tag[i]);
        const std::string text = "atom " + std::to_string(tag) + (room > 0 ? ": restart data " : ": migrated data ") + why;
        if (room <= 0 || !record::length_consistent(buf, room, kMaxContacts)) {
            error_text_ = "fix ibd/superquadric: " + text;
            // error->one aborts without flushing: put the message where it survives the abort.
            for (FILE* out : {logfile, screen && !isatty(fileno(screen)) ? screen : nullptr})
                if (out) {
                    fprintf(out, "ERROR on proc %d: %s\n", comm->me, error_text_.c_str());
                    fflush(out);
                }
            error->one(FLERR, error_text_.c_str());
        }
        if (bad_restart_atom_ == 0 || tag < bad_restart_atom_) {
            bad_restart_atom_ = tag;
            bad_restart_why_ = text;
        }
        return;
    }
    quat_[i] = record::quaternion(buf);
    if (!record::has_body(buf)) return;
    solvers_[i] = build_solver(i);
    if (!solvers_[i]) return;
    solvers_[i]->unpack(record::body(buf));
    if (model_) exchange_.set_contacts(i, ibd::lig::unpack_contacts(record::contacts(buf, solvers_[i]->state_size())));
    refresh_stats(i);
}

int FixIbdSuperquadric::pack_exchange(int i, double* buf) {
    const int n = pack_state(i, buf);
    ledger_.invalidate();
    if (solvers_[i]) pending_.add(*solvers_[i], +1);  // leaves this rank; -1 where it arrives
    solvers_[i].reset();
    exchange_.forget(i);
    return n;
}

int FixIbdSuperquadric::unpack_exchange(int nlocal, double* buf) {
    unpack_state(nlocal, buf);
    if (solvers_[nlocal]) pending_.add(*solvers_[nlocal], -1);
    return static_cast<int>(buf[0]);
}

int FixIbdSuperquadric::pack_restart(int i, double* buf) {
    // An atom whose record could not be read has no field: writing it would lose its heat.
    if (bad_restart_atom_) {
        error_text_ = "fix ibd/superquadric: " + bad_restart_why_;
        error->one(FLERR, error_text_.c_str());
    }
    return pack_state(i, buf);
}

// The atom's extra values hold the records of every per-atom restart fix of the file, each
// starting with its length; this fix's is the nth (LIGGGHTS sums maxsize_restart into
// nextra_store, the values each atom can hold).
void FixIbdSuperquadric::unpack_restart(int nlocal, int nth) {
    const double* extra = atom->extra[nlocal];
    const long room = atom->nextra_store;
    long m = 0;
    for (int k = 0; k < nth && m < room; ++k) {
        const double len = extra[m];
        if (!(len >= 1 && len <= static_cast<double>(room - m)) || len != std::floor(len)) m = room;
        else m += static_cast<long>(len);
    }
    if (m >= room) {
        const long tag = static_cast<long>(atom->tag[nlocal]);
        if (bad_restart_atom_ == 0 || tag < bad_restart_atom_) {
            bad_restart_atom_ = tag;
            bad_restart_why_ = "atom " + std::to_string(tag) + ": restart data of the fixes stored before this one is damaged";
        }
        solvers_[nlocal].reset();
        return;
    }
    unpack_state(nlocal, extra + m, room - m);
}

int FixIbdSuperquadric::size_restart(int i) {
    return record::kHeader + (solvers_[i] ? static_cast<int>(solvers_[i]->state_size()) + contact_doubles() : 0);
}

int FixIbdSuperquadric::maxsize_restart() { return state_doubles(); }

// Global restart data: the ledger of particles that already left (the same on every rank).
// Every rank calls this (WriteRestart::write), so the pending tallies can be summed first.
// Layout: ibd::lig::ledger_record (ledger_totals.hpp).
void FixIbdSuperquadric::write_restart(FILE* fp) {
    fold_tallies();
    std::vector<double> local(booked_J_.begin(), booked_J_.end()), sum(kBooked + walls_.size());
    local.insert(local.end(), wall_J_.begin(), wall_J_.end());
    MPI_Allreduce(local.data(), sum.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM, world);
    if (comm->me != 0) return;
    const std::vector<double> list = ibd::lig::ledger_record(removed_, sum);
    const int size = static_cast<int>(list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list.data(), sizeof(double), list.size(), fp);
}

// Every rank reads the record; the sums restart on rank 0 only (compute_vector adds ranks up).
void FixIbdSuperquadric::restart(char* buf) {
    std::vector<double> booked;
    if (const std::string bad = ibd::lig::read_ledger_record(buf, static_cast<int>(walls_.size()), removed_, booked);
        !bad.empty())
        fail(bad);
    ledger_.invalidate();
    booked_J_.fill(0.0);
    std::fill(wall_J_.begin(), wall_J_.end(), 0.0);
    if (comm->me != 0) return;
    std::copy(booked.begin(), booked.begin() + kBooked, booked_J_.begin());
    std::copy(booked.begin() + kBooked, booked.end(), wall_J_.begin());
}

double FixIbdSuperquadric::memory_usage() {
    double bytes = static_cast<double>(solvers_.size()) * (sizeof(void*) + 4 * sizeof(double) +
                                                           (kColumns + kSlotColumns) * sizeof(double));
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) bytes += static_cast<double>(solvers_[i]->bytes());
    return bytes;
}
