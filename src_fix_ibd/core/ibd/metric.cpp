#include "ibd/metric.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "ibd/kernel.hpp"

namespace ibd {

namespace {
// Gauss-Legendre nodes and weights on [-1, 1].
std::vector<std::pair<double, double>> gauss_legendre(int order) {
    if (order <= 1) return {{0.0, 2.0}};
    if (order == 2) return {{-1 / std::sqrt(3.0), 1.0}, {1 / std::sqrt(3.0), 1.0}};
    return {{-std::sqrt(0.6), 5.0 / 9}, {0.0, 8.0 / 9}, {std::sqrt(0.6), 5.0 / 9}};
}
}  // namespace

Metric::Metric(const Shape& unit, int n, const Mat3& k_ratio)
    : unit_(unit), n_(n), k_ratio_(k_ratio) {
    if (n < 4) throw std::invalid_argument("grid " + std::to_string(n) + " must be >= 4");
    const std::string bad = unit.validate();
    if (!bad.empty()) throw std::invalid_argument(bad);
    const double h = 2.0 / n;
    const std::size_t block = static_cast<std::size_t>(n + 1) * n * n;
    kface_d_.assign(9 * block, 0.0);
    barea_d_.assign(6 * static_cast<std::size_t>(n) * n, 0.0);
    vol_.assign(cells(), 0.0);
    for (int d = 0; d < 3; ++d) {
        const int e = (d + 1) % 3, f = (d + 2) % 3;
        for (int pd = 0; pd <= n; ++pd)
            for (int pe = 0; pe < n; ++pe)
                for (int pf = 0; pf < n; ++pf) {
                    Vec3 xi{};
                    xi[d] = -1.0 + pd * h;  // face centre: never a cube corner
                    xi[e] = -1.0 + (pe + 0.5) * h;
                    xi[f] = -1.0 + (pf + 0.5) * h;
                    const Mat3 F = jacobian(unit, xi);
                    const Mat3 kh = transformed_conductivity(F, k_ratio);
                    const std::size_t face = kernel_double::ibd_face(n, pd, pe, pf);
                    kface_d_[(d * 3 + 0) * block + face] = kh[d][d];
                    kface_d_[(d * 3 + 1) * block + face] = kh[d][e];
                    kface_d_[(d * 3 + 2) * block + face] = kh[d][f];
                    if (pd == 0 || pd == n) {
                        // Nanson: dA = |J F^-T N| dA_xi, the norm of column d of cof(F).
                        const Mat3 inv = inverse(F);
                        const double jdet = det(F);
                        double s = 0;
                        for (int r = 0; r < 3; ++r) s += (jdet * inv[d][r]) * (jdet * inv[d][r]);
                        barea_d_[kernel_double::ibd_bface(n, d, pd == n, pe, pf)] =
                            std::sqrt(s) * h * h;
                    }
                }
    }
    // Cell volume: J integrated over the cell by Gauss-Legendre quadrature (exact mapped volume
    // to quadrature accuracy; points stay inside the cell, never on a corner).
    const std::vector<std::pair<double, double>> gauss = gauss_legendre(3);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const Vec3 c = cell_xi(i, j, k);
                double v = 0;
                for (const auto& [x0, w0] : gauss)
                    for (const auto& [x1, w1] : gauss)
                        for (const auto& [x2, w2] : gauss)
                            v += w0 * w1 * w2 *
                                 det(jacobian(unit, {c[0] + 0.5 * h * x0, c[1] + 0.5 * h * x1,
                                                     c[2] + 0.5 * h * x2}));
                vol_[cell_index(n, i, j, k)] = v * h * h * h / 8.0;
            }
    inv_vol_d_.resize(vol_.size());
    for (std::size_t c = 0; c < vol_.size(); ++c) inv_vol_d_[c] = 1.0 / vol_[c];
    inv_vol_f_.assign(inv_vol_d_.begin(), inv_vol_d_.end());
    kface_f_.assign(kface_d_.begin(), kface_d_.end());
    barea_f_.assign(barea_d_.begin(), barea_d_.end());
    // Boundary face centres, tabulated: contact patches look at every face of a particle for
    // every contact and thermal step, and map_to_body costs several pow() per point.
    bcentre_.resize(barea_d_.size());
    bcell_.resize(barea_d_.size());
    for (int d = 0; d < 3; ++d)
        for (int side = 0; side < 2; ++side)
            for (int pe = 0; pe < n; ++pe)
                for (int pf = 0; pf < n; ++pf) {
                    Vec3 xi{};
                    xi[d] = side ? 1.0 : -1.0;
                    xi[(d + 1) % 3] = -1.0 + (pe + 0.5) * h;
                    xi[(d + 2) % 3] = -1.0 + (pf + 0.5) * h;
                    const int bf = kernel_double::ibd_bface(n, d, side, pe, pf);
                    bcentre_[bf] = map_to_body(unit_, xi);
                    int c[3];
                    c[d] = side ? n - 1 : 0;
                    c[(d + 1) % 3] = pe;
                    c[(d + 2) % 3] = pf;
                    bcell_[bf] = static_cast<std::uint32_t>(cell_index(n, c[0], c[1], c[2]));
                }
    total_volume_ = std::accumulate(vol_.begin(), vol_.end(), 0.0);
}

