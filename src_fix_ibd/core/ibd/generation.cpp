#include "ibd/generation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ibd/kernel.hpp"

namespace ibd {

std::string HeatGeneration::validate() const {
    std::ostringstream msg;
    if (!std::isfinite(q_vol)) msg << "volumetric source " << q_vol << " W/m^3 must be finite";
    else if (!std::isfinite(total_W)) msg << "particle source " << total_W << " W must be finite";
    else if (!(arrhenius_Q >= 0) || !std::isfinite(arrhenius_Q))
        msg << "Arrhenius heat of reaction Q = " << arrhenius_Q << " J/kg must be finite and >= 0";
    else if (!(arrhenius_A >= 0) || !std::isfinite(arrhenius_A))
        msg << "Arrhenius pre-exponential factor A = " << arrhenius_A << " 1/s must be finite and >= 0";
    else if (!(arrhenius_E >= 0) || !std::isfinite(arrhenius_E))
        msg << "Arrhenius activation energy E = " << arrhenius_E << " J/mol must be finite and >= 0";
    return msg.str();
}

GenerationCoefficients generation_coefficients(const HeatGeneration& g, double rho, double volume_m3) {
    GenerationCoefficients c;
    c.q0 = g.q_vol + (g.total_W != 0 ? g.total_W / volume_m3 : 0.0);
    if (g.arrhenius()) {
        c.rho_qa = rho * g.arrhenius_Q * g.arrhenius_A;
        c.e_over_r = g.arrhenius_E / kGasConstant;
    }
    return c;
}

template <class Real>
double generated_rate(const GenerationCoefficients& g, const Real* t, const Real* inv_vol,
                      std::size_t cells, double volume_scale) {
    double sum = 0;
    for (std::size_t c = 0; c < cells; ++c)
        sum += Kernel<double>::generation_rate(g.q0, g.rho_qa, g.e_over_r, t[c]) / double(inv_vol[c]);
    return sum * volume_scale;
}

template <class Real>
void add_generation(const GenerationCoefficients& g, const Real* t, const Real* inv_vol,
                    std::size_t cells, double volume_scale, Real* r) {
    for (std::size_t c = 0; c < cells; ++c)
        r[c] += static_cast<Real>(Kernel<double>::generation_rate(g.q0, g.rho_qa, g.e_over_r, t[c]) *
                                  volume_scale / double(inv_vol[c]));
}

template <class Real>
double max_generation_slope(const GenerationCoefficients& g, const Real* t, std::size_t cells) {
    if (!g.varies()) return 0;
    double slope = 0;
    for (std::size_t c = 0; c < cells; ++c)
        slope = std::max(slope, Kernel<double>::generation_slope(g.rho_qa, g.e_over_r, t[c]));
    return slope;
}

template double generated_rate<double>(const GenerationCoefficients&, const double*, const double*, std::size_t, double);
template double generated_rate<float>(const GenerationCoefficients&, const float*, const float*, std::size_t, double);
template void add_generation<double>(const GenerationCoefficients&, const double*, const double*, std::size_t, double, double*);
template void add_generation<float>(const GenerationCoefficients&, const float*, const float*, std::size_t, double, float*);
template double max_generation_slope<double>(const GenerationCoefficients&, const double*, std::size_t);
template double max_generation_slope<float>(const GenerationCoefficients&, const float*, std::size_t);

}  // namespace ibd
