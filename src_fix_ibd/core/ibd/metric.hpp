// Metric coefficients of one normalised shape on one grid, computed once and shared by every
// particle of that shape (and of any size: a particle of size L scales them by L, see
// kernels/ibd_kernel.h). docs/method.md section 2.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <type_traits>
#include <typeindex>
#include <vector>

#include "ibd/geometry.hpp"
#include "ibd/object_id.hpp"

namespace ibd {

// Tables derived from one metric alone (sweep tables, contact face corners, step bounds, implicit
// systems, the metric on half or twice the grid), one per type, built on first use and freed with
// the metric: a table can never be handed to another metric (docs/method.md section 8).
// Thread-safe (OpenMP steps particles in parallel); a copied metric starts with none.
class DerivedTables {
public:
    DerivedTables() = default;
    DerivedTables(const DerivedTables&) {}
    DerivedTables& operator=(const DerivedTables&) { return *this; }

    // The table of type T, made by build() the first time (under the lock: a builder may ask
    // for other tables of the same metric, never for T itself).
    template <class T> std::shared_ptr<T> get(const std::function<std::shared_ptr<T>()>& build) {
        std::lock_guard<std::recursive_mutex> lock(mutex_);
        std::shared_ptr<void>& slot = tables_[std::type_index(typeid(T))];
        if (!slot) slot = std::const_pointer_cast<std::remove_const_t<T>>(build());
        return std::static_pointer_cast<T>(slot);
    }
    // A default-constructed T (a keyed store with its own lock, say).
    template <class T> T& get() {
        return *get<T>([] { return std::make_shared<T>(); });
    }
    std::size_t size() const {
        std::lock_guard<std::recursive_mutex> lock(mutex_);
        return tables_.size();
    }

private:
    mutable std::recursive_mutex mutex_;
    std::map<std::type_index, std::shared_ptr<void>> tables_;
};

class Metric {
public:
    // `unit` must have largest semi-axis 1; `k_ratio` is K/k in the body frame (identity when
    // isotropic). n >= 4 cells per direction.
    Metric(const Shape& unit, int n, const Mat3& k_ratio = identity3());

    int n() const { return n_; }
    double h() const { return 2.0 / n_; }
    const Shape& unit_shape() const { return unit_; }
    const Mat3& k_ratio() const { return k_ratio_; }
    std::size_t cells() const { return static_cast<std::size_t>(n_) * n_ * n_; }
    // Serial number of this metric (object_id.hpp): what caches of derived tables key on.
    std::uint64_t id() const { return id_; }

    // Face coefficients Khat (unit shape, K = k_ratio), layout of kernels/ibd_kernel.h.
    template <class Real> const std::vector<Real>& kface() const;
    // Boundary face areas of the unit shape, h^2 included.
    template <class Real> const std::vector<Real>& barea() const;
    // Cell volumes of the unit shape: J at the cell centre times h^3.
    const std::vector<double>& volume() const { return vol_; }
    // 1 / volume(), per precision (the explicit update multiplies by it).
    template <class Real> const std::vector<Real>& inv_volume() const;
    // Cell centre of cell c in the unit-shape body frame.
    Vec3 cell_centre(std::size_t c) const;
    // Centre of boundary face bf (index of kernels/ibd_kernel.h) in the unit-shape body frame.
    Vec3 boundary_face_centre(int d, int side, int pe, int pf) const;
    // All boundary face centres (unit shape) and the cell behind each face, layout of barea.
    const std::vector<Vec3>& boundary_face_centres() const { return bcentre_; }
    const std::vector<std::uint32_t>& boundary_face_cells() const { return bcell_; }
    Vec3 cell_xi(int i, int j, int k) const;

    double total_volume() const;         // unit shape
    double total_boundary_area() const;  // unit shape
    std::size_t bytes() const;

    // Tables derived from this metric (DerivedTables); they live and die with it.
    DerivedTables& derived() const { return derived_; }
    // The metric of the same shape and conductivity ratio on grid m (the error estimate's copies
    // on half or twice the grid), built once and kept by this metric.
    std::shared_ptr<const Metric> on_grid(int m) const;

private:
    Shape unit_;
    int n_;
    Mat3 k_ratio_;
    std::vector<double> kface_d_, barea_d_, vol_;
    std::vector<double> inv_vol_d_;
    std::vector<float> kface_f_, barea_f_, inv_vol_f_;
    std::vector<Vec3> bcentre_;  // boundary face centres, unit shape (layout of barea)
    std::vector<std::uint32_t> bcell_;  // the cell behind each boundary face
    double total_volume_ = 0;
    std::uint64_t id_ = next_object_id();
    mutable DerivedTables derived_;
};

template <> inline const std::vector<double>& Metric::kface<double>() const { return kface_d_; }
template <> inline const std::vector<float>& Metric::kface<float>() const { return kface_f_; }
template <> inline const std::vector<double>& Metric::barea<double>() const { return barea_d_; }
template <> inline const std::vector<double>& Metric::inv_volume<double>() const { return inv_vol_d_; }
template <> inline const std::vector<float>& Metric::inv_volume<float>() const { return inv_vol_f_; }
template <> inline const std::vector<float>& Metric::barea<float>() const { return barea_f_; }

// Where a body-frame point (of a particle of size `scale`) meets the grid: the boundary face of
// the cube closest to it in computational coordinates and the cell behind that face.
struct SurfaceLocation {
    int d = 0, side = 0, pe = 0, pf = 0;  // boundary face (kernels/ibd_kernel.h)
    std::size_t cell = 0;                 // the cell adjacent to it
    Vec3 xi{};                            // computational coordinates of the point
};
SurfaceLocation locate_surface(const Metric& metric, double scale, const Vec3& body_point);

// A particle's shape normalised to largest semi-axis 1, plus its scale L.
struct ScaledShape {
    Shape unit;
    double scale;
};
ScaledShape normalise(const Shape& s);

// Thread-safe cache: one Metric per (normalised shape, grid, conductivity ratio). Owned by whoever
// runs (the fix, ibd-solo, ibd-bench, a test) and passed down; there is no process-wide one.
class MetricCache {
public:
    std::shared_ptr<const Metric> get(const Shape& unit, int n, const Mat3& k_ratio = identity3());
    std::size_t size() const;
    void clear();

private:
    mutable std::mutex mutex_;
    std::vector<std::shared_ptr<const Metric>> entries_;
};

}  // namespace ibd