Vec3 Metric::cell_xi(int i, int j, int k) const {
    const double h = this->h();
    return {-1.0 + (i + 0.5) * h, -1.0 + (j + 0.5) * h, -1.0 + (k + 0.5) * h};
}

Vec3 Metric::cell_centre(std::size_t c) const {
    const int n = n_;
    const int i = static_cast<int>(c / (n * n)), j = static_cast<int>((c / n) % n),
              k = static_cast<int>(c % n);
    return map_to_body(unit_, cell_xi(i, j, k));
}

Vec3 Metric::boundary_face_centre(int d, int side, int pe, int pf) const {
    return bcentre_[kernel_double::ibd_bface(n_, d, side, pe, pf)];
}

double Metric::total_volume() const { return total_volume_; }

double Metric::total_boundary_area() const {
    return std::accumulate(barea_d_.begin(), barea_d_.end(), 0.0);
}

std::size_t Metric::bytes() const {
    return (kface_d_.size() + barea_d_.size() + vol_.size() + inv_vol_d_.size() + 3 * bcentre_.size()) *
               sizeof(double) +
           (kface_f_.size() + barea_f_.size() + inv_vol_f_.size()) * sizeof(float);
}

SurfaceLocation locate_surface(const Metric& metric, double scale, const Vec3& body_point) {
    const Vec3 unit_point{body_point[0] / scale, body_point[1] / scale, body_point[2] / scale};
    SurfaceLocation loc;
    loc.xi = map_from_body(metric.unit_shape(), unit_point);
    for (int i = 1; i < 3; ++i)
        if (std::fabs(loc.xi[i]) > std::fabs(loc.xi[loc.d])) loc.d = i;
    loc.side = loc.xi[loc.d] >= 0;
    const int n = metric.n();
    auto index = [n](double v) { return std::clamp(static_cast<int>((v + 1.0) * 0.5 * n), 0, n - 1); };
    loc.pe = index(loc.xi[(loc.d + 1) % 3]);
    loc.pf = index(loc.xi[(loc.d + 2) % 3]);
    int p[3];
    p[loc.d] = loc.side ? n - 1 : 0;
    p[(loc.d + 1) % 3] = loc.pe;
    p[(loc.d + 2) % 3] = loc.pf;
    loc.cell = static_cast<std::size_t>(cell_index(n, p[0], p[1], p[2]));
    return loc;
}

ScaledShape normalise(const Shape& s) {
    const double l = s.largest_semi_axis();
    return {Shape{s.a / l, s.b / l, s.c / l, s.m, s.n2}, l};
}

std::shared_ptr<const Metric> Metric::on_grid(int m) const {
    if (m == n_) throw std::invalid_argument("Metric::on_grid: grid " + std::to_string(m) + " is this metric's");
    struct Siblings {
        std::mutex mutex;
        std::map<int, std::shared_ptr<const Metric>> by_grid;
    };
    Siblings& s = derived_.get<Siblings>();
    std::lock_guard<std::mutex> lock(s.mutex);
    std::shared_ptr<const Metric>& sibling = s.by_grid[m];
    if (!sibling) sibling = std::make_shared<const Metric>(unit_, m, k_ratio_);
    return sibling;
}

std::shared_ptr<const Metric> MetricCache::get(const Shape& unit, int n, const Mat3& k_ratio) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& m : entries_) {
        const Shape& u = m->unit_shape();
        if (m->n() == n && u.a == unit.a && u.b == unit.b && u.c == unit.c && u.m == unit.m &&
            u.xy_exponent() == unit.xy_exponent() && m->k_ratio() == k_ratio)
            return m;
    }
    entries_.push_back(std::make_shared<const Metric>(unit, n, k_ratio));
    return entries_.back();
}

std::size_t MetricCache::size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_.size();
}

void MetricCache::clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.clear();
}

}  // namespace ibd
