// The shared kernel header (kernels/ibd_kernel.h) instantiated for both precisions.
// ibd::kernel<double>::cell_residual(...) and ibd::kernel<float>::... call the very same
// expressions the OpenCL kernels compile.
#pragma once
#include <cmath>

namespace ibd {
namespace kernel_double {
using std::exp;
#define ibd_real double
#include "ibd_kernel.h"
#undef ibd_real
}  // namespace kernel_double
namespace kernel_float {
using std::exp;
#define ibd_real float
#include "ibd_kernel.h"
#undef ibd_real
}  // namespace kernel_float

template <class Real> struct Kernel;

// Direct calls for the functions the vectorised sweep loops use (a call through a function
// pointer might not be inlined there).
#if defined(__GNUC__)
#define IBD_KERNEL_INLINE inline __attribute__((always_inline))
#else
#define IBD_KERNEL_INLINE inline
#endif
#define IBD_KERNEL_FORWARD(NS, name, fn) \
    template <class... A> static IBD_KERNEL_INLINE auto name(A... a) { return NS::fn(a...); }

#define IBD_KERNEL_TABLE(NS)                                                   \
    static constexpr auto cell_residual = &NS::ibd_cell_residual;              \
    static constexpr auto cell_gradients = &NS::ibd_cell_gradients;            \
    static constexpr auto face_flux_at = &NS::ibd_face_flux_at;                \
    static constexpr auto cell_boundary_flux = &NS::ibd_cell_boundary_flux;    \
    static constexpr auto boundary_flux = &NS::ibd_boundary_flux;              \
    static constexpr auto tangent_gradient = &NS::ibd_tangent_gradient;        \
    static constexpr auto gradient_low_flux = &NS::ibd_gradient_low_flux;      \
    static constexpr auto gradient_high_flux = &NS::ibd_gradient_high_flux;    \
    static constexpr auto gradient_low_dirichlet = &NS::ibd_gradient_low_dirichlet; \
    static constexpr auto gradient_high_dirichlet = &NS::ibd_gradient_high_dirichlet; \
    static constexpr auto generation_rate = &NS::ibd_generation_rate;          \
    static constexpr auto generation_slope = &NS::ibd_generation_slope;        \
    IBD_KERNEL_FORWARD(NS, centred_gradient, ibd_centred_gradient)             \
    IBD_KERNEL_FORWARD(NS, interior_flux_halved, ibd_interior_flux_halved)     \
    IBD_KERNEL_FORWARD(NS, boundary_coefficients, ibd_boundary_coefficients)   \
    IBD_KERNEL_FORWARD(NS, boundary_heat, ibd_boundary_heat)                   \
    IBD_KERNEL_FORWARD(NS, gradient_low, ibd_gradient_low)                     \
    IBD_KERNEL_FORWARD(NS, gradient_high, ibd_gradient_high)                   \
    IBD_KERNEL_FORWARD(NS, second_order_gradient, ibd_second_order_gradient)   \
    IBD_KERNEL_FORWARD(NS, inner_sum, ibd_inner_sum)                           \
    IBD_KERNEL_FORWARD(NS, edge_sum, ibd_edge_sum)                             \
    IBD_KERNEL_FORWARD(NS, face_flux_conducting, ibd_face_flux_conducting)     \
    IBD_KERNEL_FORWARD(NS, boundary_flux_conducting, ibd_boundary_flux_conducting) \
    IBD_KERNEL_FORWARD(NS, stored_heat_increment, ibd_stored_heat_increment)   \
    IBD_KERNEL_FORWARD(NS, surface_temperature, ibd_surface_temperature)       \
    IBD_KERNEL_FORWARD(NS, cell_gradients_inline, ibd_cell_gradients)

template <> struct Kernel<double> { IBD_KERNEL_TABLE(kernel_double) };
template <> struct Kernel<float> { IBD_KERNEL_TABLE(kernel_float) };
#undef IBD_KERNEL_TABLE
#undef IBD_KERNEL_FORWARD

inline int cell_index(int n, int i, int j, int k) { return kernel_double::ibd_cell(n, i, j, k); }
inline int bface_index(int n, int d, int side, int pe, int pf) {
    return kernel_double::ibd_bface(n, d, side, pe, pf);
}

}  // namespace ibd
