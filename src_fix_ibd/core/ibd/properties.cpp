#include "ibd/properties.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "ibd/generation.hpp"
#include "ibd/kernel.hpp"
#include "ibd/operator.hpp"
#include "ibd/rkl2_stages.hpp"
#include "ibd/schemes.hpp"

namespace ibd {

// ------------------------------------------------------------------ the table

std::string PropertyTable::build(const std::string& name, const std::vector<double>& t,
                                 const std::vector<double>& v, PropertyTable& out) {
    std::ostringstream msg;
    msg << name << " table: ";
    if (t.empty() || t.size() != v.size()) {
        msg << "needs at least one temperature:value pair (got " << t.size() << " temperatures, "
            << v.size() << " values)";
        return msg.str();
    }
    for (std::size_t i = 0; i < t.size(); ++i) {
        msg << "entry " << i + 1 << ": ";
        if (!std::isfinite(t[i]) || !(t[i] >= 0)) {
            msg << "temperature " << t[i] << " is not a finite absolute temperature (K, >= 0)";
            return msg.str();
        }
        if (i > 0 && !(t[i] > t[i - 1])) {
            msg << "temperature " << t[i] << " K does not increase (entry " << i << " is " << t[i - 1] << " K)";
            return msg.str();
        }
        if (!std::isfinite(v[i]) || !(v[i] > 0)) {
            msg << name << " = " << v[i] << " at " << t[i] << " K must be finite and > 0";
            return msg.str();
        }
        msg.str("");
        msg << name << " table: ";
    }
    out.t_ = t;
    out.v_ = v;
    out.h_.assign(t.size(), 0.0);
    out.h_[0] = v[0] * t[0];  // constant below the first temperature, from 0 K
    for (std::size_t i = 1; i < t.size(); ++i) out.h_[i] = out.h_[i - 1] + out.piece_integral(i, t[i - 1], t[i]);
    return "";
}

double PropertyTable::largest() const { return *std::max_element(v_.begin(), v_.end()); }
double PropertyTable::smallest() const { return *std::min_element(v_.begin(), v_.end()); }

std::size_t PropertyTable::piece(double T) const {
    return static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), T) - t_.begin());
}

// integral_a^b on piece p (a, b inside it): the length times the value at the midpoint, exact
// for a linear (or constant) piece.
double PropertyTable::piece_integral(std::size_t p, double a, double b) const {
    if (p == 0) return v_.front() * (b - a);
    if (p >= t_.size()) return v_.back() * (b - a);
    const double mid = 0.5 * (a + b);
    const double w = (mid - t_[p - 1]) / (t_[p] - t_[p - 1]);
    return (v_[p - 1] + w * (v_[p] - v_[p - 1])) * (b - a);
}

double PropertyTable::value(double T) const {
    const std::size_t p = piece(T);
    if (p == 0) return v_.front();
    if (p >= t_.size()) return v_.back();
    const double w = (T - t_[p - 1]) / (t_[p] - t_[p - 1]);
    return v_[p - 1] + w * (v_[p] - v_[p - 1]);
}

double PropertyTable::mean(double a, double b) const {
    if (a > b) std::swap(a, b);
    std::size_t p = piece(a);
    const std::size_t last = piece(b);
    if (p == last || !(b > a)) return value(0.5 * (a + b));  // one linear piece: exact
    // Piece by piece, every term positive: no cancellation however close a and b are.
    double sum = 0, from = a;
    for (; p < last; ++p) {
        sum += piece_integral(p, from, t_[p]);
        from = t_[p];
    }
    sum += piece_integral(last, from, b);
    return sum / (b - a);
}

double PropertyTable::integral(double T) const {
    const std::size_t p = piece(T);
    if (p == 0) return v_.front() * T;
    return h_[p - 1] + piece_integral(p, t_[p - 1], T);
}

