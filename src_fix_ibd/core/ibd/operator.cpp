#include "ibd/operator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include "ibd/kernel.hpp"

namespace ibd {

template <class Real>
OperatorView<Real> make_view(const Metric& metric, const PatchMap& map, const Real* patch,
                             double k, double scale) {
    OperatorView<Real> v;
    v.n = metric.n();
    v.kface = metric.kface<Real>().data();
    v.barea = metric.barea<Real>().data();
    v.bpatch = map.ids().data();
    v.patch = patch;
    v.flux_scale = static_cast<Real>(k * scale * metric.h());
    v.area_scale = static_cast<Real>(scale * scale);
    v.metric_id = metric.id();
    v.map_id = map.id();
    v.metric = &metric;
    return v;
}

template <class Real>
void apply_residual(const OperatorView<Real>& op, const Real* t, Real* g, Real* r, bool parallel) {
    const int n = op.n;
#pragma omp parallel if (parallel)
    {
#pragma omp for schedule(static)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k)
                    Kernel<Real>::cell_gradients(n, i, j, k, t, op.bpatch, op.patch, g);
#pragma omp for schedule(static)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k)
                    r[cell_index(n, i, j, k)] = Kernel<Real>::cell_residual(
                        n, i, j, k, t, g, op.kface, op.barea, op.bpatch, op.patch, op.flux_scale,
                        op.area_scale);
    }
}

namespace {
// Every boundary face in the order (d, side, pe, pf) of ibd_bface, with the index arithmetic of
// ibd_cell_boundary_flux hoisted out of the loops: fn(bf, kdd, cell) with bf the boundary-face
// index, kdd the offset of its Khat_dd in kface and cell the adjacent cell. The fix evaluates
// the sums below for every particle and thermal step (its heat-rate and surface columns).
template <class Fn> void for_each_boundary_face_indexed(int n, Fn&& fn) {
    const std::size_t block = static_cast<std::size_t>(n + 1) * n * n;
    const std::size_t nn = static_cast<std::size_t>(n) * n;
    for (int d = 0; d < 3; ++d) {
        const std::size_t se = kernel_double::ibd_stride(n, (d + 1) % 3);
        const std::size_t sf = kernel_double::ibd_stride(n, (d + 2) % 3);
        for (int side = 0; side < 2; ++side) {
            const std::size_t k0 = (d * 3) * block + side * n * nn;  // ibd_face(n, side n, 0, 0)
            const std::size_t bf0 = (d * 2 + side) * nn;
            const std::size_t c0 = side ? (n - 1) * kernel_double::ibd_stride(n, d) : 0;
            for (int pe = 0; pe < n; ++pe)
                for (int pf = 0; pf < n; ++pf) {
                    const std::size_t tangential = pe * static_cast<std::size_t>(n) + pf;
                    fn(bf0 + tangential, k0 + tangential, c0 + pe * se + pf * sf);
                }
        }
    }
}
}  // namespace

template <class Real> double boundary_heat_rate(const OperatorView<Real>& op, const Real* t) {
    double sum = 0;  // the same faces, order and arithmetic as ibd_cell_boundary_flux: same bits
    for_each_boundary_face_indexed(op.n, [&](std::size_t bf, std::size_t kdd, std::size_t cell) {
        const Real* q = op.patch + IBD_PATCH_STRIDE * op.bpatch[bf];
        sum += Kernel<Real>::boundary_flux(static_cast<int>(q[0]), q[1], q[2], q[3], op.kface[kdd],
                                           op.barea[bf], t[cell], op.flux_scale, op.area_scale);
    });
    return sum;
}

template <class Real>
double surface_mean_temperature(const OperatorView<Real>& op, const Real* t) {
    double weighted = 0, area = 0;
    for_each_boundary_face_indexed(op.n, [&](std::size_t bf, std::size_t kdd, std::size_t cell) {
        const Real* q = op.patch + IBD_PATCH_STRIDE * op.bpatch[bf];
        const double a = op.barea[bf];
        weighted += a * Kernel<Real>::surface_temperature(static_cast<int>(q[0]), q[1], q[2], q[3], op.kface[kdd],
                                                          op.barea[bf], t[cell], op.flux_scale, op.area_scale);
        area += a;
    });
    return weighted / area;
}

void SparseOperator::multiply(const double* x, double* y) const {
    for (int r = 0; r < rows; ++r) {
        double s = 0;
        for (int p = row_ptr[r]; p < row_ptr[r + 1]; ++p) s += val[p] * x[col[p]];
        y[r] = s;
    }
}

SparseOperator assemble(const OperatorView<double>& op) {
    // Coefficients are read off the kernel itself (one formula): with the boundary data set to
    // zero the residual is linear, and the column of cell j is the residual of a unit field at j.
    // A unit value at j changes the gradients of the cells up to two away along one axis (the
    // second-order one-sided gradients next to the boundary) and the residuals of their face
    // neighbours: offsets up to 2 per axis and 3 in all.
    const int n = op.n;
    const int cells = n * n * n;
    SparseOperator out;
    out.rows = cells;
    int npatch = 0;
    for (int f = 0; f < 6 * n * n; ++f) npatch = std::max(npatch, int(op.bpatch[f]) + 1);
    std::vector<double> zero_patch(op.patch, op.patch + IBD_PATCH_STRIDE * npatch);
    for (int p = 0; p < npatch; ++p) {
        zero_patch[p * IBD_PATCH_STRIDE + 1] = 0;  // value
        zero_patch[p * IBD_PATCH_STRIDE + 3] = 0;  // t_inf
    }
    OperatorView<double> lin = op;
    lin.patch = zero_patch.data();

    std::vector<double> unit(cells, 0.0), grad(3 * static_cast<std::size_t>(cells), 0.0);
    std::vector<std::vector<std::pair<int, double>>> rows(cells);
    auto neighbourhood = [n](int i, int j, int k, auto&& fn) {
        for (int di = -2; di <= 2; ++di)
            for (int dj = -2; dj <= 2; ++dj)
                for (int dk = -2; dk <= 2; ++dk) {
                    if (std::abs(di) + std::abs(dj) + std::abs(dk) > 3) continue;
                    const int a = i + di, b = j + dj, c = k + dk;
                    if (a < 0 || b < 0 || c < 0 || a >= n || b >= n || c >= n) continue;
                    fn(a, b, c);
                }
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const int c = cell_index(n, i, j, k);
                unit[c] = 1.0;
                // Gradients are nonzero only next to c; the residual only next to those.
                neighbourhood(i, j, k, [&](int a, int b, int cc) {
                    kernel_double::ibd_cell_gradients(n, a, b, cc, unit.data(), lin.bpatch,
                                                      lin.patch, grad.data());
                });
                neighbourhood(i, j, k, [&](int a, int b, int cc) {
                    const double v = kernel_double::ibd_cell_residual(
                        n, a, b, cc, unit.data(), grad.data(), lin.kface, lin.barea, lin.bpatch,
                        lin.patch, lin.flux_scale, lin.area_scale);
                    if (v != 0.0) rows[cell_index(n, a, b, cc)].push_back({c, v});
                });
                neighbourhood(i, j, k, [&](int a, int b, int cc) {
                    for (int d = 0; d < 3; ++d) grad[d * cells + cell_index(n, a, b, cc)] = 0.0;
                });
                unit[c] = 0.0;
            }
    out.row_ptr.assign(1, 0);
    for (auto& row : rows) {
        std::sort(row.begin(), row.end());
        for (const auto& [c, v] : row) {
            out.col.push_back(c);
            out.val.push_back(v);
        }
        out.row_ptr.push_back(static_cast<int>(out.col.size()));
    }
    out.affine.assign(cells, 0.0);
    apply_residual(op, unit.data(), grad.data(), out.affine.data());  // unit is zero again
    return out;
}

RateBounds rate_bounds_unit(const Metric& metric, const Boundary& boundary, double h_scale) {
    // Kept by the metric (DerivedTables), keyed by the patch map's serial number, the patch
    // types and the rounded Biot numbers: everything else scales exactly with k / (rho c_p L^2).
    const std::vector<double> patch = boundary.packed_for_bound(h_scale);
    using Key = std::tuple<std::uint64_t, std::vector<double>>;
    struct Bounds {
        std::mutex mutex;
        std::map<Key, RateBounds> by_boundary;
    };
    Bounds& store = metric.derived().get<Bounds>();
    std::mutex& mutex = store.mutex;
    std::map<Key, RateBounds>& cache = store.by_boundary;
    std::vector<double> types;
    for (std::size_t p = 0; p < boundary.values.size(); ++p) {
        types.push_back(patch[p * IBD_PATCH_STRIDE]);
        types.push_back(patch[p * IBD_PATCH_STRIDE + 2]);
    }
    Key key{boundary.map->id(), types};
    {
        std::lock_guard<std::mutex> lock(mutex);
        auto it = cache.find(key);
        if (it != cache.end()) return it->second;
    }
    const OperatorView<double> op = make_view<double>(metric, *boundary.map, patch.data(), 1.0, 1.0);
    const SparseOperator a = assemble(op);
    const std::vector<double>& inv_vol = metric.inv_volume<double>();
    RateBounds bounds;
    for (int r = 0; r < a.rows; ++r) {
        double sum = 0, diag = 0;
        for (int p = a.row_ptr[r]; p < a.row_ptr[r + 1]; ++p) {
            sum += std::fabs(a.val[p]);
            if (a.col[p] == r) diag = std::fabs(a.val[p]);
        }
        bounds.gershgorin = std::max(bounds.gershgorin, sum * inv_vol[r]);
        bounds.diagonal = std::max(bounds.diagonal, diag * inv_vol[r]);
    }
    std::lock_guard<std::mutex> lock(mutex);
    cache[key] = bounds;
    return bounds;
}

StepLimits step_limits(const Metric& metric, const Boundary& boundary, double k, double alpha,
                       double scale) {
    const RateBounds b = rate_bounds_unit(metric, boundary, scale / k);
    const double to_physical = alpha / (scale * scale);
    return {2.0 / (b.gershgorin * to_physical), 1.0 / (b.diagonal * to_physical)};
}

#define IBD_INSTANTIATE(Real)                                                                  \
    template OperatorView<Real> make_view<Real>(const Metric&, const PatchMap&, const Real*,   \
                                                double, double);                               \
    template void apply_residual<Real>(const OperatorView<Real>&, const Real*, Real*, Real*, bool); \
    template double boundary_heat_rate<Real>(const OperatorView<Real>&, const Real*);          \
    template double surface_mean_temperature<Real>(const OperatorView<Real>&, const Real*);
IBD_INSTANTIATE(double)
IBD_INSTANTIATE(float)
#undef IBD_INSTANTIATE

}  // namespace ibd
