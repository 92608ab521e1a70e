// Internal declarations shared by the scheme implementations behind the table in
// integrators.cpp (euler there, rkl2 in rkl2.cpp, the theta schemes in implicit.cpp).
// Not part of the public core API: callers go through scheme_table()/find_scheme().
#pragma once
#include <vector>

#include "ibd/integrator.hpp"

namespace ibd::schemes {

// Scans the field; on a non-finite value, or one outside the envelope the guard set
// (Stepper::allowed_lo/hi), fills res (ok = false, cell, sub-step, message).
template <class Real> bool check_finite(const Stepper<Real>& s, long substep, AdvanceResult& res);

// Rejects a step no scheme can take (dt not finite or <= 0); fills res.message.
bool check_step(double dt, AdvanceResult& res);

// Refuses `sweeps` (sub-steps x stages, computed in double so that it cannot overflow) above
// the Stepper's max_sweeps, with the numbers; `what` names the sub-step (e.g. "euler sub-steps
// of 2.4e-08 s").
template <class Real>
bool check_sweeps(const Stepper<Real>& s, double dt, double sweeps, const std::string& what,
                  AdvanceResult& res);

// Diffusion rate alpha / L^2 of the particle (1/s), read off the Stepper's scales.
template <class Real> double diffusion_rate(const Stepper<Real>& s);

// RKL2 super-time-stepping (Meyer, Balsara & Aslam 2014, JCP 257, 594), rkl2.cpp.
int rkl2_stages(double ratio);  // smallest s >= 2 with (s^2 + s - 2)/4 >= ratio
// Most stages of one RKL2 super-step. The cross terms make the spectrum of M^-1 A complex
// (|Im| / |Re| up to 0.13 measured), and RKL2's stability region hugs the real axis ever more
// closely as the stage count grows: on the operators measured the first unstable count was 50
// (m = 20, 10:1:1, grid 48) to 540 (docs/integrators.md, "RKL2 on a complex spectrum").
constexpr int kRkl2StableStages = 32;
template <class Real> AdvanceResult advance_rkl2(Stepper<Real>& s, double dt);
// How advance_rkl2 covers dt: super_steps equal super-steps of length tau, `stages` each
// (within kRkl2StableStages, and resolving a T-dependent source, dt_source).
struct Rkl2Plan {
    long super_steps = 1;
    int stages = 2;
    double tau = 0;
};
Rkl2Plan rkl2_plan(double dt, double dt_stable, double dt_source);
// The stage recurrence of eq. (16)-(17) for `stages` stages: [0] = mu~_1, then for each stage
// j = 2 .. stages the four numbers mu_j, nu_j, mu~_j, gamma~_j (times tau where they are used).
std::vector<double> rkl2_coefficients(int stages);

// The scheme "auto" picks at step dt (integrators.cpp): euler, rkl2, trbdf2 or implicit-be.
Scheme auto_choice(double dt, double dt_explicit, double dt_stable, double rate);

// theta scheme on the assembled matrix (theta = 1/2 Crank-Nicolson, 1 backward Euler),
// BiCGSTAB + ILUT in double precision, implicit.cpp.
template <class Real> AdvanceResult advance_theta(Stepper<Real>& s, double dt, double theta);
// TR-BDF2, gamma = 2 - sqrt(2): L-stable, second order, implicit.cpp.
template <class Real> AdvanceResult advance_trbdf2(Stepper<Real>& s, double dt);

}  // namespace ibd::schemes
