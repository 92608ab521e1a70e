// Internal declarations shared by the scheme implementations behind the table in
// integrators.cpp (euler there, rkl2 in rkl2.cpp, the theta schemes in implicit.cpp).
// Not part of the public core API: callers go through scheme_table()/find_scheme().
#pragma once
#include "ibd/integrator.hpp"

namespace ibd::schemes {

// Scans the field; on a non-finite value fills res (ok = false, cell, sub-step, message).
template <class Real> bool check_finite(const Stepper<Real>& s, long substep, AdvanceResult& res);

// Rejects a step no scheme can take (dt not finite or <= 0); fills res.message.
bool check_step(double dt, AdvanceResult& res);

// Diffusion rate alpha / L^2 of the particle (1/s), read off the Stepper's scales.
template <class Real> double diffusion_rate(const Stepper<Real>& s);

// RKL2 super-time-stepping (Meyer, Balsara & Aslam 2014, JCP 257, 594), rkl2.cpp.
int rkl2_stages(double ratio);  // smallest s >= 2 with (s^2 + s - 2)/4 >= ratio
template <class Real> AdvanceResult advance_rkl2(Stepper<Real>& s, double dt);

// theta scheme on the assembled matrix (theta = 1/2 Crank-Nicolson, 1 backward Euler),
// BiCGSTAB + ILUT in double precision, implicit.cpp.
template <class Real> AdvanceResult advance_theta(Stepper<Real>& s, double dt, double theta);
// TR-BDF2, gamma = 2 - sqrt(2): L-stable, second order, implicit.cpp.
template <class Real> AdvanceResult advance_trbdf2(Stepper<Real>& s, double dt);

}  // namespace ibd::schemes
