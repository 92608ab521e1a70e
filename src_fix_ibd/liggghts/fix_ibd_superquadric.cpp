#include "liggghts/fix_ibd_superquadric.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <climits>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_atom.h"
#include "fix_property_global.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "variable.h"
#include "io/vtk_writer.hpp"

using namespace LAMMPS_NS;

namespace {

constexpr int kHeader = 6;  // count, has-solver flag, quaternion (w, x, y, z)

// splitmix64: a per-atom random stream from (seed, atom id), the same on any rank count.
double uniform(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

// Uniform random rotation (Shoemake, Graphics Gems III, 1992).
std::array<double, 4> random_quaternion(long seed, long tag) {
    std::uint64_t s = static_cast<std::uint64_t>(seed) * 0x100000001B3ull + static_cast<std::uint64_t>(tag);
    const double u1 = uniform(s), u2 = 2 * M_PI * uniform(s), u3 = 2 * M_PI * uniform(s);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    return {b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)};
}

// q <- exp(omega dt / 2) q for a world-frame angular velocity (exact for constant omega).
void rotate_by(std::array<double, 4>& q, const double* w, double dt) {
    const double rate = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (rate == 0) return;
    const double half = 0.5 * rate * dt, s = std::sin(half) / rate;
    const double dw = std::cos(half), dx = s * w[0], dy = s * w[1], dz = s * w[2];
    const std::array<double, 4> p = q;
    q = {dw * p[0] - dx * p[1] - dy * p[2] - dz * p[3], dw * p[1] + dx * p[0] + dy * p[3] - dz * p[2],
         dw * p[2] - dx * p[3] + dy * p[0] + dz * p[1], dw * p[3] + dx * p[2] - dy * p[1] + dz * p[0]};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= n;
}

}  // namespace

void FixIbdSuperquadric::Tally::add(const ibd::ParticleSolver& s, double sign) {
    const ibd::Ledger& l = s.ledger();
    energy += sign * s.energy();
    initial += sign * l.initial_J;
    boundary += sign * (l.boundary_J + l.source_J);
}

FixIbdSuperquadric::FixIbdSuperquadric(LAMMPS* lammps, int narg, char** arg) : Fix(lammps, narg, arg) {
    if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
        fail("needs per-atom radius, rmass and omega: use atom_style granular (or sphere)");
    const std::vector<std::string> words(arg + 3, arg + narg);
    if (const std::string bad = ibd::lig::parse_fix_args(words, atom->ntypes, cfg_); !bad.empty())
        fail(bad);
    if (cfg_.density == ibd::lig::DensitySource::Atom && !atom->density_flag)
        fail("keyword 'density atom' needs per-atom density (atom_style granular)");
    boundary_ = ibd::Boundary::from_rules(cfg_.grid, cfg_.rules, cfg_.corner_width);
    fetch_material();

    scalar_flag = vector_flag = 1;
    size_vector = kLedger;
    global_freq = 1;
    extscalar = 1;
    extvector = 1;
    peratom_flag = 1;
    size_peratom_cols = kColumns;
    peratom_freq = 1;
    restart_global = restart_peratom = 1;
    create_attribute = 1;
    nevery = 1;

    grow_arrays(atom->nmax);
    atom->add_callback(0);
    atom->add_callback(1);
    comm->maxexchange_fix += state_doubles();
}

FixIbdSuperquadric::~FixIbdSuperquadric() {
    atom->delete_callback(id, 0);
    atom->delete_callback(id, 1);
    comm->maxexchange_fix -= state_doubles();
    memory->destroy(stats_);
}

void FixIbdSuperquadric::fail(const std::string& msg) {
    // Kept in a member: LIGGGHTS may print the message again while unwinding from error->all.
    error_text_ = "fix ibd/superquadric: " + msg;
    error->all(FLERR, error_text_.c_str());
    throw std::logic_error(msg);  // not reached: error->all ends the run
}

