// The fused sweep (sweep.hpp). Every number here is computed by the functions of
// kernels/ibd_kernel.h, with the same operands and the same order of operations per cell as
// ibd_cell_residual:
//   gradients      centred (h dT/dxi = (T+ - T-) / 2), ibd_gradient_low / ibd_gradient_high,
//   face fluxes    ibd_interior_flux_halved (Khat_de / 2, Khat_df / 2 from the table),
//   inner cells    ibd_inner_sum, other cells ibd_edge_sum (boundary faces 0, plus the
//                  boundary heats in the order x, y, z),
//   boundary heat  ibd_boundary_heat of ibd_boundary_coefficients (prepared per particle).
// The file is compiled with -ffp-contract=off (src_fix_ibd/CMakeLists.txt), so no clone fuses a
// multiply and an add: the vectorised loops round exactly as the scalar kernel does, and the
// default build gives the same bits as apply_residual (tests/core/test_sweep.cpp).
#include "ibd/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <utility>

#include "ibd/kernel.hpp"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__) && \
    !defined(IBD_NO_CLONES)
// One binary for any x86-64: the loader picks the AVX-512 or AVX2 copy where the CPU has it,
// else the SSE2 one. All copies give the same numbers (no reductions, no contraction).
#define IBD_SWEEP_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define IBD_SWEEP_CLONES
#endif
#if defined(__GNUC__)
#define IBD_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define IBD_ALWAYS_INLINE inline
#endif

