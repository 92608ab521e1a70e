// fix ibd/superquadric: the per-atom properties of fix heat/gran (docs/liggghts.md, "heat/gran's
// per-atom properties"), so that decks and CFD-DEM couplings written for it work unchanged:
//   Temp       (kept current) the particle's area-mean surface temperature, K: what a fluid and a
//              contact partner see of it (f_ID[5]);
//   heatFlux   (kept current) net heat rate into the particle, W (f_ID[6]);
//   heatSource (read when it exists) W generated inside, spread over the volume by mass (with
//              the atom-style variable of `heat_generation TYPE total v_name`, if any);
//   convectiveHeatFlux (read when it exists) W from a fluid, spread over the surface by area.
// The fix creates Temp, heatFlux and heatSource unless the deck did (then it adopts them). Writing Temp from
// outside (`set ... property/atom Temp`) between thermal steps makes that particle's field uniform
// at the new value at the next thermal step; the change of stored heat is booked as f_ID[11].
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "atom.h"
#include "error.h"
#include "fix_property_atom.h"
#include "input.h"
#include "liggghts/fix_ibd_superquadric.h"
#include "modify.h"
#include "variable.h"

using namespace LAMMPS_NS;

namespace {

FixPropertyAtom* find_scalar_property(Modify* modify, const char* name, const char* caller) {
    return static_cast<FixPropertyAtom*>(
        modify->find_fix_property(name, "property/atom", "scalar", 0, 0, caller, false));
}

}  // namespace

// After the constructor (and after unpack_restart): adopt or create Temp and heatFlux, then write
// them for every particle that already has a field (restart), so that nothing reads as `set`.
void FixIbdSuperquadric::post_create() {
    adopt_properties();
    for (int i = 0; i < atom->nlocal; ++i)
        if (solvers_[i]) write_properties(i);
}

void FixIbdSuperquadric::adopt_properties() {
    fix_temp_ = find_scalar_property(modify, "Temp", style);
    temp_adopted_ = fix_temp_ != nullptr;
    temp_default_ = cfg_.t0_variable.empty() ? cfg_.t0 : 0.0;
    const std::string t0 = std::to_string(temp_default_);
    if (!fix_temp_) {
        const char* arg[9] = {"Temp", "all", "property/atom", "Temp", "scalar", "no", "yes", "no", t0.c_str()};
        fix_temp_ = modify->add_fix_property_atom(9, const_cast<char**>(arg), style);
    }
    // heatFlux (written) and heatSource (read; a deck `set`s it, as fix heat/gran's decks do).
    for (const char* name : {"heatFlux", "heatSource"}) {
        if (find_scalar_property(modify, name, style)) continue;
        const char* arg[9] = {name, "all", "property/atom", name, "scalar", "no", "yes", "no", "0"};
        modify->add_fix_property_atom(9, const_cast<char**>(arg), style);
    }
    fix_heat_flux_ = find_scalar_property(modify, "heatFlux", style);
}

// init(): pointers again (fixes may have been added or re-made between runs).
void FixIbdSuperquadric::find_properties() {
    fix_temp_ = find_scalar_property(modify, "Temp", style);
    fix_heat_flux_ = find_scalar_property(modify, "heatFlux", style);
    if (!fix_temp_ || !fix_heat_flux_)
        fail("'fix property/atom Temp' and 'heatFlux' (scalar) are needed and were removed or redefined");
    fix_heat_source_ = find_scalar_property(modify, "heatSource", style);
    fix_convective_ = find_scalar_property(modify, "convectiveHeatFlux", style);
}

void FixIbdSuperquadric::write_properties(int i) {
    if (!fix_temp_ || !fix_heat_flux_) return;
    fix_temp_->vector_atom[i] = stats_[i][4];
    fix_heat_flux_->vector_atom[i] = stats_[i][5];
}

// Temp of a particle with a field differs from its own surface temperature only when something
// else wrote it (write_properties keeps them equal bit for bit, through exchange and sort).
bool FixIbdSuperquadric::temperature_was_set(int i) const {
    return fix_temp_ && solvers_[i] && fix_temp_->vector_atom[i] != stats_[i][4];
}

// Initial temperature of a new particle: its Temp when the deck defined Temp itself, or when a
// `set` gave it a value other than the default this fix created Temp with; else t0.
double FixIbdSuperquadric::initial_temperature_of(int i, double t0) {
    if (!fix_temp_) return t0;
    const double t = fix_temp_->vector_atom[i];
    if (!temp_adopted_ && t == temp_default_) return t0;
    if (!(t > 0) || !std::isfinite(t)) {
        error_text_ = "fix ibd/superquadric: atom " + std::to_string(atom->tag[i]) + ": property/atom Temp = " +
                      std::to_string(t) + " is not a temperature > 0 K";
        error->one(FLERR, error_text_.c_str());
    }
    return t;
}