int FixIbdSuperquadric::setmask() { return FixConst::END_OF_STEP; }

int FixIbdSuperquadric::state_doubles() const {
    return kHeader + cfg_.grid * cfg_.grid * cfg_.grid + 3;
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
    int bad = 0;
    MPI_Allreduce(&bad_restart_, &bad, 1, MPI_INT, MPI_MAX, world);
    if (bad)
        fail("restart data does not match grid " + std::to_string(cfg_.grid) +
             " (re-specify the fix with the grid it was written with)");
    if (!cfg_.t0_variable.empty()) {
        const int iv = input->variable->find(const_cast<char*>(cfg_.t0_variable.c_str()));
        if (iv < 0) fail("keyword 'initial_temperature': variable '" + cfg_.t0_variable + "' does not exist");
        if (!input->variable->equalstyle(iv) && !input->variable->atomstyle(iv))
            fail("keyword 'initial_temperature': variable '" + cfg_.t0_variable +
                 "' is neither equal- nor atom-style");
    }
    if (cfg_.convection_rule >= 0) {
        fix_h_ = static_cast<FixPropertyAtom*>(modify->find_fix_property(
            cfg_.h_property.c_str(), "property/atom", "scalar", 0, 0, style, false));
        fix_tinf_ = static_cast<FixPropertyAtom*>(modify->find_fix_property(
            cfg_.tinf_property.c_str(), "property/atom", "scalar", 0, 0, style, false));
        if (!fix_h_ || !fix_tinf_)
            fail("keyword 'convection property/atom': no scalar 'fix property/atom' with ID '" +
                 (fix_h_ ? cfg_.tinf_property : cfg_.h_property) + "'");
    }
}

void FixIbdSuperquadric::setup(int) {
    fold_tallies();
    create_missing();
    for (int i = 0; i < atom->nlocal; ++i) refresh_stats(i);
    write_vtk();
}

void FixIbdSuperquadric::post_run() { fold_tallies(); }

// One DEM step: orientations every step; the thermal step every `every` steps; particles that
// appeared this step start at the next thermal step.
void FixIbdSuperquadric::end_of_step() {
    rotate_orientations();
    if (update->ntimestep % cfg_.every == 0) thermal_step();
    fold_tallies();
    create_missing();
    write_vtk();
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
    if (!ibd::lig::atom_shape(cfg_, atom->type[i], atom->radius[i], shape)) return nullptr;
    try {
        return ibd::make_solver(shape, cfg_.grid, material_of(i, shape), boundary_, cfg_.precision);
    } catch (const std::exception& e) {
        error_text_ = "fix ibd/superquadric: atom " + std::to_string(atom->tag[i]) + ": " + e.what();
        error->one(FLERR, error_text_.c_str());
    }
    return nullptr;
}

std::array<double, 4> FixIbdSuperquadric::initial_orientation(int i) const {
    return cfg_.orientation_random ? random_quaternion(cfg_.seed, atom->tag[i]) : cfg_.q_fixed;
}

// Start solvers for owned group atoms that have none (create_atoms, fix insert/*, read_data).
void FixIbdSuperquadric::create_missing() {
    for (std::size_t j = atom->nlocal; j < solvers_.size(); ++j) retire(static_cast<int>(j));
    int counts[2] = {0, 0}, global[2];  // new atoms, smallest type without a shape (as -type)
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!(atom->mask[i] & groupbit) || solvers_[i]) continue;
        ++counts[0];
        if (!cfg_.shapes.count(atom->type[i])) counts[1] = std::max(counts[1], atom->type[i]);
    }
    MPI_Allreduce(counts, global, 2, MPI_INT, MPI_MAX, world);
    if (global[1])
        fail("keyword 'shape': no shape given for atom type " + std::to_string(global[1]) +
             " (an atom of that type is in the fix group)");
    if (!global[0]) return;
    const std::vector<double> t0 = initial_temperatures(counts[0]);
    for (int i = 0; i < atom->nlocal; ++i)
        if ((atom->mask[i] & groupbit) && !solvers_[i]) create_for(i, t0.empty() ? cfg_.t0 : t0[i]);
}

