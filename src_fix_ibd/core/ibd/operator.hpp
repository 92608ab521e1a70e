// The discrete diffusion operator of one particle: residual (heat gain per cell, W), boundary
// heat rate, an assembled sparse copy (for implicit schemes and the stability bound).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "ibd/boundary.hpp"
#include "ibd/metric.hpp"

namespace ibd {

// What the kernel needs, as raw arrays (the same arguments the OpenCL kernels take).
template <class Real> struct OperatorView {
    int n = 0;
    const Real* kface = nullptr;
    const Real* barea = nullptr;
    const unsigned char* bpatch = nullptr;
    const Real* patch = nullptr;
    Real flux_scale = 0;  // k L h
    Real area_scale = 0;  // L^2
    std::uint64_t metric_id = 0, map_id = 0;  // Metric::id(), PatchMap::id() (cache keys)
    // The metric the view was made from (make_view; null otherwise): the owner of the tables
    // derived from it (implicit systems, Metric::derived).
    const Metric* metric = nullptr;
};

// Diffusion rate alpha / L^2 of a particle (1/s), from its view and 1 / (rho c_p L^3):
// flux_scale = k L h and h = 2 / n (docs/method.md 2.4). The rate `auto` chooses by (5.6).
template <class Real> double diffusion_rate(const OperatorView<Real>& op, double inv_mass_scale) {
    return double(op.flux_scale) * inv_mass_scale * op.n / 2.0;
}

template <class Real>
OperatorView<Real> make_view(const Metric& metric, const PatchMap& map, const Real* patch,
                             double k, double scale);

// r[c] = heat gained by cell c, W (sources excluded), for every cell; g is scratch of 3 cells.
// OpenMP over x-slabs when `parallel`.
template <class Real>
void apply_residual(const OperatorView<Real>& op, const Real* t, Real* g, Real* r,
                    bool parallel = false);

// Net heat entering through the boundary, W.
template <class Real> double boundary_heat_rate(const OperatorView<Real>& op, const Real* t);

// Area-weighted mean surface temperature: Dirichlet faces at their value, Robin faces at the
// series-resistance surface temperature, Neumann faces at the adjacent cell (first order).
template <class Real> double surface_mean_temperature(const OperatorView<Real>& op, const Real* t);

// r = A t + b in compressed rows, double precision.
struct SparseOperator {
    int rows = 0;
    std::vector<int> row_ptr, col;
    std::vector<double> val;
    std::vector<double> affine;  // b
    void multiply(const double* x, double* y) const;  // y = A x (without b)
};
SparseOperator assemble(const OperatorView<double>& op);

// Rates of M^-1 A (M = rho c_p L^3 vol) for unit material and size (k = rho c_p = L = 1), with
// Robin coefficients as Biot numbers h L / k (h_scale = L / k) rounded up to a power of two.
// For a particle multiply by k / (rho c_p L^2).
// gershgorin = max_c sum_j |A_cj| / M_c bounds the spectral radius, so forward Euler is stable
// below 2 / gershgorin; diagonal = max_c |A_cc| / M_c, and below 1 / diagonal every explicit
// update is a convex combination where the stencil weights are positive. Cached per
// (metric, patch map, patch types).
struct RateBounds {
    double gershgorin = 0;
    double diagonal = 0;
};
RateBounds rate_bounds_unit(const Metric& metric, const Boundary& boundary, double h_scale);

// Explicit step limits of one particle (conductivity k, diffusivity alpha, size L), seconds:
// stable = 2 / Gershgorin rate, positive = 1 / diagonal rate (see RateBounds).
struct StepLimits {
    double stable = 0;
    double positive = 0;
    double explicit_step() const { return stable < positive ? stable : positive; }
};
StepLimits step_limits(const Metric& metric, const Boundary& boundary, double k, double alpha,
                       double scale);

}  // namespace ibd