// `set ... property/atom Temp T` since the last thermal step: a uniform field at T. The ledger
// keeps inserted and boundary heat as they were and books the change of stored heat (f_ID[11]).
void FixIbdSuperquadric::apply_external_temperatures() {
    for (int i = 0; i < atom->nlocal; ++i) {
        if (!temperature_was_set(i)) continue;
        const double t = fix_temp_->vector_atom[i];
        if (!(t > 0) || !std::isfinite(t)) {
            error_text_ = "fix ibd/superquadric: atom " + std::to_string(atom->tag[i]) +
                          ": property/atom Temp was set to " + std::to_string(t) + " (not a temperature > 0 K)";
            error->one(FLERR, error_text_.c_str());
        }
        ibd::ParticleSolver& s = *solvers_[i];
        const ibd::Ledger before = s.ledger();
        const double e_before = s.energy();
        s.fill(t);
        const double e_after = s.energy();
        pending_.initial += before.initial_J - e_after;
        pending_.boundary += before.heat_in();
        booked_J_[kSetJ] += e_after - e_before;
        refresh_stats(i);
        if (i < static_cast<int>(restat_.size())) restat_[i] = 1;
    }
}

// heatSource over the volume (cells by their volume: by mass, density being uniform) and
// convectiveHeatFlux over the surface (boundary faces by their area), each booked on its own.
void FixIbdSuperquadric::add_property_sources(int i, std::vector<ibd::PointSource>& sources, double dt) {
    const double from_variable = variable_source_W_.empty() ? 0.0 : variable_source_W_[i];
    const double generated = (fix_heat_source_ ? fix_heat_source_->vector_atom[i] : 0.0) + from_variable;
    const double convective = fix_convective_ ? fix_convective_->vector_atom[i] : 0.0;
    if (generated == 0 && convective == 0) return;
    if (!std::isfinite(generated) || !std::isfinite(convective)) {
        error_text_ = "fix ibd/superquadric: atom " + std::to_string(atom->tag[i]) +
                      (std::isfinite(from_variable)
                           ? ": property/atom heatSource or convectiveHeatFlux is not finite"
                           : ": keyword 'heat_generation': variable '" +
                                 cfg_.generation_variables.at(atom->type[i]) + "' is not finite");
        error->one(FLERR, error_text_.c_str());
    }
    const ibd::Metric& m = solvers_[i]->metric();
    if (generated != 0) {
        const std::vector<double>& vol = m.volume();
        double total = 0;  // the sum, so that the sources add up to `generated` to round-off
        for (const double v : vol) total += v;
        for (std::size_t c = 0; c < vol.size(); ++c) sources.push_back({c, generated * (vol[c] / total)});
        booked_J_[kGeneratedJ] += generated * dt;
    }
    if (convective != 0) {
        const std::vector<double>& area = m.barea<double>();
        const std::vector<std::uint32_t>& cell = m.boundary_face_cells();
        double total = 0;
        for (const double a : area) total += a;
        for (std::size_t f = 0; f < area.size(); ++f) sources.push_back({cell[f], convective * (area[f] / total)});
        booked_J_[kConvectiveJ] += convective * dt;
    }
}

bool FixIbdSuperquadric::has_property_sources() const {
    return fix_heat_source_ || fix_convective_ || !cfg_.generation_variables.empty();
}

void FixIbdSuperquadric::check_generation_variables() {
    for (const auto& [type, name] : cfg_.generation_variables) {
        const int iv = input->variable->find(const_cast<char*>(name.c_str()));
        if (iv < 0) fail("keyword 'heat_generation': variable '" + name + "' does not exist");
        if (!input->variable->atomstyle(iv))
            fail("keyword 'heat_generation': variable '" + name + "' is not atom-style (W per particle)");
    }
}

// Each distinct variable once per thermal step over the fix group (others get 0 W); atoms of a
// type without a total variable get 0 W.
void FixIbdSuperquadric::evaluate_generation_variables() {
    if (cfg_.generation_variables.empty()) return;
    const int n = atom->nlocal;
    variable_source_W_.assign(n, 0.0);
    std::vector<double> values(std::max(n, 1));
    std::set<std::string> names;
    for (const auto& entry : cfg_.generation_variables) names.insert(entry.second);
    for (const std::string& name : names) {
        const int iv = input->variable->find(const_cast<char*>(name.c_str()));
        input->variable->compute_atom(iv, igroup, values.data(), 1, 0);
        for (int i = 0; i < n; ++i) {
            const auto it = cfg_.generation_variables.find(atom->type[i]);
            if (it != cfg_.generation_variables.end() && it->second == name) variable_source_W_[i] = values[i];
        }
    }
}