// Initial temperatures per local atom when initial_temperature names a variable (collective).
std::vector<double> FixIbdSuperquadric::initial_temperatures(int) {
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
    quat_[i] = initial_orientation(i);
    refresh_stats(i);
}

// A particle leaves for good (deleted, or its slot is reused): its heat goes to the ledger.
void FixIbdSuperquadric::retire(int j) {
    if (!solvers_[j]) return;
    pending_.add(*solvers_[j], +1);
    solvers_[j].reset();
}

void FixIbdSuperquadric::fold_tallies() {
    double local[3] = {pending_.energy, pending_.initial, pending_.boundary}, sum[3];
    MPI_Allreduce(local, sum, 3, MPI_DOUBLE, MPI_SUM, world);
    removed_.energy += sum[0];
    removed_.initial += sum[1];
    removed_.boundary += sum[2];
    pending_ = Tally{};
}

// ---------------------------------------------------------------- the thermal step

void FixIbdSuperquadric::thermal_step() {
    const double dt = cfg_.every * update->dt;
    apply_per_atom_convection();
    gather_sources();
    const int n = atom->nlocal;
    std::vector<long> bad_cell(n, -1);
#pragma omp parallel for schedule(dynamic, 4) if (n >= 16)
    for (int i = 0; i < n; ++i) {
        if (!solvers_[i]) continue;
        const ibd::AdvanceResult r = solvers_[i]->advance(dt, cfg_.scheme);
        if (!r.ok) bad_cell[i] = std::max(r.bad_cell, 0L);
    }
    check_finite(bad_cell);
    for (int i = 0; i < n; ++i) refresh_stats(i);
}

// Robin coefficients per atom from fix property/atom (convection property/atom HFIX TFIX).
void FixIbdSuperquadric::apply_per_atom_convection() {
    if (cfg_.convection_rule < 0) return;
    const double *h = fix_h_->vector_atom, *tinf = fix_tinf_->vector_atom;
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!solvers_[i]) continue;
        ibd::Boundary b = solvers_[i]->boundary();
        const ibd::PatchBc bc = ibd::PatchBc::robin(h[i], tinf[i]);
        if (b.values[cfg_.convection_rule + 1] == bc) continue;
        b.values[cfg_.convection_rule + 1] = bc;
        solvers_[i]->set_boundary(b);
    }
}

// Boundary sources per particle (ParticleSolver::set_sources): the seam for contact heat, which
// a later issue fills from the neighbour list. Nothing adds heat this way yet.
void FixIbdSuperquadric::gather_sources() {}

void FixIbdSuperquadric::check_finite(const std::vector<long>& bad_cell) {
    long local = 0, global = 0;
    for (int i = 0; i < static_cast<int>(bad_cell.size()); ++i)
        if (bad_cell[i] >= 0 && (local == 0 || atom->tag[i] < local)) local = atom->tag[i];
    for (int i = 0; i < static_cast<int>(bad_cell.size()); ++i)
        if (bad_cell[i] >= 0 && atom->tag[i] == local)
            fprintf(stderr, "fix ibd/superquadric: atom %ld: non-finite temperature in cell %ld\n",
                    local, bad_cell[i]);
    // Lowest offending id over all ranks (ids are > 0; 0 means none).
    long key = local ? -local : LONG_MIN;
    MPI_Allreduce(&key, &global, 1, MPI_LONG, MPI_MAX, world);
    if (global != LONG_MIN)
        fail("non-finite temperature in atom id " + std::to_string(-global) + " at step " +
             std::to_string(update->ntimestep) + " (thermal step too large or bad boundary values?)");
}

