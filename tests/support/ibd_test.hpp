// Small helpers shared by the solver tests (fields, differences, runs, the sphere series error).
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "ibd/integrator.hpp"
#include "ibd/reference.hpp"
#include "ibd/solver.hpp"

namespace ibd::test {

inline Boundary dirichlet_all(int n, double t) {
    return Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(t)}});
}

inline std::vector<double> field(const ParticleSolver& s) {
    std::vector<double> out(s.cells());
    for (std::size_t c = 0; c < s.cells(); ++c) out[c] = s.value(c);
    return out;
}

inline double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
    return m;
}

// Largest |difference| of two solvers' cell values (same grid).
inline double max_diff(const ParticleSolver& a, const ParticleSolver& b) { return max_diff(field(a), field(b)); }

// Advances in `steps` calls of dt = t_end / steps; returns false (and stops) on a failed step.
inline bool run(ParticleSolver& s, const std::string& scheme, double t_end, long steps,
                AdvanceResult* last = nullptr) {
    for (long i = 0; i < steps; ++i) {
        const AdvanceResult r = s.advance(t_end / steps, scheme);
        if (last) *last = r;
        if (!r.ok) return false;
    }
    return true;
}

// Max error against the sphere series (radius R, T0 = 1, surface 0), every cell.
inline double sphere_max_error(const ParticleSolver& s, double t, double radius) {
    double m = 0;
    for (std::size_t c = 0; c < s.cells(); ++c) {
        const Vec3 x = s.cell_position(c);
        const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        const double exact =
            reference::sphere_dirichlet(r, t, s.material().diffusivity(), radius);
        m = std::max(m, std::fabs(s.value(c) - exact));
    }
    return m;
}

}  // namespace ibd::test
