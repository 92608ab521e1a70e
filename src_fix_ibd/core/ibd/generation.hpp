// Heat generated inside a particle (docs/method.md, "Heat generated inside particles";
// docs/sources.md): a constant volumetric rate, a particle total spread over the volume, and a
// zero-order Arrhenius rate q''' = rho Q A exp(-E / (R_gas T)). The per-cell arithmetic is in
// kernels/ibd_kernel.h (ibd_generation_rate, ibd_generation_slope).
#pragma once
#include <cstddef>
#include <limits>
#include <string>

namespace ibd {

constexpr double kGasConstant = 8.314462618;  // J/(mol K)

// What a particle generates, in the user's units.
struct HeatGeneration {
    double q_vol = 0;        // W/m^3, constant (< 0: a sink)
    double total_W = 0;      // W, spread over the volume in proportion to the cell volumes
    double arrhenius_Q = 0;  // J/kg, heat of reaction
    double arrhenius_A = 0;  // 1/s, pre-exponential factor
    double arrhenius_E = 0;  // J/mol, activation energy
    bool arrhenius() const { return arrhenius_Q != 0 && arrhenius_A != 0; }
    bool active() const { return q_vol != 0 || total_W != 0 || arrhenius(); }
    // Empty when valid; otherwise names the quantity and its value.
    std::string validate() const;
};

// The kernel's operands for one particle of density rho and volume V (m^3).
struct GenerationCoefficients {
    double q0 = 0;        // W/m^3: q_vol + total_W / V
    double rho_qa = 0;    // W/m^3: rho Q A
    double e_over_r = 0;  // K: E / R_gas
    bool active() const { return q0 != 0 || rho_qa != 0; }
    bool varies() const { return rho_qa != 0; }  // depends on T (linearised by implicit schemes)
};

GenerationCoefficients generation_coefficients(const HeatGeneration& g, double rho, double volume_m3);

// Per-cell sums over a field t of `cells` values; the cell volume is volume_scale / inv_vol[c]
// (volume_scale = L^3, inv_vol the unit-shape 1 / volume).
template <class Real>
double generated_rate(const GenerationCoefficients& g, const Real* t, const Real* inv_vol,
                      std::size_t cells, double volume_scale);
// Adds each cell's generated heat (W) to r.
template <class Real>
void add_generation(const GenerationCoefficients& g, const Real* t, const Real* inv_vol,
                    std::size_t cells, double volume_scale, Real* r);
// Largest d q'''/dT over the field (W/(m^3 K)); 0 for a source that does not depend on T.
template <class Real>
double max_generation_slope(const GenerationCoefficients& g, const Real* t, std::size_t cells);

// The time-step fraction of the source's e-folding time every scheme stays under:
// h max(d q'''/dT) / (rho c_p) <= kSourceStepFraction (docs/method.md, "Heat generated inside
// particles": explicit schemes for accuracy and stability, linearised implicit ones to keep
// M/h - A - D positive definite).
constexpr double kSourceStepFraction = 0.5;
// That step limit, s (infinite without a T-dependent source).
inline double source_step_limit(double max_slope, double rho_cp) {
    return max_slope > 0 ? kSourceStepFraction * rho_cp / max_slope
                         : std::numeric_limits<double>::infinity();
}

}  // namespace ibd