double PropertyTable::inverse_integral(double h) const {
    const std::size_t p = static_cast<std::size_t>(std::upper_bound(h_.begin(), h_.end(), h) - h_.begin());
    if (p == 0) return h / v_.front();
    const double t0 = t_[p - 1], dh = h - h_[p - 1];
    if (p >= t_.size()) return t0 + dh / v_.back();
    // v0 x + (s / 2) x^2 = dh, s the slope: the root without cancellation (v0 > 0, dh >= 0).
    const double v0 = v_[p - 1], s = (v_[p] - v_[p - 1]) / (t_[p] - t0);
    return t0 + 2.0 * dh / (v0 + std::sqrt(std::max(0.0, v0 * v0 + 2.0 * s * dh)));
}

double PropertyTable::advance_integral(double T, double dh) const {
    std::size_t p = piece(T);
    for (std::size_t guard = 0; guard <= t_.size() + 1; ++guard) {
        const bool up = dh >= 0;
        const bool outer = up ? p >= t_.size() : p == 0;  // constant to infinity (or 0 K) that way
        const double end = outer ? 0.0 : (up ? t_[p] : t_[p - 1]);
        const double to_end = outer ? 0.0 : piece_integral(p, T, end);
        if (outer || (up ? dh <= to_end : dh >= to_end)) {
            const double v = value(T);
            const bool inner = p > 0 && p < t_.size();
            const double s = inner ? (v_[p] - v_[p - 1]) / (t_[p] - t_[p - 1]) : 0.0;
            // v x + (s / 2) x^2 = dh: the root without cancellation (v > 0 along the piece).
            return T + 2.0 * dh / (v + std::sqrt(std::max(0.0, v * v + 2.0 * s * dh)));
        }
        dh -= to_end;
        T = end;
        p = up ? p + 1 : p - 1;
    }
    return T;  // not reached: every piece is visited at most once
}

std::string parse_table(const std::string& name, const std::string& text, PropertyTable& out) {
    std::vector<double> t, v;
    std::stringstream in(text);
    std::string pair;
    while (std::getline(in, pair, ',')) {
        const std::size_t colon = pair.find(':');
        const std::string a = pair.substr(0, colon), b = colon == std::string::npos ? "" : pair.substr(colon + 1);
        char* end_a = nullptr;
        char* end_b = nullptr;
        const double ta = std::strtod(a.c_str(), &end_a);
        const double vb = std::strtod(b.c_str(), &end_b);
        if (colon == std::string::npos || a.empty() || b.empty() || *end_a != '\0' || *end_b != '\0')
            return "'" + pair + "' is not T:" + name + " (two numbers, e.g. 300:1.5)";
        t.push_back(ta);
        v.push_back(vb);
    }
    return PropertyTable::build(name, t, v, out);
}

std::string property_scheme_error(Scheme scheme) {
    if (scheme == Scheme::Euler || scheme == Scheme::Rkl2 || scheme == Scheme::Auto) return "";
    return "scheme '" + std::string(scheme_name(scheme)) + "' does not run with temperature-dependent properties (k or c_p " +
           "tables); the schemes that do are " + kPropertySchemes;
}

template <class Real>
double property_energy(const Metric& metric, const Real* t, double mass_scale, double rho_l3,
                       const PropertyTables& tables) {
    if (tables.cp.empty()) return field_energy(metric, t, mass_scale);
    const std::vector<double>& vol = metric.volume();
    double sum = 0;
    for (std::size_t c = 0; c < metric.cells(); ++c) sum += vol[c] * tables.cp.integral(t[c]);
    return sum * rho_l3;
}

StepLimits property_step_limits(const Metric& metric, const Boundary& boundary,
                                const Material& material, const PropertyTables& tables, double scale) {
    const double k_max = tables.k.empty() ? material.k : tables.k.largest();
    const double cp_min = tables.cp.empty() ? material.cp : tables.cp.smallest();
    return step_limits(metric, boundary, k_max, k_max / (material.rho * cp_min), scale);
}

// ------------------------------------------------------------------ the residual

