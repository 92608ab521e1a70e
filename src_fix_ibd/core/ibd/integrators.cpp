// The scheme table. Each scheme advances a Stepper by dt and keeps its ledger consistent with
// the update it makes, so that stored heat minus heat in stays constant to round-off.
// euler and auto live here, rkl2 in rkl2.cpp, implicit / implicit-be in implicit.cpp.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ibd/fct.hpp"
#include "ibd/table.hpp"
#include "ibd/integrator.hpp"
#include "ibd/schemes.hpp"
#include "ibd/sweep.hpp"

namespace ibd {

namespace schemes {

template <class Real> bool check_finite(const Stepper<Real>& s, long substep, AdvanceResult& res) {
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
template bool check_finite<double>(const Stepper<double>&, long, AdvanceResult&);
template bool check_finite<float>(const Stepper<float>&, long, AdvanceResult&);

bool check_step(double dt, AdvanceResult& res) {
    if (std::isfinite(dt) && dt > 0) return true;
    res.ok = false;
    std::ostringstream msg;
    msg << "time step dt = " << dt << " must be finite and > 0";
    res.message = msg.str();
    return false;
}

template <class Real> double diffusion_rate(const Stepper<Real>& s) {
    // flux_scale = k L h, inv_mass_scale = 1 / (rho c_p L^3), h = 2 / n.
    return double(s.op.flux_scale) * s.inv_mass_scale * s.op.n / 2.0;
}

}  // namespace schemes

namespace {

using namespace schemes;

constexpr long kNanCheckInterval = 64;  // sub-steps between non-finite scans

// Forward Euler (the report's scheme) at the largest step that is both inside the Gershgorin
// stability bound and a convex update: dt_sub = min(dt_stable, dt_positive).
// The counts of an euler advance that took `step` of `n` sub-steps of h (all of them when ok).
template <class Real>
AdvanceResult finish_euler(Stepper<Real>& s, long n, long step, double h, AdvanceResult& res) {
    res.substeps = res.ok ? n : step + 1;
    res.sweeps = res.substeps;
    res.dt_sub = h;
    if (res.ok) check_finite(s, n, res);
    return res;
}

template <class Real> AdvanceResult advance_euler(Stepper<Real>& s, double dt) {
    AdvanceResult res;
    if (!check_step(dt, res)) return res;
    const double limit = std::min(s.dt_stable, s.dt_positive);
    const long n = std::max(1L, static_cast<long>(std::ceil(dt / limit * (1.0 - 1e-12))));
    const double h = dt / n;
    const Real scale = static_cast<Real>(s.inv_mass_scale * h);
    long step = 0;
    if (s.sweep && !s.parallel) {  // fused in-place sweep, same numbers (sweep.hpp)
        EulerSweep<Real> sweep(*s.sweep, s.op, s.sweep->inv_volume(), scale, *s.sources);
        const double source_rate = s.source_rate();
        for (; step < n; ++step) {
            s.ledger->boundary_J += h * sweep.substep(s.t);
            s.ledger->source_J += h * source_rate;
            if ((step + 1) % kNanCheckInterval == 0 && !check_finite(s, step, res)) break;
        }
        return finish_euler(s, n, step, h, res);
    }
    Real* r = s.scratch(0);
    for (; step < n; ++step) {
        s.residual(s.t, r);
        s.ledger->boundary_J += h * boundary_heat_rate(s.op, s.t);
        s.ledger->source_J += h * s.source_rate();
        for (std::size_t c = 0; c < s.cells; ++c) s.t[c] += scale * r[c] * s.inv_vol[c];
        if ((step + 1) % kNanCheckInterval == 0 && !check_finite(s, step, res)) break;
    }
    return finish_euler(s, n, step, h, res);
}

template <class Real> AdvanceResult advance_cn(Stepper<Real>& s, double dt) {
    return advance_theta(s, dt, 0.5);
}
template <class Real> AdvanceResult advance_be(Stepper<Real>& s, double dt) {
    return advance_theta(s, dt, 1.0);
}

// "auto": the cheapest scheme whose temporal error at this dt meets kAutoTolerance.
// z = pi^2 (alpha / L^2) dt is the step measured on the slowest diffusion mode of a sphere of
// radius L (L = largest semi-axis; every other shape's slowest mode decays faster, so z is an
// upper bound). The local error of a second-order scheme on that mode is ~ z^3 / 12 per step,
// i.e. a relative error ~ z^2 / 12 per unit of z. Rule:
//   1. dt <= min(dt_stable, dt_positive): euler (one sweep, convex update); also when euler's
//      sub-steps at that limit are at most kEulerPerRkl2Stage x the rkl2 stages (an rkl2 stage
//      costs about two in-place euler sweeps: it keeps three more fields; measured on the
//      2000-particle poured bed, dt = 4 dt_stable: euler 5 sweeps 4x faster than auto's rkl2);
//   2. z^2 / 12 <= tol: a second-order scheme: rkl2 when it needs at most kRkl2MaxStages
//      sweeps (about the cost of one TR-BDF2 step: two solves of ~16 ILUT-preconditioned
//      products plus the set-up share; measured 30-60 kernel sweeps per step at grid 32), else
//      trbdf2. Crank-Nicolson is never picked: it does not damp the stiff corner modes
//      (R(-inf) = -1), see docs/integrators.md;
//   3. otherwise no scheme meets tol at this dt: implicit-be (L-stable, damps every mode,
//      bounded), and the accuracy is limited by dt.
// The rule depends only on dt and the particle, never on earlier calls.
constexpr double kAutoTolerance = 1e-3;
constexpr int kRkl2MaxStages = 50;

constexpr double kEulerPerRkl2Stage = 2;

const char* auto_choice(double dt, double dt_explicit, double dt_stable, double rate) {
    if (dt <= dt_explicit) return "euler";
    if (std::ceil(dt / dt_explicit) <= kEulerPerRkl2Stage * rkl2_stages(dt / dt_stable)) return "euler";
    const double z = M_PI * M_PI * rate * dt;
    if (z * z / 12.0 > kAutoTolerance) return "implicit-be";
    return rkl2_stages(dt / dt_stable) <= kRkl2MaxStages ? "rkl2" : "trbdf2";
}

template <class Real> AdvanceResult advance_auto(Stepper<Real>& s, double dt) {
    AdvanceResult res;
    if (!check_step(dt, res)) return res;
    const std::string name = auto_choice(dt, std::min(s.dt_stable, s.dt_positive), s.dt_stable,
                                         diffusion_rate(s));
    const SchemeEntry* e = find_scheme(name);
    if constexpr (sizeof(Real) == sizeof(double)) res = e->run_double(s, dt);
    else res = e->run_float(s, dt);
    res.message = res.message.empty() ? "auto: " + name : "auto: " + name + ": " + res.message;
    return res;
}

const std::vector<SchemeEntry> kSchemes = {
    {"euler", "forward Euler at the computed stable step (the report's scheme)",
     &advance_euler<double>, &advance_euler<float>},
    {"euler-fct", "forward Euler with flux-corrected cross terms: discrete maximum principle (fct.cpp)",
     &advance_euler_fct<double>, &advance_euler_fct<float>},
    {"rkl2", "RKL2 super-time-stepping (Meyer et al. 2014), s stages from dt / dt_stable",
     &advance_rkl2<double>, &advance_rkl2<float>},
    {"implicit", "Crank-Nicolson, BiCGSTAB + ILUT on the assembled matrix, one step of dt",
     &advance_cn<double>, &advance_cn<float>},
    {"implicit-be", "backward Euler, BiCGSTAB + ILUT on the assembled matrix, one step of dt",
     &advance_be<double>, &advance_be<float>},
    {"trbdf2", "TR-BDF2 (L-stable, second order): CN stage + BDF2 stage, BiCGSTAB + ILUT",
     &advance_trbdf2<double>, &advance_trbdf2<float>},
    {"auto", "cheapest of euler / rkl2 / trbdf2 / implicit-be meeting 1e-3 at this dt",
     &advance_auto<double>, &advance_auto<float>},
};

}  // namespace

const std::vector<SchemeEntry>& scheme_table() { return kSchemes; }

const SchemeEntry* find_scheme(const std::string& name) { return find_entry(kSchemes, name); }

std::string scheme_names() { return entry_names(kSchemes); }

}  // namespace ibd