void FixIbdSuperquadric::rotate_orientations() {
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) rotate_by(quat_[i], atom->omega[i], update->dt);
}

void FixIbdSuperquadric::refresh_stats(int i) {
    if (!solvers_[i]) {
        std::fill(stats_[i], stats_[i] + kColumns, 0.0);
        return;
    }
    const ibd::Stats s = solvers_[i]->stats();
    const double v[kColumns] = {s.mean_T, s.min_T, s.max_T, s.center_T, s.surface_T, s.heat_rate_W};
    std::copy(v, v + kColumns, stats_[i]);
}

// ---------------------------------------------------------------- outputs

double FixIbdSuperquadric::compute_scalar() {
    double local = 0, sum = 0;
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) local += solvers_[i]->energy();
    MPI_Allreduce(&local, &sum, 1, MPI_DOUBLE, MPI_SUM, world);
    return sum;
}

// 1 stored, 2 added through boundaries, 3 removed with deleted/lost particles, 4 imbalance,
// 5 inserted (initial heat of created particles), 6 imbalance / largest term.
double FixIbdSuperquadric::compute_vector(int k) {
    double local[4] = {0, 0, 0, 0}, sum[4];
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!solvers_[i]) continue;
        local[0] += solvers_[i]->energy();
        local[1] += solvers_[i]->ledger().initial_J;
        local[2] += solvers_[i]->ledger().boundary_J + solvers_[i]->ledger().source_J;
    }
    local[3] = pending_.energy;
    local[1] += pending_.initial;
    local[2] += pending_.boundary;
    MPI_Allreduce(local, sum, 4, MPI_DOUBLE, MPI_SUM, world);
    const double stored = sum[0], inserted = sum[1] + removed_.initial;
    const double boundary = sum[2] + removed_.boundary, removed = sum[3] + removed_.energy;
    const double imbalance = stored - inserted - boundary + removed;
    const double scale = std::max({std::fabs(stored), std::fabs(inserted), std::fabs(boundary),
                                   std::fabs(removed), 1e-300});
    const double v[kLedger] = {stored, boundary, removed, imbalance, inserted, imbalance / scale};
    return v[k];
}

// Internal fields as VTK: PREFIX_STEP_RANK.vts/.vtm per rank, listed in PREFIX.pvd.
void FixIbdSuperquadric::write_vtk() {
    const bigint step = update->ntimestep;
    if (cfg_.vtk_every <= 0 || step % cfg_.vtk_every != 0 || step == last_vtk_step_) return;
    last_vtk_step_ = step;
    std::vector<ibd::io::FieldBlock> blocks;
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i])
            blocks.push_back({solvers_[i].get(), {{atom->x[i][0], atom->x[i][1], atom->x[i][2]}, quat_[i]},
                              static_cast<long>(atom->tag[i])});
    const std::string ext = blocks.size() == 1 ? ".vts" : ".vtm";
    std::string why;
    int ok = 1, all_ok = 1, nb = static_cast<int>(blocks.size());
    if (!blocks.empty())
        ok = ibd::io::write_fields(cfg_.vtk_prefix + "_" + std::to_string(step) + "_" +
                                       std::to_string(comm->me) + ext, blocks, why);
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, world);
    if (!all_ok) fail("keyword 'vtk_prefix': " + (why.empty() ? "writing failed on a rank" : why));
    std::vector<int> counts(comm->nprocs);
    MPI_Gather(&nb, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
    if (comm->me != 0) return;
    for (int r = 0; r < comm->nprocs; ++r)
        if (counts[r]) vtk_series_.emplace_back(step, r), vtk_blocks_.push_back(counts[r]);
    std::ofstream pvd(cfg_.vtk_prefix + ".pvd");
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    const std::string base = cfg_.vtk_prefix.substr(cfg_.vtk_prefix.find_last_of('/') + 1);
    for (std::size_t e = 0; e < vtk_series_.size(); ++e)
        pvd << "  <DataSet timestep=\"" << vtk_series_[e].first * update->dt << "\" part=\""
            << vtk_series_[e].second << "\" file=\"" << base << "_" << vtk_series_[e].first << "_"
            << vtk_series_[e].second << (vtk_blocks_[e] == 1 ? ".vts" : ".vtm") << "\"/>\n";
    pvd << "</Collection>\n</VTKFile>\n";
}