namespace ibd {

template <class Real> SweepTable<Real>::SweepTable(const Metric& metric) : n_(metric.n()) {
    const int n = n_;
    const std::size_t nn = static_cast<std::size_t>(n) * n;
    const std::size_t block = (n + 1) * nn;
    stride_ = 6 * nn + 3 * static_cast<std::size_t>(n + 1) * n;
    coef_.assign(n * stride_, Real(0));
    const std::vector<Real>& iv = metric.inv_volume<Real>();
    inv_vol_.assign(iv.begin(), iv.end());
    const std::vector<Real>& kf = metric.kface<Real>();
    const Real half = Real(0.5);
    auto k = [&](int d, int c, int face) {
        const Real v = kf[(d * 3 + c) * block + face];
        return c == 0 ? v : half * v;
    };
    for (int p = 0; p < n; ++p) {
        Real* b = coef_.data() + p * stride_;
        for (int c = 0; c < 3; ++c) {
            Real* x = b + x_offset() + c * nn;
            Real* y = b + y_offset() + c * (n + 1) * n;
            Real* z = b + z_offset() + c * nn;
            for (int j = 0; j < n; ++j)
                for (int q = 0; q < n; ++q) {
                    if (p + 1 < n) x[j * n + q] = k(0, c, kernel_double::ibd_face(n, p + 1, j, q));
                    // y face jj = j between rows j-1 and j at z index q; z face kk = q in row j
                    y[j * n + q] = k(1, c, kernel_double::ibd_face(n, j, q, p));
                    if (q > 0) z[j * n + q] = k(2, c, kernel_double::ibd_face(n, q, p, j));
                }
        }
    }
}

template <class Real>
std::shared_ptr<const SweepTable<Real>> sweep_table(const std::shared_ptr<const Metric>& metric) {
    // Kept by the metric (DerivedTables): freed with it, never handed to another.
    const Metric& m = *metric;
    return m.derived().get<const SweepTable<Real>>(
        [&m] { return std::make_shared<const SweepTable<Real>>(m); });
}

namespace {

// Where the workspace keeps boundary face (d, side, pe, pf): the kernel's bface index, except
// that y faces are stored [side][x][z] so that a row of the sweep reads them contiguously.
inline int bslot(int n, int d, int side, int pe, int pf) {
    return d == 1 ? ((2 + side) * n + pf) * n + pe : kernel_double::ibd_bface(n, d, side, pe, pf);
}

std::atomic<int> block_cells_setting{0};

}  // namespace

void set_sweep_block_cells(int cells) { block_cells_setting = cells > 0 ? cells : 0; }

int sweep_block_rows(int n) {
    const int set = block_cells_setting.load(std::memory_order_relaxed);
    const int cells = set > 0 ? set : kSweepBlockCells;
    return std::max(1, std::min(n, cells / std::max(1, n)));
}

namespace {

// A scratch array starting `lines` cache lines into its allocation. The workspace's arrays are
// n^2 numbers long (8 KiB at 32^3 double), so without the shifts they all start at the same
// address modulo 4 KiB, like the field's planes and the coefficient table's arrays: then each
// store of a loop (fluxes, gradients, residual) sits at the same low 12 address bits as the next
// loads at the same index in the other arrays, which the core's memory disambiguation treats as
// a possible dependence (4K aliasing) and can stall on (docs/perf.md).
template <class T> class ShiftedArray {
public:
    void assign(std::size_t count, T value, int lines) {
        shift_ = static_cast<std::size_t>(lines) * (64 / sizeof(T));
        v_.assign(count + shift_, value);
    }
    T* data() { return v_.data() + shift_; }
    const T* data() const { return v_.data() + shift_; }
    T& operator[](std::size_t i) { return v_[shift_ + i]; }
    const T& operator[](std::size_t i) const { return v_[shift_ + i]; }
    std::size_t size() const { return v_.size() - shift_; }

private:
    AlignedVector<T> v_;
    std::size_t shift_ = 0;
};

// Per-thread scratch, sized for the grid in use (a few n^2 numbers; never per particle).
template <class Real> struct Workspace {
    int n = 0;
    ShiftedArray<Real> g;       // gradients of two planes: [parity][gx, gy, gz][n^2]
    ShiftedArray<Real> gxlast;  // x gradients of plane n-1, taken before planes n-3.. advance
    ShiftedArray<Real> fx;      // x-face fluxes of the low and high face of a plane: [2][n^2]
    ShiftedArray<Real> zero;    // n^2 zeros (boundary x faces)
    ShiftedArray<Real> fy;      // y-face fluxes of a plane, low face of cell c at c: (n+1) n
    ShiftedArray<Real> fz;      // z-face fluxes of a plane, low face of cell c at c: n^2 + 1
    ShiftedArray<Real> rp;      // residual of a plane
    ShiftedArray<Real> bsum;    // boundary heat of the cells of a plane (boundary planes)
    AlignedVector<Real> brow;    // boundary heat of the cells of a row
    AlignedVector<Real> bflux;   // heat through each boundary face this sweep, 6 n^2 (ledger)
    // Boundary face data of the particle, 6 n^2 each: heat = coef (target - T_P) + q; Dirichlet
    // faces (dir = 1) enter the tangential gradients at `target`, half a cell away.
    AlignedVector<Real> bcoef, btarget, bq;
    AlignedVector<unsigned char> bdir;
    std::vector<std::pair<std::size_t, Real>> src;  // point sources sorted by cell (stable)
    // position of a sweep in progress
    const Real* fxl = nullptr;  // x fluxes of the low face of the current plane
    std::size_t next_src = 0;

    void resize(int grid) {
        if (grid == n) return;
        n = grid;
        const std::size_t nn = static_cast<std::size_t>(n) * n;
        // shifts of 3 .. 17 lines: distinct, and none a multiple of 64 lines (4 KiB)
        g.assign(6 * nn, Real(0), 3);
        gxlast.assign(nn, Real(0), 5);
        fx.assign(2 * nn, Real(0), 7);
        zero.assign(nn, Real(0), 0);
        fy.assign((n + 1) * n, Real(0), 9);  // faces 0 and n stay 0
        fz.assign(nn + 1, Real(0), 11);      // faces k = 0 (and the last one) stay 0
        rp.assign(nn, Real(0), 13);
        bsum.assign(nn, Real(0), 15);
        brow.assign(n, Real(0));
        bflux.assign(6 * nn, Real(0));
        bcoef.assign(6 * nn, Real(0));
        btarget.assign(6 * nn, Real(0));
        bq.assign(6 * nn, Real(0));
        bdir.assign(6 * nn, 0);
    }

    // The boundary faces of the particle `op` as coef / target / q (ibd_boundary_coefficients)
    // and whether each is a Dirichlet face (ibd_tangent_gradient).
    void prepare(const OperatorView<Real>& op) {
        resize(op.n);
        const std::size_t nn = static_cast<std::size_t>(n) * n, block = (n + 1) * nn;
        for (int d = 0; d < 3; ++d)
            for (int side = 0; side < 2; ++side) {
                // ibd_face(n, side n, pe, pf) = side n^3 + pe n + pf
                const Real* kd = op.kface + (d * 3) * block + side * n * nn;
                const int f0 = kernel_double::ibd_bface(n, d, side, 0, 0);
                for (int pe = 0; pe < n; ++pe)
                    for (int pf = 0; pf < n; ++pf) {
                        const int e = pe * n + pf, f = f0 + e, bf = bslot(n, d, side, pe, pf);
                        const Real* q = op.patch + IBD_PATCH_STRIDE * op.bpatch[f];
                        const int type = static_cast<int>(q[0]);
                        bdir[bf] = type == IBD_BC_DIRICHLET;
                        Kernel<Real>::boundary_coefficients(type, q[1], q[2], q[3], kd[e], op.barea[f],
                                                            op.flux_scale, op.area_scale, &bcoef[bf],
                                                            &btarget[bf], &bq[bf]);
                    }
            }
    }

    void set_sources(const std::vector<PointSource>& sources) {
        src.clear();
        for (const PointSource& s : sources) src.push_back({s.cell, static_cast<Real>(s.watts)});
        std::stable_sort(src.begin(), src.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
    }
};

// Workspace `slot` of the calling thread (one per particle of a group, kSweepGroup at most).
template <class Real> Workspace<Real>& workspace(int slot = 0) {
    thread_local Workspace<Real> ws[kSweepGroup];
    return ws[slot];
}

// Arguments of one sweep (plain pointers, so the cloned row kernels see restrict-able arrays).
// N > 0: the grid is N, a compile-time constant, so that the arrays of a plane sit at constant
// offsets from a few base registers (the face-flux loop reads 22 arrays; with a run-time n
// their pointers spill).
template <class Real, int N = 0> struct SweepArgs {
    int n;
    const Real* table;
    std::size_t stride, yoff, zoff;
    Real flux_scale;
    Real* t;              // field (updated in place when `out` is null)
    Real* out;            // residual output, or null for the Euler update
    const Real* inv_vol;  // Euler only
    Real scale;           // Euler only
    Workspace<Real>* ws;

    int grid() const { return N > 0 ? N : n; }
    // SweepTable's layout (plane_stride, y_offset, z_offset) for grid N
    std::size_t plane_stride() const { return N > 0 ? 6 * N * N + 3 * (N + 1) * N : stride; }
    std::size_t y_offset() const { return N > 0 ? 3 * N * N : yoff; }
    std::size_t z_offset() const { return N > 0 ? 3 * N * N + 3 * (N + 1) * N : zoff; }
    template <int M> SweepArgs<Real, M> fixed() const {
        return {n, table, stride, yoff, zoff, flux_scale, t, out, inv_vol, scale, ws};
    }
};

// One boundary cell's per-index gradient (ibd_tangent_gradient): t0 the cell, t1 and t2 one and
// two cells inward, Dirichlet faces at `tb`; first order where ibd_second_order_gradient says so.
template <class Real>
IBD_ALWAYS_INLINE Real low_gradient(bool second, bool dirichlet, Real tb, Real t0, Real t1, Real t2) {
    return Kernel<Real>::gradient_low(second, dirichlet, tb, t0, t1, t2);
}
template <class Real>
IBD_ALWAYS_INLINE Real high_gradient(bool second, bool dirichlet, Real tb, Real t0, Real t1, Real t2) {
    return Kernel<Real>::gradient_high(second, dirichlet, tb, t0, t1, t2);
}

// x gradients of the last plane (n - 1). They read planes n-2 and n-3, which the in-place
// sweep has advanced by the time plane n-1 is reached, so they are taken at the start.
template <class Real, int N> IBD_ALWAYS_INLINE void last_plane_x_gradients(const SweepArgs<Real, N>& a) {
    const int n = a.grid(), nn = n * n;
    Workspace<Real>& ws = *a.ws;
    const Real* __restrict tq = a.t + static_cast<std::size_t>(n - 1) * nn;
    const Real* __restrict tm = n >= 2 ? tq - nn : tq;
    const Real* __restrict tmm = n >= 3 ? tq - 2 * nn : tq;
    const int b0 = kernel_double::ibd_bface(n, 0, 1, 0, 0);
    for (int c = 0; c < nn; ++c)
        ws.gxlast[c] = high_gradient(kernel_double::ibd_second_order_gradient(n, c / n, c % n), ws.bdir[b0 + c] != 0,
                                     ws.btarget[b0 + c], tq[c], tm[c], tmm[c]);
}

// Gradients of rows [j0, j1) of plane q (ibd_cell_gradients): centred differences inside, the
// boundary faces' second-order one-sided or Dirichlet differences next to them.
template <class Real, int N>
IBD_ALWAYS_INLINE void plane_gradients(const SweepArgs<Real, N>& a, int q, int j0, int j1) {
    const int n = a.grid(), nn = n * n, c0 = j0 * n, c1 = j1 * n;
    Workspace<Real>& ws = *a.ws;
    const Real* __restrict tq = a.t + static_cast<std::size_t>(q) * nn;
    Real* __restrict gx = ws.g.data() + (q & 1) * 3 * nn;
    Real* __restrict gy = gx + nn;
    Real* __restrict gz = gx + 2 * nn;
    const Real* __restrict bt = ws.btarget.data();
    const unsigned char* __restrict dir = ws.bdir.data();
    // Neighbours two cells inward exist from 3 cells on; below, t2 is not read.
    const int two = n >= 3 ? 2 : 0;
    if (q > 0 && q < n - 1) {
#pragma omp simd
        for (int c = c0; c < c1; ++c) gx[c] = Kernel<Real>::centred_gradient(tq[c - nn], tq[c + nn]);
    } else if (q == 0) {
        const int b0 = kernel_double::ibd_bface(n, 0, 0, 0, 0);
        for (int c = c0; c < c1; ++c)
            gx[c] = low_gradient(kernel_double::ibd_second_order_gradient(n, c / n, c % n), dir[b0 + c] != 0,
                                 bt[b0 + c], tq[c], tq[c + nn], tq[c + two * nn]);
    } else {
        for (int c = c0; c < c1; ++c) gx[c] = ws.gxlast[c];
    }
    const int ya = std::max(n, c0), yb = std::min(nn - n, c1);
#pragma omp simd
    for (int c = ya; c < yb; ++c) gy[c] = Kernel<Real>::centred_gradient(tq[c - n], tq[c + n]);
    // rows 0 and n-1: the y boundary faces; tangential directions z (k) and x (q)
    if (j0 == 0) {
        const int fl = bslot(n, 1, 0, 0, q);
        for (int k = 0; k < n; ++k)
            gy[k] = low_gradient(kernel_double::ibd_second_order_gradient(n, k, q), dir[fl + k] != 0, bt[fl + k],
                                 tq[k], tq[k + n], tq[k + two * n]);
    }
    if (j1 == n) {
        const int fh = bslot(n, 1, 1, 0, q), ch = nn - n;
        for (int k = 0; k < n; ++k)
            gy[ch + k] = high_gradient(kernel_double::ibd_second_order_gradient(n, k, q), dir[fh + k] != 0,
                                       bt[fh + k], tq[ch + k], tq[ch + k - n], tq[ch + k - two * n]);
    }
    const int za = std::max(1, c0), zb = std::min(nn - 1, c1);
#pragma omp simd
    for (int c = za; c < zb; ++c) gz[c] = Kernel<Real>::centred_gradient(tq[c - 1], tq[c + 1]);
    for (int j = j0; j < j1; ++j) {  // z faces: tangential directions x (q) and y (j)
        const bool second = kernel_double::ibd_second_order_gradient(n, q, j);
        const int ca = j * n, lo_f = kernel_double::ibd_bface(n, 2, 0, q, j);
        gz[ca] = low_gradient(second, dir[lo_f] != 0, bt[lo_f], tq[ca], tq[ca + 1], tq[ca + two]);
        const int cb = j * n + n - 1, hi_f = kernel_double::ibd_bface(n, 2, 1, q, j);
        gz[cb] = high_gradient(second, dir[hi_f] != 0, bt[hi_f], tq[cb], tq[cb - 1], tq[cb - two]);
    }
}

// The face fluxes of rows [j0, j1) of plane p in one pass (ibd_interior_flux), each face once:
//   fx[c]: x face above cell c (towards plane p+1; e = y, f = z), when WithX,
//   fy[c]: y face below cell c (e = z, f = x), rows 1 .. n-1,
//   fz[c]: z face below cell c (e = x, f = y), k >= 1; fz[j n] = 0 (boundary faces).
// One loop reads each of T and the gradients once for the three directions. The y faces below
// row j0 read row j0 - 1 of plane p, which must still hold its old values.
template <bool WithX, class Real, int N>
IBD_ALWAYS_INLINE void plane_fluxes(const SweepArgs<Real, N>& a, int p, Real* __restrict fx, int j0, int j1) {
    const int n = a.grid(), nn = n * n;
    Workspace<Real>& ws = *a.ws;
    // One base pointer each for the coefficients, T, the gradients of planes p and p+1 and the
    // three flux arrays; the arrays behind a base at offsets that are constants for a fixed grid.
    const Real* __restrict t = a.t + static_cast<std::size_t>(p) * nn;  // t[c + nn]: plane p+1
    const Real* __restrict g = ws.g.data() + (p & 1) * 3 * nn;         // gx, gy, gz at 0, nn, 2 nn
    const Real* __restrict h = ws.g.data() + ((p + 1) & 1) * 3 * nn;   // plane p+1
    const Real* __restrict k = a.table + p * a.plane_stride();
    const std::size_t ny = (n + 1) * n, y0 = a.y_offset(), z0 = a.z_offset();
    const int gy = nn, gz = 2 * nn;
    Real* __restrict fy = ws.fy.data();
    Real* __restrict fz = ws.fz.data();
    if (j0 == 0) {  // row 0: no y face below
        for (int c = 0; c < n; ++c)
            if (WithX)
                fx[c] = Kernel<Real>::interior_flux_halved(k[c], k[c + nn], k[c + 2 * nn], t[c], t[c + nn], g[c + gy],
                                                           h[c + gy], g[c + gz], h[c + gz]);
#pragma omp simd
        for (int c = 1; c < n; ++c)
            fz[c] = Kernel<Real>::interior_flux_halved(k[c + z0], k[c + z0 + nn], k[c + z0 + 2 * nn], t[c - 1], t[c],
                                                       g[c - 1], g[c], g[c + gy - 1], g[c + gy]);
    }
    const int ca = std::max(n, j0 * n), cb = j1 * n;
#pragma omp simd
    for (int c = ca; c < cb; ++c) {
        if (WithX)
            fx[c] = Kernel<Real>::interior_flux_halved(k[c], k[c + nn], k[c + 2 * nn], t[c], t[c + nn], g[c + gy],
                                                       h[c + gy], g[c + gz], h[c + gz]);
        fy[c] = Kernel<Real>::interior_flux_halved(k[c + y0], k[c + y0 + ny], k[c + y0 + 2 * ny], t[c - n], t[c],
                                                   g[c + gz - n], g[c + gz], g[c - n], g[c]);
        fz[c] = Kernel<Real>::interior_flux_halved(k[c + z0], k[c + z0 + nn], k[c + z0 + 2 * nn], t[c - 1], t[c],
                                                   g[c - 1], g[c], g[c + gy - 1], g[c + gy]);
    }
    for (int j = j0; j < j1; ++j) fz[j * n] = Real(0);
}

// Heat of boundary face bf into a cell at temperature tp (ibd_boundary_flux), stored for the
// ledger.
template <class Real> IBD_ALWAYS_INLINE Real boundary_heat(Workspace<Real>& ws, int bf, Real tp) {
    const Real v = Kernel<Real>::boundary_heat(ws.bcoef[bf], ws.btarget[bf], ws.bq[bf], tp);
    ws.bflux[bf] = v;
    return v;
}

// Heats of the n y boundary faces of a row (slots f .. f+n), added to acc (a row of cells).
template <class Real>
IBD_ALWAYS_INLINE void add_row_heats(Workspace<Real>& ws, int f, int n, const Real* __restrict tr,
                                     Real* __restrict acc) {
    const Real* __restrict co = ws.bcoef.data() + f;
    const Real* __restrict ta = ws.btarget.data() + f;
    const Real* __restrict qq = ws.bq.data() + f;
    Real* __restrict bfl = ws.bflux.data() + f;
#pragma omp simd
    for (int k = 0; k < n; ++k) {
        const Real v = Kernel<Real>::boundary_heat(co[k], ta[k], qq[k], tr[k]);
        bfl[k] = v;
        acc[k] = acc[k] + v;
    }
}

// Heat gained by cell c of the plane from its six faces (ibd_cell_residual, boundary faces 0),
// for a cell next to the boundary; b = its boundary heat.
template <class Real>
IBD_ALWAYS_INLINE Real edge_cell(Real fs, const Real* xl, const Real* xh, const Real* fy,
                                 const Real* fz, int n, int c, Real b) {
    return Kernel<Real>::edge_sum(fs, xl[c], xh[c], fy[c], fy[c + n], fz[c], fz[c + 1], b);
}

// Rows [j0, j1) of plane p (their fluxes and those of row j1 from plane_fluxes): residual,
// then either the residual is stored or the rows are advanced in place. Loops run over the
// rows' contiguous cells; the cells next to the boundary are redone with the order of
// ibd_cell_residual.
template <class Real, int N>
IBD_ALWAYS_INLINE void plane(const SweepArgs<Real, N>& a, int p, const Real* __restrict xl,
                             const Real* __restrict xh, std::size_t& next_src, int j0, int j1) {
    const int n = a.grid(), nn = n * n, ca0 = j0 * n, ca1 = j1 * n;
    Workspace<Real>& ws = *a.ws;
    const std::size_t c0 = static_cast<std::size_t>(p) * nn;
    Real* __restrict tq = a.t + c0;
    const Real* __restrict fy = ws.fy.data();
    const Real* __restrict fz = ws.fz.data();
    Real* __restrict r = ws.rp.data();
    const Real fs = a.flux_scale;
    if (p > 0 && p < n - 1) {
#pragma omp simd
        for (int c = ca0; c < ca1; ++c)
            r[c] = Kernel<Real>::inner_sum(fs, xl[c], xh[c], fy[c], fy[c + n], fz[c], fz[c + 1]);
        // rows 0 and n-1: a y boundary face each, the end cells a z one as well
        Real* __restrict br = ws.brow.data();
        for (int side = 0; side < 2; ++side) {
            const int j = side ? n - 1 : 0, cr = j * n;
            if (j < j0 || j >= j1) continue;
            for (int k = 0; k < n; ++k) br[k] = Real(0);
            add_row_heats(ws, bslot(n, 1, side, 0, p), n, tq + cr, br);
            br[0] = br[0] + boundary_heat(ws, kernel_double::ibd_bface(n, 2, 0, p, j), tq[cr]);
            br[n - 1] = br[n - 1] + boundary_heat(ws, kernel_double::ibd_bface(n, 2, 1, p, j), tq[cr + n - 1]);
#pragma omp simd
            for (int k = 0; k < n; ++k) r[cr + k] = edge_cell(fs, xl, xh, fy, fz, n, cr + k, br[k]);
        }
        for (int j = std::max(1, j0); j < std::min(n - 1, j1); ++j) {  // the end cells of the other rows
            const int ca = j * n, cb = j * n + n - 1;
            const Real ba = Real(0) + boundary_heat(ws, kernel_double::ibd_bface(n, 2, 0, p, j), tq[ca]);
            const Real bb = Real(0) + boundary_heat(ws, kernel_double::ibd_bface(n, 2, 1, p, j), tq[cb]);
            r[ca] = edge_cell(fs, xl, xh, fy, fz, n, ca, ba);
            r[cb] = edge_cell(fs, xl, xh, fy, fz, n, cb, bb);
        }
    } else {
        // a boundary plane: every cell has an x boundary face; heats in the order x, y, z
        Real* __restrict bs = ws.bsum.data();
        const int b0 = kernel_double::ibd_bface(n, 0, p == 0 ? 0 : 1, 0, 0);
        const Real* __restrict co = ws.bcoef.data() + b0;
        const Real* __restrict ta = ws.btarget.data() + b0;
        const Real* __restrict qq = ws.bq.data() + b0;
        Real* __restrict bfl = ws.bflux.data() + b0;
#pragma omp simd
        for (int c = ca0; c < ca1; ++c) {
            const Real v = Kernel<Real>::boundary_heat(co[c], ta[c], qq[c], tq[c]);
            bfl[c] = v;
            bs[c] = Real(0) + v;
        }
        if (j0 == 0) add_row_heats(ws, bslot(n, 1, 0, 0, p), n, tq, bs);
        if (j1 == n) add_row_heats(ws, bslot(n, 1, 1, 0, p), n, tq + nn - n, bs + nn - n);
        for (int j = j0; j < j1; ++j) {
            const int ca = j * n, cb = j * n + n - 1;
            bs[ca] = bs[ca] + boundary_heat(ws, kernel_double::ibd_bface(n, 2, 0, p, j), tq[ca]);
            bs[cb] = bs[cb] + boundary_heat(ws, kernel_double::ibd_bface(n, 2, 1, p, j), tq[cb]);
        }
#pragma omp simd
        for (int c = ca0; c < ca1; ++c) r[c] = edge_cell(fs, xl, xh, fy, fz, n, c, bs[c]);
    }
    if (a.out) {
        Real* __restrict o = a.out + c0;
#pragma omp simd
        for (int c = ca0; c < ca1; ++c) o[c] = r[c];
        return;
    }
    const std::size_t end = c0 + ca1;
    for (; next_src < ws.src.size() && ws.src[next_src].first < end; ++next_src)
        r[ws.src[next_src].first - c0] += ws.src[next_src].second;
    const Real* __restrict iv = a.inv_vol + c0;
    const Real scale = a.scale;
#pragma omp simd
    for (int c = ca0; c < ca1; ++c) tq[c] += scale * r[c] * iv[c];
}

// The whole sweep: plane p needs the gradients of planes p and p+1 and the x fluxes of its two
// faces; after it, nothing reads its old values any more, so it is advanced in place.
template <class Real, int N> IBD_ALWAYS_INLINE void sweep_begin(const SweepArgs<Real, N>& a) {
    last_plane_x_gradients(a);
    plane_gradients(a, 0, 0, a.grid());
    a.ws->fxl = a.ws->zero.data();
    a.ws->next_src = 0;
}

// Rows [j0, j1) of plane p: the gradients of plane p+1 and the fluxes of these rows, then the
// residual and update of the rows whose faces are all known (one row behind: the y faces
// below row j1 come with the next rows, and row j1 - 1 must keep its old values until then).
// A few rows at a time keep every intermediate of the plane in L1 (docs/perf.md).
template <class Real, int N>
IBD_ALWAYS_INLINE void sweep_rows(const SweepArgs<Real, N>& a, int p, int j0, int j1) {
    const int n = a.grid(), nn = n * n;
    Workspace<Real>& ws = *a.ws;
    const Real* fxh = ws.zero.data();
    if (p + 1 < n) {
        plane_gradients(a, p + 1, j0, j1);
        Real* f = ws.fx.data() + (p & 1) * nn;
        plane_fluxes<true>(a, p, f, j0, j1);
        fxh = f;
    } else {
        plane_fluxes<false>(a, p, static_cast<Real*>(nullptr), j0, j1);
    }
    const int u0 = j0 == 0 ? 0 : j0 - 1, u1 = j1 == n ? n : j1 - 1;
    plane(a, p, ws.fxl, fxh, ws.next_src, u0, u1);
    if (j1 == n) ws.fxl = fxh;
}

// A group of particles of one metric, a few rows of a plane at a time: those rows'
// coefficients are read from L2 once for the whole group and stay in L1 while each member
// uses them (each particle's arithmetic is unchanged).
template <class Real, int N> IBD_ALWAYS_INLINE void sweep_group(const SweepArgs<Real, N>* a, int count) {
    const int n = a[0].grid(), rows = sweep_block_rows(n);
    for (int i = 0; i < count; ++i) sweep_begin(a[i]);
    for (int p = 0; p < n; ++p)
        for (int j0 = 0; j0 < n; j0 += rows) {
            const int j1 = std::min(n, j0 + rows);
            for (int i = 0; i < count; ++i) sweep_rows(a[i], p, j0, j1);
        }
}

// Grids with a compiled copy of the sweep (constant offsets); any other grid takes the
// run-time one.
template <int M, class Real> IBD_ALWAYS_INLINE bool sweep_fixed(const SweepArgs<Real>* a, int count) {
    if (a[0].n != M) return false;
    SweepArgs<Real, M> b[kSweepGroup];
    for (int i = 0; i < count; ++i) b[i] = a[i].template fixed<M>();
    sweep_group(b, count);
    return true;
}
template <class Real> IBD_ALWAYS_INLINE void sweep_any(const SweepArgs<Real>* a, int count) {
    if (!sweep_fixed<32>(a, count) && !sweep_fixed<16>(a, count)) sweep_group(a, count);
}

IBD_SWEEP_CLONES void sweep_double(const SweepArgs<double>* a, int count) { sweep_any(a, count); }
IBD_SWEEP_CLONES void sweep_float(const SweepArgs<float>* a, int count) { sweep_any(a, count); }
void run_sweep(const SweepArgs<double>* a, int count) { sweep_double(a, count); }
void run_sweep(const SweepArgs<float>* a, int count) { sweep_float(a, count); }

// Boundary heat rate of the last sweep: the faces' heats of boundary_heat_rate, summed in four
// interleaved partial sums (the serial sum's latency chain cost ~5% of a sweep).
template <class Real> double boundary_heat_sum(const Workspace<Real>& ws) {
    const Real* b = ws.bflux.data();
    const std::size_t nb = ws.bflux.size();
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    std::size_t f = 0;
    for (; f + 4 <= nb; f += 4) {
        s0 += b[f];
        s1 += b[f + 1];
        s2 += b[f + 2];
        s3 += b[f + 3];
    }
    for (; f < nb; ++f) s0 += b[f];
    return (s0 + s1) + (s2 + s3);
}

template <class Real>
SweepArgs<Real> make_args(const SweepTable<Real>& table, const OperatorView<Real>& op,
                          Workspace<Real>& ws) {
    SweepArgs<Real> a{};
    a.n = op.n;
    a.table = table.plane(0);
    a.stride = table.plane_stride();
    a.yoff = table.y_offset();
    a.zoff = table.z_offset();
    a.flux_scale = op.flux_scale;
    a.ws = &ws;
    return a;
}

}  // namespace

template <class Real>
void sweep_residual(const SweepTable<Real>& table, const OperatorView<Real>& op, const Real* t,
                    Real* r) {
    Workspace<Real>& ws = workspace<Real>();
    ws.prepare(op);
    ws.src.clear();
    SweepArgs<Real> a = make_args(table, op, ws);
    a.t = const_cast<Real*>(t);  // read only: `out` is set
    a.out = r;
    run_sweep(&a, 1);
}

template <class Real>
EulerSweep<Real>::EulerSweep(const SweepTable<Real>& table, const OperatorView<Real>& op,
                             const Real* inv_vol, Real scale,
                             const std::vector<PointSource>& sources)
    : group_(table) {
    group_.add(op, inv_vol, scale, sources);
}

template <class Real> double EulerSweep<Real>::substep(Real* t) {
    Real* fields[1] = {t};
    double heat[1];
    group_.substep(fields, heat);
    return heat[0];
}

template <class Real>
int EulerSweepGroup<Real>::add(const OperatorView<Real>& op, const Real* inv_vol, Real scale,
                               const std::vector<PointSource>& sources) {
    if (count_ >= kSweepGroup) return -1;
    Workspace<Real>& ws = workspace<Real>(count_);
    ws.prepare(op);
    ws.set_sources(sources);
    Member& m = member_[count_];
    m.op = op;
    m.inv_vol = inv_vol;
    m.scale = scale;
    return count_++;
}

template <class Real> void EulerSweepGroup<Real>::substep(Real* const* fields, double* heat) {
    SweepArgs<Real> a[kSweepGroup];
    for (int i = 0; i < count_; ++i) {
        a[i] = make_args(table_, member_[i].op, workspace<Real>(i));
        a[i].t = fields[i];
        a[i].out = nullptr;
        a[i].inv_vol = member_[i].inv_vol;
        a[i].scale = member_[i].scale;
    }
    if (count_ > 0) run_sweep(a, count_);
    for (int i = 0; i < count_; ++i) heat[i] = boundary_heat_sum(workspace<Real>(i));
}

template class SweepTable<double>;
template class SweepTable<float>;
template class EulerSweep<double>;
template class EulerSweep<float>;
template class EulerSweepGroup<double>;
template class EulerSweepGroup<float>;
template std::shared_ptr<const SweepTable<double>> sweep_table<double>(const std::shared_ptr<const Metric>&);
template std::shared_ptr<const SweepTable<float>> sweep_table<float>(const std::shared_ptr<const Metric>&);
template void sweep_residual<double>(const SweepTable<double>&, const OperatorView<double>&, const double*, double*);
template void sweep_residual<float>(const SweepTable<float>&, const OperatorView<float>&, const float*, float*);

}  // namespace ibd