namespace {
// Conductivity of a face between temperatures a and b (method.md 2.9): the mean of k(T) over
// [a, b], which is k at the mean temperature on one linear piece of the table.
inline double face_conductivity(const PropertyTables& tables, double k_const, double a, double b) {
    return tables.k.empty() ? k_const : tables.k.mean(a, b);
}

// Each cell's k(T) and table piece, looked up once per residual: a face whose two cells lie on
// one piece takes the mean of their k (= the mean over [T_L, T_R] there), the others
// PropertyTable::mean.
struct CellConductivity {
    std::vector<double> k;
    std::vector<std::size_t> piece;
};
template <class Real>
const CellConductivity& cell_conductivity(const PropertyTable& table, const Real* t, std::size_t cells) {
    thread_local CellConductivity out;
    out.k.resize(cells);
    out.piece.resize(cells);
    for (std::size_t c = 0; c < cells; ++c) {
        out.piece[c] = table.piece(t[c]);
        out.k[c] = table.value(t[c]);
    }
    return out;
}
}  // namespace

template <class Real>
double property_residual(const Stepper<Real>& s, const PropertyTables& tables, double k_const,
                         const Real* t, Real* g, Real* r) {
    const OperatorView<Real>& op = s.op;
    const int n = op.n;
    const std::size_t cells = s.cells;
    const int block = (n + 1) * n * n;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) Kernel<Real>::cell_gradients_inline(n, i, j, k, t, op.bpatch, op.patch, g);
    std::fill(r, r + cells, Real(0));
    const CellConductivity* kc = tables.k.empty() ? nullptr : &cell_conductivity(tables.k, t, cells);
    auto k_between = [&](int cl, int ch) {
        if (!kc) return k_const;
        if (kc->piece[cl] == kc->piece[ch]) return 0.5 * (kc->k[cl] + kc->k[ch]);
        return tables.k.mean(t[cl], t[ch]);
    };
    // Interior faces: one flux per face, into the low cell and out of the high one (the same
    // bits both ways: heat is conserved exactly).
    for (int d = 0; d < 3; ++d) {
        const int e = (d + 1) % 3, f = (d + 2) % 3;
        const Real* kd = op.kface + static_cast<std::size_t>(d) * 3 * block;
        const Real* ge = g + e * cells;
        const Real* gf = g + f * cells;
        const int sd = kernel_double::ibd_stride(n, d);
        int p[3];
        for (p[d] = 0; p[d] < n - 1; ++p[d])
            for (p[e] = 0; p[e] < n; ++p[e])
                for (p[f] = 0; p[f] < n; ++p[f]) {
                    const int cl = cell_index(n, p[0], p[1], p[2]), ch = cl + sd;
                    const int face = kernel_double::ibd_face(n, p[d] + 1, p[e], p[f]);
                    const Real kf = static_cast<Real>(k_between(cl, ch));
                    const Real w = Kernel<Real>::face_flux_conducting(kf, op.flux_scale, kd, block, face,
                                                                      cl, ch, t, ge, gf);
                    r[cl] += w;
                    r[ch] -= w;
                }
    }
    const double boundary = property_boundary_heat(op, tables, k_const, t, r);
    for (const PointSource& p : *s.sources) r[p.cell] += static_cast<Real>(p.watts);
    if (s.generates()) add_generation(s.generation, t, s.inv_vol, cells, s.volume_scale, r);
    return boundary;
}

template <class Real>
double property_boundary_heat(const OperatorView<Real>& op, const PropertyTables& tables, double k_const,
                              const Real* t, Real* r) {
    const int n = op.n;
    const int block = (n + 1) * n * n;
    // Boundary faces: k over [T_P, T_b] on a Dirichlet face (both temperatures known), k(T_P) on
    // the others (a Neumann flux does not depend on k).
    double boundary = 0;
    for (int d = 0; d < 3; ++d)
        for (int side = 0; side < 2; ++side) {
            const int e = (d + 1) % 3, f = (d + 2) % 3;
            int p[3];
            p[d] = side ? n - 1 : 0;
            for (p[e] = 0; p[e] < n; ++p[e])
                for (p[f] = 0; p[f] < n; ++p[f]) {
                    const int bf = bface_index(n, d, side, p[e], p[f]);
                    const int cell = cell_index(n, p[0], p[1], p[2]);
                    const Real* q = op.patch + IBD_PATCH_STRIDE * op.bpatch[bf];
                    const int type = static_cast<int>(q[0]);
                    const double tp = t[cell];
                    const Real kb = static_cast<Real>(
                        face_conductivity(tables, k_const, tp, type == IBD_BC_DIRICHLET ? double(q[1]) : tp));
                    const Real kdd = op.kface[(d * 3) * block + kernel_double::ibd_face(n, side * n, p[e], p[f])];
                    const Real w = Kernel<Real>::boundary_flux_conducting(
                        kb, type, q[1], q[2], q[3], kdd, op.barea[bf], t[cell], op.flux_scale, op.area_scale);
                    if (r) r[cell] += w;
                    boundary += w;
                }
        }
    return boundary;
}

