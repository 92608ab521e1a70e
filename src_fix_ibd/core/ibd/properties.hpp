// Temperature-dependent material properties (docs/method.md section 2.9; docs/sources.md,
// "Temperature-dependent properties"): piecewise-linear tables k(T) and c_p(T), the enthalpy
// H(T) = integral_0^T c_p and its inverse, and the explicit stepper of a particle whose face
// conductivities follow its temperatures and whose stored heat is rho V H(T).
//
// Outside its temperature range a table is constant (its first value below the first
// temperature, its last above the last): no extrapolated k or c_p can turn negative.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "ibd/boundary.hpp"
#include "ibd/integrator.hpp"
#include "ibd/metric.hpp"
#include "ibd/solver.hpp"

namespace ibd {

// value(T), piecewise linear through (t_i, v_i), constant outside [t_0, t_last].
class PropertyTable {
public:
    // Builds `out` from temperatures (K, finite, >= 0, strictly increasing) and values (finite,
    // > 0). Empty when valid, otherwise a message naming the table (`name`, e.g. "k"), the entry
    // (1-based) and the bad number.
    static std::string build(const std::string& name, const std::vector<double>& t,
                             const std::vector<double>& v, PropertyTable& out);
    bool empty() const { return t_.empty(); }
    std::size_t size() const { return t_.size(); }
    const std::vector<double>& temperatures() const { return t_; }
    const std::vector<double>& values() const { return v_; }
    double largest() const;
    double smallest() const;

    double value(double T) const;
    // (1 / (b - a)) integral_a^b value, in either order; value(a) when a == b. For k this is the
    // conductivity of a 1-D conductor whose ends are at a and b (the Kirchhoff transform's
    // difference quotient); on one linear piece it is the value at the mean temperature.
    double mean(double a, double b) const;
    // integral_0^T value (for c_p: the enthalpy H(T), J/kg, zero at 0 K), piecewise quadratic.
    double integral(double T) const;
    // The T with integral(T) = h (integral is strictly increasing: values are > 0).
    double inverse_integral(double h) const;
    // The T' with integral_T^T' value = dh (either sign), piece by piece from T: rounded
    // relative to dh, not to integral(T), so repeated small steps do not drift (the explicit
    // enthalpy update, method.md 2.9).
    double advance_integral(double T, double dh) const;

    // The linear piece T lies on: 0 below t_0, i + 1 on [t_i, t_i+1), size() above. Two
    // temperatures on one piece have mean(a, b) = (value(a) + value(b)) / 2.
    std::size_t piece(double T) const;

private:
    double piece_integral(std::size_t p, double a, double b) const;  // a, b inside piece p
    std::vector<double> t_, v_;
    std::vector<double> h_;  // integral(t_i)
};

// "T1:v1,T2:v2,..." (ibd-solo's --k-table / --cp-table) into a table; empty when valid,
// otherwise why not (the part that is not a number, or PropertyTable::build's message).
std::string parse_table(const std::string& name, const std::string& text, PropertyTable& out);

// The tables of one material; an empty table keeps the Material's constant.
struct PropertyTables {
    PropertyTable k;   // W/(m K)
    PropertyTable cp;  // J/(kg K)
    bool any() const { return !k.empty() || !cp.empty(); }
};

// Schemes that run with property tables: the explicit euler and rkl2, and auto (which picks
// one of them). Empty when `scheme` is one of them, otherwise the message for an
// std::invalid_argument naming the scheme and those that run.
std::string property_scheme_error(Scheme scheme);
constexpr const char* kPropertySchemes = "euler|rkl2|auto";

// Stored heat of a field, J: rho L^3 sum_c V_c H(T_c) with a c_p table (rho_l3 = rho L^3),
// field_energy(metric, t, mass_scale) without one (mass_scale = rho c_p L^3: the same bits).
template <class Real>
double property_energy(const Metric& metric, const Real* t, double mass_scale, double rho_l3,
                       const PropertyTables& tables);

// Explicit step limits with tables: the constant-property limits (operator.hpp step_limits) at
// the largest k of the table (or the material's k) over the smallest rho c_p.
StepLimits property_step_limits(const Metric& metric, const Boundary& boundary,
                                const Material& material, const PropertyTables& tables, double scale);

// Heat gained per cell (W) with face conductivities from the cells' temperatures (method.md
// 2.9): r (cells), gradient scratch g (3 cells); point sources and generated heat included.
// Returns the heat entering through the boundary, W, summed over the faces r saw.
template <class Real>
double property_residual(const Stepper<Real>& s, const PropertyTables& tables, double k_const,
                         const Real* t, Real* g, Real* r);

// Heat entering through the boundary faces, W, at field t with face conductivities from the
// cells' temperatures; op is a unit-conductivity view (flux_scale = L h). Adds each face's heat
// to r[cell] unless r is null.
template <class Real>
double property_boundary_heat(const OperatorView<Real>& op, const PropertyTables& tables, double k_const,
                              const Real* t, Real* r);
// The same from a solver's view (its patch table; the rest rebuilt for unit conductivity): the
// heat rate of Stats with property tables.
template <class Real>
double property_boundary_heat_rate(const OperatorView<Real>& op, const Metric& metric, const Boundary& boundary,
                                   double scale, double k_const, const PropertyTables& tables, const Real* t);

// Advances the Stepper's field by dt with the named scheme (property_scheme_error: throws
// std::invalid_argument for the others), face conductivities k(T) and stored heat rho V H(T).
// The Stepper is the solver's own (Stepper::op built with the material's k: the stepper builds
// its unit-conductivity view from it); the ledger is booked as every scheme books it.
template <class Real>
AdvanceResult advance_with_properties(Stepper<Real>& s, const PropertyTables& tables,
                                      const Material& material, const Metric& metric,
                                      const Boundary& boundary, double scale, double dt,
                                      Scheme scheme);

}  // namespace ibd
