// The scheme table. Each scheme advances a Stepper by dt and keeps its ledger consistent with
// the update it makes, so that stored heat minus heat in stays constant to round-off.
#include <cmath>
#include <sstream>

#include "ibd/integrator.hpp"

namespace ibd {

namespace {

constexpr long kNanCheckInterval = 64;  // sub-steps between non-finite scans

template <class Real> bool check_finite(Stepper<Real>& s, long substep, AdvanceResult& res) {
    const long bad = first_non_finite(s.t, s.cells);
    if (bad < 0) return true;
    res.ok = false;
    res.bad_cell = bad;
    res.bad_substep = substep;
    std::ostringstream msg;
    msg << "non-finite temperature in cell " << bad << " at sub-step " << substep;
    res.message = msg.str();
    return false;
}

// Forward Euler (the report's scheme) at the largest step that is both inside the Gershgorin
// stability bound and a convex update: dt_sub = min(dt_stable, dt_positive).
template <class Real> AdvanceResult advance_euler(Stepper<Real>& s, double dt) {
    AdvanceResult res;
    const double limit = std::min(s.dt_stable, s.dt_positive);
    const long n = std::max(1L, static_cast<long>(std::ceil(dt / limit * (1.0 - 1e-12))));
    const double h = dt / n;
    Real* r = s.scratch(0);
    const Real scale = static_cast<Real>(s.inv_mass_scale * h);
    for (long step = 0; step < n; ++step) {
        s.residual(s.t, r);
        s.ledger->boundary_J += h * boundary_heat_rate(s.op, s.t);
        s.ledger->source_J += h * s.source_rate();
        for (std::size_t c = 0; c < s.cells; ++c) s.t[c] += scale * r[c] * s.inv_vol[c];
        if ((step + 1) % kNanCheckInterval == 0 && !check_finite(s, step, res)) break;
    }
    res.substeps = n;
    res.sweeps = n;
    res.dt_sub = h;
    if (res.ok) check_finite(s, n, res);
    return res;
}

const std::vector<SchemeEntry> kSchemes = {
    {"euler", "forward Euler at the computed stable step (the report's scheme)",
     &advance_euler<double>, &advance_euler<float>},
};

}  // namespace

const std::vector<SchemeEntry>& scheme_table() { return kSchemes; }

const SchemeEntry* find_scheme(const std::string& name) {
    for (const SchemeEntry& e : kSchemes)
        if (name == e.name) return &e;
    return nullptr;
}

std::string scheme_names() {
    std::string out;
    for (const SchemeEntry& e : kSchemes) out += (out.empty() ? "" : "|") + std::string(e.name);
    return out;
}

}  // namespace ibd