template <class Real>
double property_boundary_heat_rate(const OperatorView<Real>& op, const Metric& metric, const Boundary& boundary,
                                   double scale, double k_const, const PropertyTables& tables, const Real* t) {
    const OperatorView<Real> unit = make_view<Real>(metric, *boundary.map, op.patch, 1.0, scale);
    return property_boundary_heat<Real>(unit, tables, k_const, t, nullptr);
}

// ------------------------------------------------------------------ the schemes

namespace {

constexpr long kNanCheckInterval = 64;  // sub-steps between non-finite scans (as integrators.cpp)

// The stored-heat variable y of a cell: T without a c_p table, H(T) with one; `capacity` turns
// watts into dy/dt per unit volume: rho c_p, or rho.
template <class Real> struct PropertyAdvance {
    Stepper<Real>& s;
    const PropertyTables& tables;
    double k_const = 1, rho = 1, cp_const = 1, rho_l3 = 1;
    bool enthalpy() const { return !tables.cp.empty(); }
    // h / (rho c L^3), c = c_p for y = T and 1 for y = H.
    Real step_per_capacity(double h) const { return static_cast<Real>(h / (rho_l3 * (enthalpy() ? 1.0 : cp_const))); }
    double cp_min() const { return enthalpy() ? tables.cp.smallest() : cp_const; }
    // The source's step limit at field t (generation.hpp), with the smallest rho c_p.
    double source_limit(const Real* t) const {
        return source_step_limit(max_generation_slope(s.generation, t, s.cells), rho * cp_min());
    }
    double residual(const Real* t, Real* r) const {
        return property_residual(s, tables, k_const, t, s.gradient_scratch(), r);
    }
    // The temperature of a cell at t0 whose stored-heat variable changed by dy (T + dy, or the T'
    // with H(T') - H(t0) = dy, without forming H(t0): no drift from repeated round trips).
    double moved(double t0, double dy) const { return enthalpy() ? tables.cp.advance_integral(t0, dy) : t0 + dy; }
    // y += h r / (rho c V).
    void update(Real* t, const Real* r, double h) const {
        const Real step = step_per_capacity(h);
        if (!enthalpy()) {
            for (std::size_t c = 0; c < s.cells; ++c) t[c] += Kernel<Real>::stored_heat_increment(r[c], s.inv_vol[c], step);
            return;
        }
        for (std::size_t c = 0; c < s.cells; ++c)
            t[c] = static_cast<Real>(moved(t[c], Kernel<double>::stored_heat_increment(double(r[c]), double(s.inv_vol[c]),
                                                                                       double(step))));
    }
};

template <class Real> AdvanceResult runaway(const Stepper<Real>& s, AdvanceResult res, double limit) {
    std::size_t hot = 0;
    for (std::size_t c = 1; c < s.cells; ++c)
        if (s.t[c] > s.t[hot]) hot = c;
    res.ok = false;
    res.bad_cell = static_cast<long>(hot);
    res.bad_substep = res.substeps;
    std::ostringstream msg;
    msg << "thermal runaway: the heat source's step limit fell to " << limit << " s with "
        << double(s.t[hot]) << " K in cell " << hot << " after " << res.substeps
        << " sub-steps (the limit is " << s.max_sweeps << " per step)";
    res.message = msg.str();
    return res;
}

// Forward Euler in sub-steps below min(dt_stable, dt_positive) at the largest k over the
// smallest rho c_p, and below the source's limit at the field each sub-step starts from.
template <class Real> AdvanceResult euler(PropertyAdvance<Real>& a, double dt) {
    Stepper<Real>& s = a.s;
    AdvanceResult res;
    const double base = std::min(s.dt_stable, s.dt_positive);
    const bool varies = s.generation.varies();
    const double first = std::min(base, varies ? a.source_limit(s.t) : base);
    std::ostringstream what;
    what << "euler sub-steps of at most " << first << " s";
    if (!schemes::check_sweeps(s, dt, std::ceil(dt / first * (1.0 - 1e-12)), what.str(), res)) return res;
    Real* r = s.scratch(0);
    double done = 0, limit = first;
    long step = 0;
    while (done < dt) {
        if (varies && step > 0) limit = std::min(base, a.source_limit(s.t));
        if (step >= s.max_sweeps) return runaway(s, res, limit);
        const double left = dt - done;
        const double pieces = std::max(1.0, std::ceil(left / limit * (1.0 - 1e-12)));
        const double h = left / pieces;
        const double boundary = a.residual(s.t, r);
        s.ledger->boundary_J += h * boundary;
        s.ledger->source_J += h * s.source_rate();
        s.ledger->generated_J += h * s.generated_rate(s.t);  // at the field the residual saw
        a.update(s.t, r, h);
        done = pieces == 1.0 ? dt : done + h;
        res.substeps = ++step;
        res.dt_sub = h;
        if (step % kNanCheckInterval == 0 && !schemes::check_finite(s, step - 1, res)) break;
    }
    res.sweeps = res.substeps;
    if (res.ok) schemes::check_finite(s, res.substeps - 1, res);
    return res;
}

// RKL2 (method.md 5.3, the recurrence of rkl2_stages.hpp) on the stored-heat variable y: stages
// kept as increments D_j from the start, each stage's rate from the temperatures that the start's
// plus D_j give.
template <class Real> struct PropertyRkl2 {
    PropertyAdvance<Real>& a;
    Real *y0, *m0, *rate, *field, *buf[3];

    // rate = dy/dt at temperatures `t`; returns the boundary heat rate (generated in `gen`).
    double stage_rate(const Real* t, double& gen) const {
        const double b = a.residual(t, rate);
        const Real per = a.step_per_capacity(1.0);
        for (std::size_t c = 0; c < a.s.cells; ++c) rate[c] = per * rate[c] * a.s.inv_vol[c];
        gen = a.s.generated_rate(t);
        return b;
    }
    // Temperatures of the stage whose increments from the start (y0: its temperatures) are d.
    void temperatures(const Real* d, Real* t) const {
        for (std::size_t c = 0; c < a.s.cells; ++c) t[c] = static_cast<Real>(a.moved(y0[c], d[c]));
    }

    schemes::StageHeat run(int stages, double tau, const std::vector<double>& k) {
        Stepper<Real>& s = a.s;
        std::memcpy(y0, s.t, s.cells * sizeof(Real));
        double g_y0 = 0;
        const double b_y0 = stage_rate(s.t, g_y0);
        std::memcpy(m0, rate, s.cells * sizeof(Real));
        schemes::StageHeat heat;
        const Real* d = schemes::rkl2_increments(s.cells, stages, tau, k, m0, rate, buf, s.source_rate(), b_y0, g_y0,
                                                 [this](const Real* inc, double& g) {
                                                     temperatures(inc, field);
                                                     return stage_rate(field, g);
                                                 },
                                                 heat);
        temperatures(d, s.t);
        return heat;
    }
};

template <class Real> AdvanceResult rkl2(PropertyAdvance<Real>& a, double dt) {
    Stepper<Real>& s = a.s;
    AdvanceResult res;
    const bool varies = s.generation.varies();
    schemes::Rkl2Plan plan = schemes::rkl2_plan(dt, s.dt_stable, varies ? a.source_limit(s.t) : s.dt_source);
    if (!schemes::check_sweeps(s, dt, double(plan.super_steps) * plan.stages,
                               "rkl2 super-steps of at most 32 stages", res))
        return res;
    PropertyRkl2<Real> step{a, s.scratch(1), s.scratch(2), s.scratch(3), s.scratch(4),
                            {s.scratch(5), s.scratch(6), s.scratch(7)}};
    double done = 0;
    while (done < dt) {
        if (varies && res.substeps > 0) plan = schemes::rkl2_plan(dt - done, s.dt_stable, a.source_limit(s.t));
        if (res.sweeps > s.max_sweeps) return runaway(s, res, plan.tau);
        const schemes::StageHeat heat = step.run(plan.stages, plan.tau, schemes::rkl2_coefficients(plan.stages));
        s.ledger->boundary_J += heat.boundary;
        s.ledger->source_J += heat.source;
        s.ledger->generated_J += heat.generated;
        res.substeps += 1;
        res.sweeps += plan.stages;
        res.dt_sub = plan.tau;
        done = (!varies && res.substeps == plan.super_steps) || plan.super_steps == 1 ? dt : done + plan.tau;
        if (!schemes::check_finite(s, res.substeps - 1, res)) break;
    }
    return res;
}

}  // namespace

