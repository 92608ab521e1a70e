// theta schemes on the assembled operator (Crank-Nicolson theta = 1/2, backward Euler theta = 1).
//
// With the residual r(T) = A T + b + S (operator.hpp; b and the sources S are constant over a
// step) the theta scheme for the increment d = T^{n+1} - T^n is
//     (M/dt - theta A) d = r(T^n),          M = rho c_p L^3 vol (cell heat capacities),
// solved as (M/tau - A) d = r(T^n) / theta with tau = theta dt,
// so the right-hand side is one sweep of the shared kernel and only A is assembled. A is not
// symmetric (the cross-derivative terms of Khat, docs/method.md section 2, are discretised with
// one-sided tangential gradients next to the boundary), so the system is solved with BiCGSTAB
// preconditioned by an incomplete LU factorisation (Eigen's IncompleteLUT), in double precision
// for both field precisions. The matrix and its ILUT are cached per (metric, patch map, patch
// types and Robin coefficients, material and size scales, theta dt, preconditioner level).
//
// Ledger: the exact update conserves  sum M d = dt [(1 - theta) B(T^n) + theta B(T^{n+1}) + S],
// B the boundary heat rate (interior fluxes cancel pairwise). A Krylov solution misses that by
// the sum of its linear residual; a uniform shift c of d (size of the linear residual) restores
// it exactly, with q1 = 1^T A 1 (W/K, the boundary conductance, <= 0):
//     c (sum M - dt theta q1) = dt [(1 - theta) B(T^n) + S + theta B(T^n + d)] - sum M d.
// The ledger then books trapezoidal (CN) or end-of-step (BE) boundary heat.
//
// Generated heat (docs/method.md, "Heat generated inside particles") is linearised about the
// field each step (or stage) starts from: G(T) ~ G(T^n) + D (T - T^n), D = diag(V_c dq'''/dT),
// so the system is (M/tau - A - D) d = (r(T^n) + G(T^n)) / theta and the step books
// dt (G(T^n) + theta D d) as generated heat, the heat of the update it makes (the ledger closes
// exactly). With D != 0 the matrix is the cached one with D off its diagonal, preconditioned by
// the cached ILUT; a constant source only enters the right-hand side.
//
// Robustness (docs/integrators.md, "Implicit solves"): a solve that breaks down or does not reach
// kAcceptTolerance is retried with a stronger ILUT, then the step is split into sub-steps; what
// was done is reported in AdvanceResult (linear_recoveries, message) with the residual reached.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <tuple>
#include <type_traits>

#include "ibd/kernel.hpp"
#include "ibd/schemes.hpp"

namespace ibd::schemes {

namespace {

using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;
using Vec = Eigen::VectorXd;

constexpr double kLinearTolerance = 1e-10;  // relative residual ||r|| / ||rhs|| each solve aims at
constexpr double kAcceptTolerance = 1e-7;   // above this a solve counts as failed
constexpr int kMaxIterations = 500;         // per BiCGSTAB call (1-10 are typical)
constexpr int kMaxRestarts = 8;             // breakdown restarts within one call
constexpr std::size_t kCacheEntries = 16;   // per metric; ~30 MB each at grid 32 (ILUT fill 4)
constexpr int kSplitFactor = 4;             // sub-steps per split of a failed step
constexpr int kMaxSplits = 2;               // at most kSplitFactor^kMaxSplits sub-steps

// Preconditioner levels: the default ILUT, then a stronger one when a solve fails.
struct IlutLevel {
    double droptol;
    int fill;
};
constexpr IlutLevel kLevels[] = {{1e-4, 4}, {1e-7, 12}};
constexpr int kLevelCount = 2;

// The operator in double precision, whatever the field precision (copies for float fields).
struct DoubleOperator {
    std::vector<double> kface, barea, patch;
    OperatorView<double> view;
};

int patch_count(int n, const unsigned char* bpatch) {
    int np = 0;
    for (int f = 0; f < 6 * n * n; ++f) np = std::max(np, int(bpatch[f]) + 1);
    return np;
}

template <class Real> void to_double(const OperatorView<Real>& op, DoubleOperator& d) {
    const int n = op.n;
    const std::size_t nk = 9 * static_cast<std::size_t>(n + 1) * n * n, nb = 6 * std::size_t(n) * n;
    d.view.n = n;
    d.view.bpatch = op.bpatch;
    d.view.flux_scale = op.flux_scale;
    d.view.area_scale = op.area_scale;
    d.view.metric_id = op.metric_id;
    d.view.map_id = op.map_id;
    d.patch.assign(op.patch, op.patch + IBD_PATCH_STRIDE * patch_count(n, op.bpatch));
    d.view.patch = d.patch.data();
    if constexpr (std::is_same_v<Real, double>) {
        d.view.kface = op.kface;
        d.view.barea = op.barea;
    } else {
        d.kface.assign(op.kface, op.kface + nk);
        d.barea.assign(op.barea, op.barea + nb);
        d.view.kface = d.kface.data();
        d.view.barea = d.barea.data();
    }
}

struct LinearSystem {
    SpMat lhs;                  // M/tau - A, tau = theta dt
    Eigen::IncompleteLUT<double> ilu;
    bool ilu_ok = false;        // false: zero pivot; the diagonal is used instead
    Vec inv_diag;               // Jacobi fallback
    double q1 = 0;              // 1^T A 1, W/K
    std::vector<double> mass;   // M, J/K
    int level = 0;

