// Forward Euler with flux-corrected transport (Zalesak limiting of the cross-derivative fluxes):
// a discrete maximum principle on meshes whose skew makes the linear operator non-monotone.
#pragma once
#include "ibd/integrator.hpp"

namespace ibd {
template <class Real> AdvanceResult advance_euler_fct(Stepper<Real>& s, double dt);
// Largest step for which euler-fct's low-order (two-point) update is a convex combination, s.
template <class Real>
double fct_low_order_limit(const OperatorView<Real>& op, const Real* inv_vol, double inv_mass_scale);
}
