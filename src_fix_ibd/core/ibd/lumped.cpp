#include "ibd/lumped.hpp"

#include <cmath>

#include "ibd/kernel.hpp"

namespace ibd {

LumpedCoefficients lumped_coefficients(const Metric& metric, const Boundary& boundary, double scale) {
    LumpedCoefficients c;
    const std::vector<double>& area = metric.barea<double>();
    const std::vector<unsigned char>& ids = boundary.map->ids();
    const double s2 = scale * scale;
    for (std::size_t f = 0; f < area.size(); ++f) {
        const double a = area[f] * s2;
        const PatchBc& v = boundary.values[ids[f]];
        c.area += a;
        if (v.type == IBD_BC_DIRICHLET) c.dirichlet = true;
        else if (v.type == IBD_BC_ROBIN) {
            c.conductance += v.h * a;
            c.drive += v.h * a * v.t_inf;
        } else {
            c.drive += v.value * a;  // Neumann: flux into the body (0 on adiabatic faces)
        }
    }
    c.volume = metric.total_volume() * scale * s2;
    return c;
}

double lumped_step(const LumpedCoefficients& c, double heat_capacity, double source_watts, double t0,
                   double dt) {
    const double d = c.drive + source_watts;
    if (!(c.conductance > 0)) return t0 + d * dt / heat_capacity;
    const double t_eq = d / c.conductance;
    return t_eq + (t0 - t_eq) * std::exp(-c.conductance * dt / heat_capacity);
}

}  // namespace ibd