    // Set for a system shifted by a linearised source (shifted_system): its preconditioner is
    // the unshifted system's cached ILUT.
    std::shared_ptr<const LinearSystem> base;

    Vec precondition(const Vec& v) const {
        if (base) return base->precondition(v);
        if (ilu_ok) return ilu.solve(v);
        return inv_diag.cwiseProduct(v);
    }
};

// The operator by serial numbers (object_id.hpp), never by address; the precision of the field.
using Key = std::tuple<std::uint64_t, std::uint64_t, int, std::vector<double>, double, double,
                       double, double, int>;

template <class Real> Key make_key(const Stepper<Real>& s, const std::vector<double>& patch,
                                   double tau, int level) {
    std::vector<double> lin;  // the parts of the patch table that enter A: type and h
    for (std::size_t p = 0; p * IBD_PATCH_STRIDE < patch.size(); ++p) {
        lin.push_back(patch[p * IBD_PATCH_STRIDE]);
        lin.push_back(patch[p * IBD_PATCH_STRIDE + 2]);
    }
    return Key{s.op.metric_id, s.op.map_id, int(sizeof(Real)), lin, double(s.op.flux_scale), double(s.op.area_scale),
               s.inv_mass_scale, tau, level};
}

template <class Real>
std::shared_ptr<const LinearSystem> build_system(const Stepper<Real>& s, const DoubleOperator& d,
                                                 double tau, int level) {
    auto sys = std::make_shared<LinearSystem>();
    sys->level = level;
    const SparseOperator a = assemble(d.view);
    sys->mass.resize(s.cells);
    for (std::size_t c = 0; c < s.cells; ++c)
        sys->mass[c] = 1.0 / (double(s.inv_vol[c]) * s.inv_mass_scale);
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(a.val.size() + s.cells);
    for (int r = 0; r < a.rows; ++r) {
        trip.emplace_back(r, r, sys->mass[r] / tau);
        for (int p = a.row_ptr[r]; p < a.row_ptr[r + 1]; ++p) {
            trip.emplace_back(r, a.col[p], -a.val[p]);
            sys->q1 += a.val[p];
        }
    }
    sys->lhs.resize(a.rows, a.rows);
    sys->lhs.setFromTriplets(trip.begin(), trip.end());
    sys->inv_diag = sys->lhs.diagonal().cwiseInverse();
    sys->ilu.setDroptol(kLevels[level].droptol);
    sys->ilu.setFillfactor(kLevels[level].fill);
    sys->ilu.compute(sys->lhs);
    sys->ilu_ok = sys->ilu.info() == Eigen::Success;
    return sys;
}

template <class Real>
std::shared_ptr<const LinearSystem> cached_system(const Stepper<Real>& s, const DoubleOperator& d,
                                                  double tau, int level) {
    // A view not made by make_view has no metric: it is built, never cached.
    if (!s.op.metric || s.op.map_id == 0) return build_system(s, d, tau, level);
    // Kept by the metric (DerivedTables), the latest kCacheEntries of it.
    struct Systems {
        std::mutex mutex;
        std::map<Key, std::shared_ptr<const LinearSystem>> by_key;
        std::deque<Key> order;
    };
    Systems& store = s.op.metric->derived().template get<Systems>();
    std::mutex& mutex = store.mutex;
    std::map<Key, std::shared_ptr<const LinearSystem>>& cache = store.by_key;
    std::deque<Key>& order = store.order;
    const Key key = make_key(s, d.patch, tau, level);
    {
        std::lock_guard<std::mutex> lock(mutex);
        auto it = cache.find(key);
        if (it != cache.end()) return it->second;
    }
    auto sys = build_system(s, d, tau, level);
    std::lock_guard<std::mutex> lock(mutex);
    if (cache.emplace(key, sys).second) order.push_back(key);
    while (order.size() > kCacheEntries) {
        cache.erase(order.front());
        order.pop_front();
    }
    return sys;
}

// M/tau - A - D for the linearised generated heat D (W/K per cell): the cached system's matrix
// with D taken off its diagonal, preconditioned by the cached ILUT of M/tau - A (D tau / M <=
// kSourceStepFraction, generation.hpp, so the two stay close); q1 = 1^T (A + D) 1.
std::shared_ptr<const LinearSystem> shifted_system(const std::shared_ptr<const LinearSystem>& base,
                                                   const Vec& slope) {
    auto sys = std::make_shared<LinearSystem>();
    sys->lhs = base->lhs;
    for (Eigen::Index r = 0; r < slope.size(); ++r) sys->lhs.coeffRef(r, r) -= slope[r];
    sys->q1 = base->q1 + slope.sum();
    sys->mass = base->mass;
    sys->level = base->level;
    sys->ilu_ok = base->ilu_ok;
    sys->base = base;
    return sys;
}

struct KrylovResult {
    long iterations = 0, matvecs = 0;
    int restarts = 0;        // breakdowns restarted from the best iterate
    double rel_residual = 0;  // true ||rhs - L x|| / ||rhs|| of the returned x
};

// Shadow residual r^_0 = r / |r| + u / |u|, u pseudo-random in [-1, 1) (splitmix64 of the index
// and the restart count: deterministic, the same on every run). The textbook choice r^_0 = r
// fails when r is concentrated in a few cells (contact sources on a uniform field): rho =
// r^_0 . r then rests on a handful of entries that go to round-off within two iterations.
Vec shadow_vector(const Vec& r, int restart) {
    Vec u(r.size());
    std::uint64_t state = 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(restart + 1);
    for (Eigen::Index i = 0; i < u.size(); ++i) {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        u[i] = static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1.0;
    }
    const double rn = r.norm();
    return (rn > 0 ? Vec(r / rn) : Vec(Vec::Zero(r.size()))) + u / u.norm();
}

// |a . b| too small against |a| |b| for the recurrence to carry information.
bool breaks_down(double dot, double na, double nb) {
    return !std::isfinite(dot) || std::fabs(dot) <= 1e-13 * na * nb;
}

// Right-preconditioned BiCGSTAB (van der Vorst 1992) from the initial guess x, with relative
// breakdown tests: a breakdown (rho, r^_0 . v or omega vanishing against the norms, or a
// non-finite value) restarts from the best iterate with a new shadow vector. Returns the iterate
// with the smallest true residual, never a non-finite one.
KrylovResult bicgstab(const LinearSystem& sys, const Vec& rhs, Vec& x, int max_iterations) {
    KrylovResult out;
    const double rhs_norm = rhs.norm();
    if (!(rhs_norm > 0)) {
        x.setZero();
        return out;
    }
    if (!x.allFinite()) x.setZero();
    const double goal = kLinearTolerance * rhs_norm;
    Vec best = x, r = rhs;
    if (!x.isZero(0)) {
        r -= sys.lhs * x;
        ++out.matvecs;
    }
    double best_norm = r.norm();
    for (int cycle = 0; cycle <= kMaxRestarts && best_norm > goal && out.iterations < max_iterations;
         ++cycle) {
        if (cycle > 0) {  // restart from the best iterate on its true residual
            ++out.restarts;
            x = best;
            r = rhs - sys.lhs * x;
            ++out.matvecs;
        }
        const Vec r0 = shadow_vector(r, cycle);
        const double r0_norm = r0.norm();
        Vec v = Vec::Zero(rhs.size()), p = Vec::Zero(rhs.size()), y, z, s, t;
        double rho = 1, alpha = 1, w = 1;
        while (r.norm() > goal && out.iterations < max_iterations) {
            const double rho_new = r0.dot(r);
            if (breaks_down(rho_new, r0_norm, r.norm())) break;
            p = r + (rho_new / rho) * (alpha / w) * (p - w * v);
            rho = rho_new;
            y = sys.precondition(p);
            v.noalias() = sys.lhs * y;
            const double r0v = r0.dot(v);
            if (breaks_down(r0v, r0_norm, v.norm())) break;
            alpha = rho / r0v;
            s = r - alpha * v;
            out.matvecs += 1;
            ++out.iterations;
            if (s.norm() <= goal) {  // converged at the half step
                x += alpha * y;
                r = s;
                break;
            }
            z = sys.precondition(s);
            t.noalias() = sys.lhs * z;
            out.matvecs += 1;
            const double tt = t.squaredNorm();
            w = tt > 0 ? t.dot(s) / tt : 0.0;
            if (!std::isfinite(w) || w == 0) {  // keep the half step, then restart
                x += alpha * y;
                r = s;
                break;
            }
            x += alpha * y + w * z;
            r = s - w * t;
            if (!r.allFinite() || !x.allFinite()) break;
            if (r.norm() < best_norm) {
                best_norm = r.norm();
                best = x;
            }
        }
        // The recurrence residual drifts from the true one: judge the iterate by the latter.
        if (x.allFinite()) {
            const double true_norm = (rhs - sys.lhs * x).norm();
            ++out.matvecs;
            if (true_norm < best_norm || best_norm == 0) {
                best_norm = true_norm;
                best = x;
            }
        }
    }
    x = best;
    out.rel_residual = best_norm / rhs_norm;
    return out;
}

// Uniform shift that makes the step's heat balance exact (see the file comment); `gen` is the
// generated heat rate of the step before the shift, G(T^n) + theta D d (sys.q1 holds 1^T D 1).
double balance_shift(const LinearSystem& sys, const OperatorView<double>& op, const Vec& tn,
                     const Vec& d, double b0, double src, double gen, double dt, double theta) {
    const Vec t1 = tn + d;
    const double b1 = boundary_heat_rate(op, t1.data());
    double md = 0, msum = 0;
    for (Eigen::Index c = 0; c < d.size(); ++c) {
        md += sys.mass[c] * d[c];
        msum += sys.mass[c];
    }
    const double want = dt * ((1.0 - theta) * b0 + src + gen + theta * b1);
    return (want - md) / (msum - dt * theta * sys.q1);
}

// Heat booked by one step, split as the ledger keeps it.
struct StepHeat {
    double boundary = 0, source = 0, generated = 0;
    StepHeat& operator+=(const StepHeat& o) {
        boundary += o.boundary;
        source += o.source;
        generated += o.generated;
        return *this;
    }
};

// What the solves of one advance did, for AdvanceResult.
struct SolveLog {
    long sweeps = 0, iterations = 0, recoveries = 0;
    double worst_residual = 0;   // largest accepted relative residual
    double failed_residual = 0;  // residual of the last solve that was not accepted
    long failed_iterations = 0;
    std::string recovery;        // what was done, for the message
    void note(const std::string& what) {
        ++recoveries;
        if (recovery.find(what) == std::string::npos)
            recovery += (recovery.empty() ? "" : ", ") + what;
    }
};

bool accepted(const KrylovResult& kr) {
    return std::isfinite(kr.rel_residual) && kr.rel_residual <= kAcceptTolerance;
}

// Solves (M/tau - A) delta = rhs, trying the preconditioner levels in turn; false when none
// reaches kAcceptTolerance (delta then holds the best iterate).
template <class Real>
bool solve(const Stepper<Real>& s, const DoubleOperator& d, double tau, const Vec& rhs, Vec& delta,
           std::shared_ptr<const LinearSystem>& sys, SolveLog& log, const Vec* source_slope) {
    delta = Vec::Zero(rhs.size());
    for (int level = 0; level < kLevelCount; ++level) {
        sys = cached_system(s, d, tau, level);
        if (source_slope) sys = shifted_system(sys, *source_slope);
        const KrylovResult kr = bicgstab(*sys, rhs, delta, kMaxIterations * (level + 1));
        log.sweeps += kr.matvecs;
        log.iterations += kr.iterations;
        if (kr.restarts > 0) log.note("BiCGSTAB restarted after breakdown");
        if (!sys->ilu_ok) log.note("ILUT failed (zero pivot), Jacobi preconditioner");
        if (accepted(kr)) {
            log.worst_residual = std::max(log.worst_residual, kr.rel_residual);
            if (level > 0) log.note("stronger ILUT (drop tolerance 1e-7, fill 12)");
            return true;
        }
        log.failed_residual = kr.rel_residual;
        log.failed_iterations = kr.iterations;
    }
    return false;
}

// 1 / unit cell volume in double (the solves run in double for both field precisions).
template <class Real> std::vector<double> inv_volume_double(const Stepper<Real>& s) {
    return std::vector<double>(s.inv_vol, s.inv_vol + s.cells);
}

// D = V_c dq'''/dT at the field t, W/K per cell (the linearised generated heat).
template <class Real> Vec source_slope(const Stepper<Real>& s, const Vec& t) {
    Vec slope(t.size());
    for (Eigen::Index c = 0; c < t.size(); ++c)
        slope[c] = Kernel<double>::generation_slope(s.generation.rho_qa, s.generation.e_over_r, t[c]) *
                   s.volume_scale / double(s.inv_vol[c]);
    return slope;
}

// One theta step of the double field t (in place); false when its solve failed (t unchanged).
template <class Real>
bool theta_step(const Stepper<Real>& s, const DoubleOperator& d, Vec& t, double dt, double theta,
                StepHeat& heat, SolveLog& log) {
    // M/dt - theta A = theta (M/tau - A), tau = theta dt: one matrix serves every (dt, theta)
    // with the same tau (TR-BDF2's two stages, CN at dt and BE at dt/2).
    const Eigen::Index cells = t.size();
    Vec rhs(cells), grad(3 * cells), delta;
    apply_residual(d.view, t.data(), grad.data(), rhs.data(), s.parallel);
    log.sweeps += 1;
    const double src = s.source_rate();
    for (const PointSource& p : *s.sources) rhs[p.cell] += p.watts;
    const double b0 = boundary_heat_rate(d.view, t.data());
    double g0 = 0;
    Vec slope;  // D: W/K per cell, when the source depends on T
    if (s.generates()) {
        const std::vector<double> inv_vol = inv_volume_double(s);
        add_generation(s.generation, t.data(), inv_vol.data(), s.cells, s.volume_scale, rhs.data());
        g0 = generated_rate(s.generation, t.data(), inv_vol.data(), s.cells, s.volume_scale);
        if (s.generation.varies()) slope = source_slope(s, t);
    }
    rhs /= theta;
    std::shared_ptr<const LinearSystem> sys;
    const Vec* d_slope = slope.size() ? &slope : nullptr;
    if (!solve(s, d, theta * dt, rhs, delta, sys, log, d_slope)) return false;
    const double gen = g0 + (d_slope ? theta * slope.dot(delta) : 0.0);
    delta.array() += balance_shift(*sys, d.view, t, delta, b0, src, gen, dt, theta);
    t += delta;
    const double b1 = boundary_heat_rate(d.view, t.data());
    heat.boundary = dt * ((1.0 - theta) * b0 + theta * b1);
    heat.source = dt * src;
    heat.generated = dt * (g0 + (d_slope ? theta * slope.dot(delta) : 0.0));
    return true;
}

// TR-BDF2 (Bank et al. 1985; Hosea & Shampine 1996) with gamma = 2 - sqrt(2): a trapezoidal
// stage to t + gamma dt, then BDF2 through t, t + gamma dt, t + dt. Second order and L-stable
// (stiff modes are damped, unlike Crank-Nicolson). The BDF2 stage is a backward-Euler step of
// length c3 dt from W = c1 U* - c2 U^n (c1 - c2 = 1), so its heat is c1 (heat of stage 1) +
// c3 dt Q(U^{n+1}); the extra (c1 - 1) x stage-1 heat is booked with the combination.
template <class Real>
bool trbdf2_step(const Stepper<Real>& s, const DoubleOperator& d, Vec& t, double dt, StepHeat& heat,
                 SolveLog& log) {
    const double g = 2.0 - std::sqrt(2.0);
    // c3 = (1 - g) / (2 - g) = g / 2 for this gamma; written as g / 2 so that both stages have
    // exactly the same tau = theta dt and share one cached matrix and ILUT.
    const double c1 = 1.0 / (g * (2.0 - g)), c2 = c1 - 1.0, c3 = 0.5 * g;
    const Vec tn = t;
    Vec u = t;
    StepHeat h1, h2;
    if (!theta_step(s, d, u, g * dt, 0.5, h1, log)) return false;
    u = c1 * u - c2 * tn;
    if (!theta_step(s, d, u, c3 * dt, 1.0, h2, log)) return false;
    t = u;
    heat = {c1 * h1.boundary + h2.boundary, c1 * h1.source + h2.source,
            c1 * h1.generated + h2.generated};
    return true;
}

template <class Real> Vec field_copy(const Stepper<Real>& s) {
    Vec t(static_cast<Eigen::Index>(s.cells));
    for (std::size_t c = 0; c < s.cells; ++c) t[c] = s.t[c];
    return t;
}

template <class Real> void store(const Vec& t, Stepper<Real>& s, const StepHeat& heat) {
    for (std::size_t c = 0; c < s.cells; ++c) s.t[c] = static_cast<Real>(t[c]);
    s.ledger->boundary_J += heat.boundary;
    s.ledger->source_J += heat.source;
    s.ledger->generated_J += heat.generated;
}

// Advances by dt in `steps` equal steps of `one_step`; false (t as it was) when a solve failed.
template <class Real, class OneStep>
bool advance_in(long steps, double dt, Vec& t, StepHeat& total, const OneStep& one_step) {
    Vec u = t;
    StepHeat sum;
    for (long k = 0; k < steps; ++k) {
        StepHeat h;
        if (!one_step(u, dt / steps, h)) return false;
        sum += h;
    }
    t = u;
    total = sum;
    return true;
}

// The implicit schemes' common driver: one step of dt; when its solve fails (after the stronger
// ILUT), the step is split into kSplitFactor, then kSplitFactor^2 sub-steps (smaller tau: a
// better-conditioned M/tau - A). Books the ledger and reports what was done.
template <class Real, class OneStep>
AdvanceResult run_implicit(Stepper<Real>& s, double dt, const OneStep& one_step) {
    AdvanceResult res;
    if (!check_step(dt, res)) return res;  // (the guard checked the input field)
    DoubleOperator d;
    to_double(s.op, d);
    Vec t = field_copy(s);
    StepHeat heat;
    SolveLog log;
    // Steps also resolve a T-dependent source's growth (Stepper::dt_source): the linearised
    // system stays positive definite and the source's growth is followed.
    long steps = static_cast<long>(std::min(1e9, std::max(1.0, std::ceil(dt / s.dt_source * (1.0 - 1e-12)))));
    bool ok = false;
    for (int split = 0; split <= kMaxSplits && !ok; ++split, steps *= kSplitFactor) {
        if (split > 0) log.note("step split into " + std::to_string(steps) + " sub-steps");
        ok = advance_in<Real>(steps, dt, t, heat,
                              [&](Vec& u, double h, StepHeat& out) { return one_step(d, u, h, out, log); });
    }
    if (ok) steps /= kSplitFactor;  // the loop multiplied once more after the last try
    res.substeps = ok ? steps : 0;
    res.dt_sub = ok ? dt / steps : dt;
    res.sweeps = log.sweeps;
    res.linear_iterations = log.iterations;
    res.linear_recoveries = log.recoveries;
    res.linear_rel_residual = ok ? log.worst_residual : log.failed_residual;
    if (!ok) {
        std::ostringstream msg;
        msg << "BiCGSTAB did not converge: relative residual " << log.failed_residual << " after "
            << log.failed_iterations << " iterations (needs <= " << kAcceptTolerance
            << "; tried: stronger ILUT, up to " << steps / kSplitFactor << " sub-steps)";
        res.ok = false;
        res.message = msg.str();
        return res;
    }
    if (!log.recovery.empty()) {
        std::ostringstream msg;
        msg << "recovered: " << log.recovery << "; relative residual " << log.worst_residual;
        res.message = msg.str();
    }
    store(t, s, heat);  // the guard scans the result
    return res;
}

}  // namespace

template <class Real> AdvanceResult advance_theta(Stepper<Real>& s, double dt, double theta) {
    return run_implicit(s, dt, [&](const DoubleOperator& d, Vec& u, double h, StepHeat& out, SolveLog& log) {
        return theta_step(s, d, u, h, theta, out, log);
    });
}

template <class Real> AdvanceResult advance_trbdf2(Stepper<Real>& s, double dt) {
    return run_implicit(s, dt, [&](const DoubleOperator& d, Vec& u, double h, StepHeat& out, SolveLog& log) {
        return trbdf2_step(s, d, u, h, out, log);
    });
}

template AdvanceResult advance_trbdf2<double>(Stepper<double>&, double);
template AdvanceResult advance_trbdf2<float>(Stepper<float>&, double);
template AdvanceResult advance_theta<double>(Stepper<double>&, double, double);
template AdvanceResult advance_theta<float>(Stepper<float>&, double, double);

}  // namespace ibd::schemes
