// Anisotropic conductivity (docs/sources.md, "Anisotropic conductivity"): a symmetric positive
// definite tensor K (W/(m K)) in the particle's body frame enters Khat = J F^-1 K F^-T
// (docs/method.md section 2.1) through the metric (Metric's k_ratio); the solver keeps the scalar
// k = tr(K) / 3 for its scales (flux, Biot number) and the metric K / k.
#pragma once
#include <string>

#include "ibd/geometry.hpp"

namespace ibd {

struct ConductivityTensor {
    double k = 1;          // tr(K) / 3, W/(m K)
    Mat3 ratio = identity3();  // K / k
};

// Splits K; empty when K is finite, symmetric (to 1e-12 of its largest entry) and positive
// definite, otherwise why not (with the offending entry or minor).
std::string split_conductivity(const Mat3& k, ConductivityTensor& out);

// K = R diag(principal) R^T: principal values along the body axes rotated by the unit quaternion q.
Mat3 conductivity_from_principal(const Vec3& principal, const Quaternion& q);

}  // namespace ibd