// ---------------------------------------------------------------- per-atom data

void FixIbdSuperquadric::grow_arrays(int nmax) {
    const int old = static_cast<int>(solvers_.size());
    solvers_.resize(std::max(nmax, old));
    quat_.resize(solvers_.size(), cfg_.q_fixed);
    memory->grow(stats_, static_cast<int>(solvers_.size()), kColumns, "ibd/superquadric:stats");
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
    solvers_[j] = std::move(solvers_[i]);
    quat_[j] = quat_[i];
    std::copy(stats_[i], stats_[i] + kColumns, stats_[j]);
}

int FixIbdSuperquadric::pack_state(int i, double* buf) const {
    const ibd::ParticleSolver* s = solvers_[i].get();
    buf[1] = s ? 1 : 0;
    std::copy(quat_[i].begin(), quat_[i].end(), buf + 2);
    if (s) s->pack(buf + kHeader);
    const int n = kHeader + (s ? static_cast<int>(s->state_size()) : 0);
    buf[0] = n;
    return n;
}

void FixIbdSuperquadric::unpack_state(int i, const double* buf) {
    std::copy(buf + 2, buf + kHeader, quat_[i].begin());
    solvers_[i].reset();
    if (buf[1] == 0) return;
    if (static_cast<int>(buf[0]) != state_doubles()) {
        bad_restart_ = 1;
        return;
    }
    solvers_[i] = build_solver(i);
    if (solvers_[i]) solvers_[i]->unpack(buf + kHeader);
    refresh_stats(i);
}

int FixIbdSuperquadric::pack_exchange(int i, double* buf) {
    const int n = pack_state(i, buf);
    if (solvers_[i]) pending_.add(*solvers_[i], +1);  // leaves this rank; -1 where it arrives
    solvers_[i].reset();
    return n;
}

int FixIbdSuperquadric::unpack_exchange(int nlocal, double* buf) {
    unpack_state(nlocal, buf);
    if (solvers_[nlocal]) pending_.add(*solvers_[nlocal], -1);
    return static_cast<int>(buf[0]);
}

int FixIbdSuperquadric::pack_restart(int i, double* buf) { return pack_state(i, buf); }

void FixIbdSuperquadric::unpack_restart(int nlocal, int nth) {
    double** extra = atom->extra;
    int m = 0;
    for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[nlocal][m]);
    unpack_state(nlocal, &extra[nlocal][m]);
}

int FixIbdSuperquadric::size_restart(int i) {
    return kHeader + (solvers_[i] ? static_cast<int>(solvers_[i]->state_size()) : 0);
}

int FixIbdSuperquadric::maxsize_restart() { return state_doubles(); }

// Global restart data: the ledger of particles that already left (the same on every rank).
// Every rank calls this (WriteRestart::write), so the pending tallies can be summed first.
void FixIbdSuperquadric::write_restart(FILE* fp) {
    fold_tallies();
    if (comm->me != 0) return;
    const double list[3] = {removed_.energy, removed_.initial, removed_.boundary};
    const int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 3, fp);
}

void FixIbdSuperquadric::restart(char* buf) {
    double list[3];
    std::memcpy(list, buf, sizeof(list));
    removed_ = {list[0], list[1], list[2]};
}

double FixIbdSuperquadric::memory_usage() {
    double bytes = static_cast<double>(solvers_.size()) * (sizeof(void*) + 4 * sizeof(double) +
                                                           kColumns * sizeof(double));
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) bytes += static_cast<double>(solvers_[i]->bytes());
    return bytes;
}
