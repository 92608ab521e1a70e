// The fused CPU sweep: the residual of kernels/ibd_kernel.h (docs/method.md section 2) computed in one
// pass over x-planes, each interior face flux evaluated once and used by both of its cells,
// with rolling plane buffers (gradients of two planes, x-face fluxes of two faces) so that one
// particle's working set stays in L2. It gives the same numbers as apply_residual, bit for bit in
// a build without FMA contraction (same operands, same operation order per cell; only the loop
// structure and the reuse differ), which tests/core/test_sweep.cpp asserts. docs/perf.md
// describes the layout and the timings.
//
// Forward Euler uses it in place (EulerSweep::substep): a plane is updated as soon as no later
// plane needs its old values, so a sub-step reads and writes the field once. Each plane is done
// a few rows at a time (sweep_block_rows), the residual and update one row behind the fluxes.
//
// Scratch lives in one workspace per thread (never per particle); the re-laid coefficient table
// is one per metric and precision (sweep_table, cached while the metric lives).
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

#include "ibd/aligned.hpp"
#include "ibd/metric.hpp"
#include "ibd/operator.hpp"
#include "ibd/solver.hpp"

namespace ibd {

// Face coefficients of one metric, re-laid so that every loop of the sweep reads contiguous
// arrays indexed like the cells of a plane: per x-plane p one block of
//   X: face p+1 (between planes p and p+1), 3 arrays of n*n, index j*n + k;
//   Y: the face below cell (j, k) in y (jj = j), 3 arrays of (n+1)*n, index j*n + k;
//   Z: the face below cell (j, k) in z (kk = k >= 1), 3 arrays of n*n, index j*n + k;
// the three arrays being Khat_dd, Khat_de / 2, Khat_df / 2 (halving is exact, so the flux
// Khat_dd dT + (Khat_de/2) sum_e + (Khat_df/2) sum_f equals ibd_interior_flux bit for bit).
template <class Real> class SweepTable {
public:
    explicit SweepTable(const Metric& metric);
    int n() const { return n_; }
    std::size_t plane_stride() const { return stride_; }
    const Real* plane(int p) const { return coef_.data() + p * stride_; }
    std::size_t x_offset() const { return 0; }
    std::size_t y_offset() const { return 3 * static_cast<std::size_t>(n_) * n_; }
    std::size_t z_offset() const { return y_offset() + 3 * static_cast<std::size_t>(n_ + 1) * n_; }
    // 1 / cell volume (Metric::inv_volume), aligned like the sweep's other arrays.
    const Real* inv_volume() const { return inv_vol_.data(); }
    std::size_t bytes() const { return (coef_.size() + inv_vol_.size()) * sizeof(Real); }

private:
    int n_;
    std::size_t stride_;
    AlignedVector<Real> coef_;
    AlignedVector<Real> inv_vol_;
};

// The table of `metric`, built once and shared while the metric lives (thread-safe).
template <class Real>
std::shared_ptr<const SweepTable<Real>> sweep_table(const std::shared_ptr<const Metric>& metric);

// r[c] = heat gained by cell c, W (sources excluded): apply_residual, bit for bit.
template <class Real>
void sweep_residual(const SweepTable<Real>& table, const OperatorView<Real>& op, const Real* t,
                    Real* r);

// Particles swept together by EulerSweepGroup (their per-particle scratch, ~40 n^2 numbers
// each, is the calling thread's, so a thread holds at most this many).
constexpr int kSweepGroup = 4;

// How many particles of grid n to sweep together: as many (up to kSweepGroup) as keep one
// plane's working set of each (about 14 n^2 numbers: T of three planes, gradients of two, face
// fluxes, residual) within ~512 KiB of L2. Measured at n = 32, double: 4 is ~5-10% faster than 1,
// 8 is slower (docs/perf.md).
inline int sweep_group_size(int n, std::size_t real_bytes) {
    const std::size_t per = 14 * static_cast<std::size_t>(n) * n * real_bytes;
    const std::size_t k = (512u << 10) / (per > 0 ? per : 1);
    return k < 1 ? 1 : (k > static_cast<std::size_t>(kSweepGroup) ? kSweepGroup : static_cast<int>(k));
}

// Cells of a plane swept at a time, rounded down to whole rows: the gradients, face fluxes and
// residual of a few rows stay in L1 between the loops that write and read them, and the rows'
// coefficients stay there for every particle of a group. Measured at n = 32 (docs/perf.md).
constexpr int kSweepBlockCells = 256;
// Rows per block of grid n (1 .. n).
int sweep_block_rows(int n);
// Sets the cells per block (0: kSweepBlockCells) for every later sweep; for tests and
// measurements (the numbers do not depend on it).
void set_sweep_block_cells(int cells);

// Forward Euler sub-steps of up to kSweepGroup particles of one metric, in place:
//     t[c] += scale * (residual[c] + sources at c) * inv_vol[c]
// the same operation sequence per particle as advance_euler with Stepper::residual
// (integrators.cpp, stepper.cpp). The sweep goes plane by plane through all particles of the
// group, so each plane's coefficients are read from memory once per group. The boundary
// coefficients of each particle are prepared once in the calling thread's workspace; at most one
// group (or EulerSweep) per thread may be in use at a time.
template <class Real> class EulerSweepGroup {
public:
    explicit EulerSweepGroup(const SweepTable<Real>& table) : table_(table) {}
    // Adds a particle (inv_vol: table.inv_volume() or the metric's); returns its slot, or -1
    // when the group is full.
    int add(const OperatorView<Real>& op, const Real* inv_vol, Real scale,
            const std::vector<PointSource>& sources);
    int size() const { return count_; }
    // One sub-step of every particle, fields[i] the field of slot i; heat[i] = boundary heat
    // rate of slot i before the step, W (the face heats of boundary_heat_rate, summed in four
    // partial sums).
    void substep(Real* const* fields, double* heat);

private:
    struct Member {
        OperatorView<Real> op;
        const Real* inv_vol = nullptr;
        Real scale = 0;
    };
    const SweepTable<Real>& table_;
    Member member_[kSweepGroup];
    int count_ = 0;
};

// One particle: a group of one.
template <class Real> class EulerSweep {
public:
    EulerSweep(const SweepTable<Real>& table, const OperatorView<Real>& op, const Real* inv_vol,
               Real scale, const std::vector<PointSource>& sources);
    // One sub-step; returns the boundary heat rate of the field before the step, W.
    double substep(Real* t);

private:
    EulerSweepGroup<Real> group_;
};

// Floating-point operations of one interior cell update of the sweep (gradients 6, three face
// fluxes 8 each, residual 6, update 3), for throughput reports.
constexpr int kSweepFlopsPerCell = 39;

}  // namespace ibd
