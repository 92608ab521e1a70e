/*
 * ibd_stats.cl -- the summary of each particle's field on the device (src_fix_ibd/core/ibd/pool.hpp
 * FieldSummary), so that a resident engine can leave the fields there between thermal steps
 * (docs/opencl.md "Fields on the device"). The sums and extremes are those of field_stats
 * (src_fix_ibd/core/ibd/solver.cpp) and of boundary_heat_rate / surface_mean_temperature
 * (operator.cpp): the same cells and boundary faces in the same order, the same per-face
 * functions of kernels/ibd_kernel.h, accumulated in double, so the host gets the numbers it
 * would have formed from the cells.
 *
 * One work-item per particle. Needs cl_khr_fp64 (-D IBD_DOUBLE=1, or -D IBD_FP64=1 for float
 * fields); built per grid as ibd_fused.cl (-D IBD_GRID=n).
 *
 * Output: columns of `out`, each `out_stride` doubles long, indexed by the pool slot:
 *   0 sum of unit-shape volume x T, 1 min T, 2 max T, 3 centre T, 4 mean surface T,
 *   5 heat rate through the boundary (W, sources not included).
 */
#if !defined(IBD_DOUBLE) && !defined(IBD_FP64)
#define IBD_FP64 1 /* float fields, double sums: the file compiles on its own */
#endif
#include "ibd_cl_prelude.h"

#define N IBD_GRID
#define NN (IBD_GRID * IBD_GRID)
#define CELLS (IBD_GRID * IBD_GRID * IBD_GRID)
#define BLOCK ((IBD_GRID + 1) * IBD_GRID * IBD_GRID)
#define IBD_SUMMARY_COLUMNS 6

/* Temperature at xi = 0: the central cell (odd n) or the mean of the 8 central cells. */
static inline double centre_value(__global const ibd_real* t) {
    if (N % 2 == 1) return (double)t[ibd_cell(N, N / 2, N / 2, N / 2)];
    double sum = 0;
    for (int i = N / 2 - 1; i <= N / 2; ++i)
        for (int j = N / 2 - 1; j <= N / 2; ++j)
            for (int k = N / 2 - 1; k <= N / 2; ++k) sum += (double)t[ibd_cell(N, i, j, k)];
    return sum / 8.0;
}

__kernel void ibd_field_summary(int first_particle, int count, __global const ibd_real* fields,
                                int field_first, __global const double* vol,
                                __global const ibd_real* kface, __global const ibd_real* barea,
                                __global const uchar* bpatch, __global const ibd_real* params,
                                int pstride, __global double* out, int out_stride) {
    const int w = (int)get_global_id(0);
    if (w >= count) return;
    const int pi = first_particle + w;
    __global const ibd_real* t = fields + (size_t)(field_first + w) * (size_t)CELLS;
    __global const ibd_real* row = params + (size_t)pi * (size_t)pstride;
    __global const ibd_real* patch = row + IBD_PARAM_HEAD;
    const ibd_real fs = row[0], as = row[1];

    double weighted = 0, lo = INFINITY, hi = -INFINITY;
    for (int c = 0; c < CELLS; ++c) {
        const double v = (double)t[c];
        weighted += vol[c] * v;
        lo = v < lo ? v : lo;  /* std::min(lo, v) */
        hi = hi < v ? v : hi;  /* std::max(hi, v) */
    }

    /* Boundary faces in the order (d, side, pe, pf) of ibd_bface. */
    double rate = 0, surface = 0, area = 0;
    for (int d = 0; d < 3; ++d) {
        const int se = ibd_stride(N, (d + 1) % 3), sf = ibd_stride(N, (d + 2) % 3);
        for (int side = 0; side < 2; ++side) {
            const int k0 = (d * 3) * BLOCK + side * N * NN;
            const int bf0 = (d * 2 + side) * NN;
            const int c0 = side ? (N - 1) * ibd_stride(N, d) : 0;
            for (int pe = 0; pe < N; ++pe)
                for (int pf = 0; pf < N; ++pf) {
                    const int tangential = pe * N + pf;
                    const int bf = bf0 + tangential;
                    __global const ibd_real* q = patch + IBD_PATCH_STRIDE * bpatch[bf];
                    const ibd_real kdd = kface[k0 + tangential], a = barea[bf];
                    const ibd_real tp = t[c0 + pe * se + pf * sf];
                    rate += (double)ibd_boundary_flux((int)q[0], q[1], q[2], q[3], kdd, a, tp, fs, as);
                    surface += (double)a * ibd_surface_temperature((int)q[0], q[1], q[2], q[3], kdd, a, tp, fs, as);
                    area += (double)a;
                }
        }
    }

    __global double* o = out + pi;
    o[0 * out_stride] = weighted;
    o[1 * out_stride] = lo;
    o[2 * out_stride] = hi;
    o[3 * out_stride] = centre_value(t);
    o[4 * out_stride] = surface / area;
    o[5 * out_stride] = rate;
}
