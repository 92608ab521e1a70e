#include <cmath>

#include "ibd/integrator.hpp"
#include "ibd/sweep.hpp"

namespace ibd {

template <class Real> void Stepper<Real>::residual(const Real* field, Real* r) const {
    if (sweep && !parallel) sweep_residual(*sweep, op, field, r);  // same numbers, fused pass
    else apply_residual(op, field, gradient_scratch(), r, parallel);
    for (const PointSource& s : *sources) r[s.cell] += static_cast<Real>(s.watts);
    if (generates()) add_generation(generation, field, inv_vol, cells, volume_scale, r);
}

template <class Real> double Stepper<Real>::generated_rate(const Real* field) const {
    return generates() ? ibd::generated_rate(generation, field, inv_vol, cells, volume_scale) : 0.0;
}

template <class Real> void Stepper<Real>::rate(const Real* field, Real* out) const {
    residual(field, out);
    const Real scale = static_cast<Real>(inv_mass_scale);
    for (std::size_t c = 0; c < cells; ++c) out[c] *= inv_vol[c] * scale;
}

template <class Real> double Stepper<Real>::source_rate() const {
    double s = 0;
    for (const PointSource& p : *sources) s += p.watts;
    return s;
}

template <class Real> double Stepper<Real>::heat_in_rate(const Real* field) const {
    return boundary_heat_rate(op, field) + source_rate() + generated_rate(field);
}

namespace {
template <class Real> Real* thread_scratch(int slot, std::size_t size) {
    thread_local std::vector<std::vector<Real>> pool;
    if (pool.size() <= static_cast<std::size_t>(slot)) pool.resize(slot + 1);
    if (pool[slot].size() < size) pool[slot].resize(size);
    return pool[slot].data();
}
constexpr int kGradientSlot = 0;  // slots 1.. are the schemes'
}  // namespace

template <class Real> Real* Stepper<Real>::scratch(int slot) const {
    return thread_scratch<Real>(slot + 1, cells);
}

template <class Real> Real* Stepper<Real>::gradient_scratch() const {
    return thread_scratch<Real>(kGradientSlot, 3 * cells);
}

template <class Real> long first_non_finite(const Real* t, std::size_t cells) {
    for (std::size_t c = 0; c < cells; ++c)
        if (!std::isfinite(t[c])) return static_cast<long>(c);
    return -1;
}

template struct Stepper<double>;
template struct Stepper<float>;
template long first_non_finite<double>(const double*, std::size_t);
template long first_non_finite<float>(const float*, std::size_t);

}  // namespace ibd
