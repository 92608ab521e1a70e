// Forward Euler with flux-corrected transport (Zalesak limiting of the cross-derivative fluxes):
// a discrete maximum principle on meshes whose skew makes the linear operator non-monotone.
#pragma once
#include "ibd/integrator.hpp"

namespace ibd {
template <class Real> AdvanceResult advance_euler_fct(Stepper<Real>& s, double dt);
}
