// The scheme table. Each scheme advances a Stepper by dt and keeps its ledger consistent with
// the update it makes, so that stored heat minus heat in stays constant to round-off.
// euler and auto live here, rkl2 in rkl2.cpp, implicit / implicit-be in implicit.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "ibd/fct.hpp"
#include "ibd/table.hpp"
#include "ibd/integrator.hpp"
#include "ibd/kernel.hpp"
#include "ibd/schemes.hpp"
#include "ibd/sweep.hpp"

namespace ibd {

namespace schemes {

template <class Real> bool check_finite(const Stepper<Real>& s, long substep, AdvanceResult& res) {
    for (std::size_t c = 0; c < s.cells; ++c) {
        const double v = s.t[c];
        if (std::isfinite(v) && v >= s.allowed_lo && v <= s.allowed_hi) continue;
        res.ok = false;
        res.bad_cell = static_cast<long>(c);
        res.bad_substep = substep;
        std::ostringstream msg;
        if (!std::isfinite(v)) {
            msg << "non-finite temperature in cell " << c << " at sub-step " << substep;
        } else {
            msg << "temperature " << v << " in cell " << c << " at sub-step " << substep
                << " left [" << s.allowed_lo << ", " << s.allowed_hi << "], the range of the step's "
                << "data widened by the documented excursion of " << s.scheme
                << ": the scheme diverges at this step (use a smaller dt, implicit-be or trbdf2)";
        }
        res.message = msg.str();
        return false;
    }
    return true;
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

template <class Real>
bool check_sweeps(const Stepper<Real>& s, double dt, double sweeps, const std::string& what,
                  AdvanceResult& res) {
    if (sweeps <= static_cast<double>(s.max_sweeps)) return true;
    res.ok = false;
    std::ostringstream msg;
    msg << "time step dt = " << dt << " s needs " << sweeps << " sweeps (" << what
        << "), more than the limit of " << s.max_sweeps
        << " per step: take shorter steps or an implicit scheme";
    res.message = msg.str();
    return false;
}
template bool check_sweeps<double>(const Stepper<double>&, double, double, const std::string&, AdvanceResult&);
template bool check_sweeps<float>(const Stepper<float>&, double, double, const std::string&, AdvanceResult&);

template <class Real> double diffusion_rate(const Stepper<Real>& s) {
    return ibd::diffusion_rate(s.op, s.inv_mass_scale);
}

}  // namespace schemes

namespace {

using namespace schemes;

constexpr long kNanCheckInterval = 64;  // sub-steps between non-finite scans

// Forward Euler (the report's scheme) at the largest step that is both inside the Gershgorin
// stability bound and a convex update: dt_sub = min(dt_stable, dt_positive).
// The counts of an euler advance that took `step` of `n` sub-steps of h (all of them when ok).
// (The final scan is the guard's.)
AdvanceResult finish_euler(long n, long step, double h, AdvanceResult& res) {
    res.substeps = res.ok ? n : step + 1;
    res.sweeps = res.substeps;
    res.dt_sub = h;
    return res;
}

template <class Real> AdvanceResult advance_euler(Stepper<Real>& s, double dt) {
    AdvanceResult res;
    if (!check_step(dt, res)) return res;
    const double limit = std::min({s.dt_stable, s.dt_positive, s.dt_source});
    const double need = std::max(1.0, std::ceil(dt / limit * (1.0 - 1e-12)));
    std::ostringstream what;
    what << "euler sub-steps of at most " << limit << " s";
    if (!check_sweeps(s, dt, need, what.str(), res)) return res;
    const long n = static_cast<long>(need);
    const double h = dt / n;
    const Real scale = static_cast<Real>(s.inv_mass_scale * h);
    long step = 0;
    if (s.sweep && !s.parallel && !s.generates()) {  // fused in-place sweep, same numbers (sweep.hpp)
        EulerSweep<Real> sweep(*s.sweep, s.op, s.sweep->inv_volume(), scale, *s.sources);
        const double source_rate = s.source_rate();
        for (; step < n; ++step) {
            s.ledger->boundary_J += h * sweep.substep(s.t);
            s.ledger->source_J += h * source_rate;
            if ((step + 1) % kNanCheckInterval == 0 && !check_finite(s, step, res)) break;
        }
        return finish_euler(n, step, h, res);
    }
    Real* r = s.scratch(0);
    for (; step < n; ++step) {
        s.residual(s.t, r);
        s.ledger->boundary_J += h * boundary_heat_rate(s.op, s.t);
        s.ledger->source_J += h * s.source_rate();
        s.ledger->generated_J += h * s.generated_rate(s.t);  // at the field the residual saw
        for (std::size_t c = 0; c < s.cells; ++c) s.t[c] += scale * r[c] * s.inv_vol[c];
        if ((step + 1) % kNanCheckInterval == 0 && !check_finite(s, step, res)) break;
    }
    return finish_euler(n, step, h, res);
}

template <class Real> AdvanceResult advance_cn(Stepper<Real>& s, double dt) {
    return advance_theta(s, dt, 0.5);
}
template <class Real> AdvanceResult advance_be(Stepper<Real>& s, double dt) {
    return advance_theta(s, dt, 1.0);
}

// ---------------------------------------------------------------- the guard

// Relative round-off allowance of the envelope: the field's precision, with room for the
// rounding that many sub-steps accumulate.
template <class Real> constexpr double kEnvelopeSlack = sizeof(Real) == sizeof(double) ? 1e-9 : 1e-4;
// |stored - initial - heat in| / scale above which the ledger counts as broken (double, float).
template <class Real> constexpr double kLedgerTolerance = sizeof(Real) == sizeof(double) ? 1e-6 : 1e-2;

// Cell next to boundary face f (layout of kernels/ibd_kernel.h: ((d*2 + side)*n + pe)*n + pf).
std::size_t face_cell(int n, int f) {
    const int pf = f % n, pe = (f / n) % n, side = (f / (n * n)) % 2, d = f / (2 * n * n);
    int p[3];
    p[d] = side ? n - 1 : 0;
    p[(d + 1) % 3] = pe;
    p[(d + 2) % 3] = pf;
    return static_cast<std::size_t>(cell_index(n, p[0], p[1], p[2]));
}

// Range of one step's data (field, Dirichlet values, Robin fluid temperatures), widened by how
// far heat input could move a cell in dt (the maximum principle with sources: the largest
// rate S_c / C_c over the cells, Neumann fluxes counted three times for a corner cell's three
// faces), then by the scheme's excursion; stored in the Stepper for check_finite.
// false when the field has a non-finite value (nothing set).
template <class Real> bool set_envelope(Stepper<Real>& s, double dt, double excursion) {
    double lo = s.t[0], hi = s.t[0];
    bool finite = true;
    for (std::size_t c = 0; c < s.cells; ++c) {
        const double v = s.t[c];
        finite &= std::isfinite(v);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    if (!finite) return false;
    const int n = s.op.n;
    auto capacity = [&](std::size_t c) { return 1.0 / (double(s.inv_vol[c]) * s.inv_mass_scale); };
    double face_up = 0, face_down = 0;
    for (int f = 0; f < 6 * n * n; ++f) {
        const Real* q = s.op.patch + IBD_PATCH_STRIDE * s.op.bpatch[f];
        const int type = static_cast<int>(q[0]);
        if (type == IBD_BC_DIRICHLET || (type == IBD_BC_ROBIN && q[2] > 0)) {
            const double t = type == IBD_BC_DIRICHLET ? q[1] : q[3];
            lo = std::min(lo, t);
            hi = std::max(hi, t);
        } else if (type == IBD_BC_NEUMANN && q[1] != 0) {
            const double rate = double(q[1]) * s.op.area_scale * s.op.barea[f] / capacity(face_cell(n, f));
            face_up = std::max(face_up, rate);
            face_down = std::max(face_down, -rate);
        }
    }
    std::vector<PointSource> src = *s.sources;
    std::sort(src.begin(), src.end(), [](const PointSource& a, const PointSource& b) { return a.cell < b.cell; });
    double source_up = 0, source_down = 0;
    for (std::size_t i = 0; i < src.size();) {
        double watts = 0;
        std::size_t j = i;
        for (; j < src.size() && src[j].cell == src[i].cell; ++j) watts += src[j].watts;
        const double rate = watts / capacity(src[i].cell);
        source_up = std::max(source_up, rate);
        source_down = std::max(source_down, -rate);
        i = j;
    }
    // Generated heat: the constant part and the Arrhenius rate's supremum rho Q A (T -> inf).
    const GenerationCoefficients& g = s.generation;
    const double per_watt_m3 = s.inv_mass_scale * s.volume_scale;  // 1 / (rho c_p)
    source_up += std::max(0.0, g.q0 + g.rho_qa) * per_watt_m3;
    source_down += std::max(0.0, -g.q0) * per_watt_m3;
    lo -= dt * (3 * face_down + source_down);
    hi += dt * (3 * face_up + source_up);
    const double range = hi - lo;
    const double slack = kEnvelopeSlack<Real> * std::max({std::fabs(lo), std::fabs(hi), range});
    s.allowed_lo = lo - excursion * range - slack;
    s.allowed_hi = hi + excursion * range + slack;
    return true;
}

// The final scan: every value inside the envelope (check_finite's message otherwise) and the
// ledger closed, in one pass.
template <class Real> bool check_result(const Stepper<Real>& s, long substep, AdvanceResult& res) {
    double stored = 0;
    bool inside = true;
    for (std::size_t c = 0; c < s.cells; ++c) {
        const double v = s.t[c];
        inside &= std::isfinite(v) && v >= s.allowed_lo && v <= s.allowed_hi;
        stored += v / double(s.inv_vol[c]);
    }
    if (!inside) return check_finite(s, substep, res);
    stored /= s.inv_mass_scale;
    const Ledger& l = *s.ledger;
    const double in = l.heat_in();
    const double scale = std::max({std::fabs(l.initial_J), std::fabs(stored), std::fabs(in), 1e-300});
    const double drift = (stored - l.initial_J - in) / scale;
    if (std::fabs(drift) <= kLedgerTolerance<Real>) return true;
    res.ok = false;
    std::ostringstream msg;
    msg << "energy off its ledger after " << s.scheme << ": stored " << stored << " J, initial "
        << l.initial_J << " J + heat in " << in << " J (relative imbalance " << drift << ")";
    res.message = msg.str();
    return false;
}

// A scheme of the table without its guard.
struct RawScheme {
    const char* name;
    const char* summary;
    AdvanceFn<double> run_double;
    AdvanceFn<float> run_float;
    double excursion;
    bool rings = false;  // SchemeEntry::rings
};

// Every scheme goes through here: the step is checked (dt, sweep count inside the scheme), the
// input field must be finite, the field must stay inside the envelope of the step's data
// widened by the scheme's documented excursion (checked at the scheme's sub-step scans and at
// the end), and the ledger must still close. A scheme that fails any of these ends with
// ok = false and a message naming the scheme, the cell and the sub-step.
template <class Real> AdvanceResult guarded(const RawScheme& e, Stepper<Real>& s, double dt) {
    AdvanceResult res;
    if (!check_step(dt, res)) return res;
    s.scheme = e.name;
    if (!set_envelope(s, dt, e.excursion)) {
        check_finite(s, 0, res);
        res.message += " before the step (the initial, restart or boundary data is not finite)";
        return res;
    }
    if constexpr (sizeof(Real) == sizeof(double)) res = e.run_double(s, dt);
    else res = e.run_float(s, dt);
    if (res.ok) check_result(s, res.substeps, res);
    s.allowed_lo = -std::numeric_limits<double>::infinity();
    s.allowed_hi = std::numeric_limits<double>::infinity();
    return res;
}

// The documented excursions (docs/integrators.md, "Boundedness"): the worst measured on the
// extreme cases (grids 8-48, 10:1:1 and 1:1:0.1, m = 2-50, dt up to 1e3 dt_FE and 0.1 of the
// diffusion time) with a margin; the fraction of the data range a scheme may leave it by.
// In the order of enum Scheme (integrator.hpp): kRaw[int(s)] is scheme s.
const RawScheme kRaw[] = {
    {"euler", "forward Euler at the computed stable step (the report's scheme)",
     &advance_euler<double>, &advance_euler<float>, 0.05},
    {"euler-fct", "forward Euler with flux-corrected cross terms: discrete maximum principle (fct.cpp)",
     &advance_euler_fct<double>, &advance_euler_fct<float>, 1e-6},
    {"rkl2", "RKL2 super-time-stepping (Meyer et al. 2014), s <= 32 stages per super-step",
     &advance_rkl2<double>, &advance_rkl2<float>, 0.6},
    {"implicit", "Crank-Nicolson, BiCGSTAB + ILUT on the assembled matrix, one step of dt",
     &advance_cn<double>, &advance_cn<float>, 1.5, true},
    {"implicit-be", "backward Euler, BiCGSTAB + ILUT on the assembled matrix, one step of dt",
     &advance_be<double>, &advance_be<float>, 0.05},
    {"trbdf2", "TR-BDF2 (L-stable, second order): CN stage + BDF2 stage, BiCGSTAB + ILUT",
     &advance_trbdf2<double>, &advance_trbdf2<float>, 0.5},
};

template <class Real, int Index> AdvanceResult run_guarded(Stepper<Real>& s, double dt) {
    return guarded(kRaw[Index], s, dt);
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
//   2. z^2 / 12 <= tol: a second-order scheme: rkl2 when one super-step of at most
//      kRkl2StableStages stages covers dt (inside RKL2's stability region on the complex spectra
//      measured, schemes.hpp), else trbdf2. Crank-Nicolson is never picked: it does not damp
//      the stiff corner modes (R(-inf) = -1), see docs/integrators.md;
//   3. otherwise no scheme meets tol at this dt: implicit-be (L-stable, damps every mode,
//      bounded), and the accuracy is limited by dt.
// The rule depends only on dt and the particle, never on earlier calls.
constexpr double kAutoTolerance = 1e-3;

constexpr double kEulerPerRkl2Stage = 2;

}  // namespace

Scheme schemes::auto_choice(double dt, double dt_explicit, double dt_stable, double rate) {
    if (dt <= dt_explicit) return Scheme::Euler;
    if (std::ceil(dt / dt_explicit) <= kEulerPerRkl2Stage * rkl2_stages(dt / dt_stable)) return Scheme::Euler;
    const double z = M_PI * M_PI * rate * dt;
    if (z * z / 12.0 > kAutoTolerance) return Scheme::ImplicitBe;
    return rkl2_stages(dt / dt_stable) <= kRkl2StableStages ? Scheme::Rkl2 : Scheme::Trbdf2;
}

namespace {

template <class Real> AdvanceResult advance_auto(Stepper<Real>& s, double dt) {
    AdvanceResult res;
    if (!check_step(dt, res)) return res;
    const RawScheme& choice = kRaw[static_cast<int>(auto_choice(dt, std::min(s.dt_stable, s.dt_positive),
                                                                s.dt_stable, diffusion_rate(s)))];
    const std::string name = choice.name;
    res = guarded(choice, s, dt);
    res.message = res.message.empty() ? "auto: " + name : "auto: " + name + ": " + res.message;
    return res;
}

// Row I of the table: kRaw[I], which is in the order of the Scheme enum.
template <int I> SchemeEntry raw_entry() {
    return {static_cast<Scheme>(I), kRaw[I].name, kRaw[I].summary, &run_guarded<double, I>,
            &run_guarded<float, I>, kRaw[I].excursion, kRaw[I].rings};
}

const std::vector<SchemeEntry> kSchemes = {
    raw_entry<0>(), raw_entry<1>(), raw_entry<2>(), raw_entry<3>(), raw_entry<4>(), raw_entry<5>(),
    // auto's excursion is that of the scheme it picks; listed here: the largest of its choices.
    {Scheme::Auto, "auto", "cheapest of euler / rkl2 / trbdf2 / implicit-be meeting 1e-3 at this dt",
     &advance_auto<double>, &advance_auto<float>, kRaw[2].excursion},
};

}  // namespace

const std::vector<SchemeEntry>& scheme_table() { return kSchemes; }

const SchemeEntry* find_scheme(const std::string& name) { return find_entry(kSchemes, name); }

const SchemeEntry& scheme_entry(Scheme scheme) { return kSchemes.at(static_cast<std::size_t>(scheme)); }

const char* scheme_name(Scheme scheme) { return scheme_entry(scheme).name; }

bool parse_scheme(const std::string& name, Scheme& out) {
    const SchemeEntry* e = find_scheme(name);
    if (e) out = e->id;
    return e != nullptr;
}

std::string scheme_names() { return entry_names(kSchemes); }

}  // namespace ibd
