// RKL2: second-order Runge-Kutta-Legendre super-time-stepping, Meyer, Balsara & Aslam,
// J. Comput. Phys. 257 (2014) 594-626, eqs. (16)-(18). One super-step of s stages is stable up
// to dt = dt_FE (s^2 + s - 2) / 4, dt_FE the forward-Euler limit (here the Gershgorin bound
// 2 / rho(M^-1 A) of operator.hpp), on a real spectrum; on the complex spectra of skewed grids
// only up to a stage count (kRkl2StableStages, schemes.hpp). Each stage is one residual sweep
// (Stepper::rate).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "ibd/rkl2_stages.hpp"
#include "ibd/schemes.hpp"

namespace ibd::schemes {

namespace {

// Longer super-steps are split into equal ones of at most kRkl2StableStages stages (schemes.hpp:
// more stages leave the stability region on the complex spectra of skewed grids).

// b_j of eq. (17): b_0 = b_1 = b_2 = 1/3, b_j = (j^2 + j - 2) / (2 j (j + 1)).
double rkl2_b(int j) { return j < 2 ? 1.0 / 3.0 : (j * j + j - 2.0) / (2.0 * j * (j + 1.0)); }

// One super-step on the solver's field: the recurrence of rkl2_stages.hpp with each stage's
// rate M(Y0 + D_j) from the Stepper.
template <class Real> struct Rkl2Step {
    Stepper<Real>& s;
    Real *y0, *m0, *rate, *field, *buf[3];

    // rate = M(Y0 + d); returns the boundary heat rate of that field (and its generated heat
    // rate in `generated`).
    double stage_rate(const Real* d, double& generated) const {
        for (std::size_t c = 0; c < s.cells; ++c) field[c] = y0[c] + d[c];
        s.rate(field, rate);
        generated = s.generated_rate(field);
        return boundary_heat_rate(s.op, field);
    }

    // One super-step of `stages` stages and length tau (k = rkl2_coefficients(stages)); returns
    // the heat it let in.
    StageHeat run(int stages, double tau, const std::vector<double>& k) {
        const double src = s.source_rate();
        std::memcpy(y0, s.t, s.cells * sizeof(Real));
        s.rate(y0, m0);
        const double b_y0 = boundary_heat_rate(s.op, y0), g_y0 = s.generated_rate(y0);
        StageHeat heat;
        const Real* d = rkl2_increments(s.cells, stages, tau, k, m0, rate, buf, src, b_y0, g_y0,
                                        [this](const Real* inc, double& g) { return stage_rate(inc, g); }, heat);
        for (std::size_t c = 0; c < s.cells; ++c) s.t[c] = y0[c] + d[c];
        return heat;
    }
};

}  // namespace

std::vector<double> rkl2_coefficients(int stages) {
    const double w1 = 4.0 / (double(stages) * stages + stages - 2.0);
    std::vector<double> k{rkl2_b(1) * w1};
    for (int j = 2; j <= stages; ++j) {
        const double bj = rkl2_b(j), bj1 = rkl2_b(j - 1), bj2 = rkl2_b(j - 2);
        const double mu = (2.0 * j - 1.0) / j * bj / bj1;
        const double nu = -(j - 1.0) / j * bj / bj2;
        const double mut = mu * w1, gat = -(1.0 - bj1) * mut;
        k.insert(k.end(), {mu, nu, mut, gat});
    }
    return k;
}

Rkl2Plan rkl2_plan(double dt, double dt_stable, double dt_source) {
    constexpr double kStages = kRkl2StableStages;
    const double max_ratio = (kStages * kStages + kStages - 2.0) / 4.0;
    const double ratio = dt / dt_stable;
    // Super-steps also resolve a T-dependent source's growth (Stepper::dt_source).
    const double need = std::max({1.0, std::ceil(ratio / max_ratio), std::ceil(dt / dt_source * (1.0 - 1e-12))});
    Rkl2Plan p;
    p.super_steps = static_cast<long>(std::min(need, 1e18));
    p.tau = dt / p.super_steps;
    p.stages = rkl2_stages(p.tau / dt_stable);
    return p;
}

int rkl2_stages(double ratio) {
    if (!(ratio > 1.0)) return 2;
    const double s = std::ceil((std::sqrt(9.0 + 16.0 * ratio) - 1.0) / 2.0 - 1e-12);
    return static_cast<int>(std::min(std::max(2.0, s), 1e9));  // an int whatever the ratio
}

template <class Real> AdvanceResult advance_rkl2(Stepper<Real>& s, double dt) {
    AdvanceResult res;
    if (!check_step(dt, res)) return res;
    constexpr double kStages = kRkl2StableStages;
    const double max_ratio = (kStages * kStages + kStages - 2.0) / 4.0;
    const double ratio = dt / s.dt_stable;
    const double need = std::max({1.0, std::ceil(ratio / max_ratio), std::ceil(dt / s.dt_source * (1.0 - 1e-12))});
    // Sweeps estimated before any work, in double: n super-steps of at most kStages stages.
    if (!check_sweeps(s, dt, need * std::min(double(rkl2_stages(ratio)), kStages),
                      "rkl2 super-steps of at most 32 stages", res))
        return res;
    const Rkl2Plan plan = rkl2_plan(dt, s.dt_stable, s.dt_source);
    const long n = plan.super_steps;
    const double tau = plan.tau;
    const int stages = plan.stages;
    const std::vector<double> coef = rkl2_coefficients(stages);
    Rkl2Step<Real> step{s, s.scratch(0), s.scratch(1), s.scratch(2), s.scratch(3),
                        {s.scratch(4), s.scratch(5), s.scratch(6)}};
    for (long k = 0; k < n; ++k) {
        const StageHeat heat = step.run(stages, tau, coef);
        s.ledger->boundary_J += heat.boundary;
        s.ledger->source_J += heat.source;
        s.ledger->generated_J += heat.generated;
        res.substeps += 1;
        res.sweeps += stages;
        if (!check_finite(s, k, res)) break;
    }
    res.dt_sub = tau;
    return res;
}

template AdvanceResult advance_rkl2<double>(Stepper<double>&, double);
template AdvanceResult advance_rkl2<float>(Stepper<float>&, double);

}  // namespace ibd::schemes