template <class Real>
AdvanceResult advance_with_properties(Stepper<Real>& s, const PropertyTables& tables,
                                      const Material& material, const Metric& metric,
                                      const Boundary& boundary, double scale, double dt,
                                      Scheme scheme) {
    if (const std::string bad = property_scheme_error(scheme); !bad.empty()) throw std::invalid_argument(bad);
    AdvanceResult res;
    if (!schemes::check_step(dt, res)) return res;
    if (first_non_finite(s.t, s.cells) >= 0) {
        schemes::check_finite(s, 0, res);
        res.message += " before the step (the initial, restart or boundary data is not finite)";
        return res;
    }
    s.op = make_view<Real>(metric, *boundary.map, s.op.patch, 1.0, scale);  // k per face
    const StepLimits lim = property_step_limits(metric, boundary, material, tables, scale);
    s.dt_stable = lim.stable;
    s.dt_positive = lim.positive;
    PropertyAdvance<Real> a{s, tables, material.k, material.rho, material.cp, material.rho * scale * scale * scale};
    s.dt_source = a.source_limit(s.t);
    Scheme run = scheme;
    if (scheme == Scheme::Auto) {  // integrators.cpp's first rule, else rkl2 (the only other choice)
        const double dt_explicit = std::min({lim.stable, lim.positive, s.dt_source});
        run = std::ceil(dt / dt_explicit) <= 2.0 * schemes::rkl2_stages(dt / lim.stable) ? Scheme::Euler : Scheme::Rkl2;
    }
    res = run == Scheme::Euler ? euler(a, dt) : rkl2(a, dt);
    const std::string name = scheme_name(run);
    if (scheme == Scheme::Auto) res.message = res.message.empty() ? "auto: " + name : "auto: " + name + ": " + res.message;
    return res;
}

#define IBD_INSTANTIATE(Real)                                                                     \
    template double property_energy<Real>(const Metric&, const Real*, double, double,             \
                                          const PropertyTables&);                                 \
    template double property_residual<Real>(const Stepper<Real>&, const PropertyTables&, double,  \
                                            const Real*, Real*, Real*);                           \
    template double property_boundary_heat<Real>(const OperatorView<Real>&, const PropertyTables&, \
                                                 double, const Real*, Real*);                     \
    template double property_boundary_heat_rate<Real>(const OperatorView<Real>&, const Metric&,   \
                                                      const Boundary&, double, double,            \
                                                      const PropertyTables&, const Real*);        \
    template AdvanceResult advance_with_properties<Real>(Stepper<Real>&, const PropertyTables&,   \
                                                         const Material&, const Metric&,          \
                                                         const Boundary&, double, double,         \
                                                         Scheme);
IBD_INSTANTIATE(double)
IBD_INSTANTIATE(float)
#undef IBD_INSTANTIATE

}  // namespace ibd
