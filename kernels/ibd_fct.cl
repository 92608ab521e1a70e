/*
 * ibd_fct.cl -- limited forward Euler ("euler-fct", docs/method.md section 5.2) for a packet of
 * particles: the CPU scheme of src_fix_ibd/core/ibd/fct.cpp (two-point low-order update, cross
 * fluxes limited per face by Zalesak's limiter), with the per-face arithmetic of
 * kernels/ibd_kernel.h. One work-group per particle; every cell and face sum is formed by the
 * work-item owning the cell, adding its faces in the CPU loops' order (direction by direction,
 * the low face before the high one), so no atomics are needed and the sums round as on the CPU.
 *
 * Build options as ibd_fused.cl, plus -D IBD_FP64=1 where the device has cl_khr_fp64: the
 * low-order and limited updates and the limiter ratios are then formed in double, as the CPU
 * scheme forms them (otherwise in ibd_real).
 *
 * Per work-group scratch (global, IBD_FCT_SCRATCH_FIELDS cells + 3 face blocks): gradients (3),
 * residual, low-order field, R+ and R-, cross fluxes (3 blocks of (n+1) n^2). acc holds per
 * particle the sub-step h (s) and 1 / (rho c_p L^3).
 */
#include "ibd_cl_prelude.h"

#if defined(IBD_DOUBLE) || defined(IBD_FP64)
typedef double ibd_acc;
#else
typedef float ibd_acc;
#endif

#define N IBD_GRID
#define CELLS (IBD_GRID * IBD_GRID * IBD_GRID)
#define BLOCK ((IBD_GRID + 1) * IBD_GRID * IBD_GRID)
#define L IBD_LOCAL

static inline ibd_real min_real(ibd_real a, ibd_real b) { return b < a ? b : a; }
static inline ibd_real max_real(ibd_real a, ibd_real b) { return a < b ? b : a; }

/* Faces of cell (p0, p1, p2) along d: face index of the low face (pd = p[d]) and the high one. */
static inline int low_face(int d, const int* p) {
    return ibd_face(N, p[d], p[(d + 1) % 3], p[(d + 2) % 3]);
}

#ifdef IBD_LOCAL
__attribute__((reqd_work_group_size(IBD_LOCAL, 1, 1)))
#endif
__kernel void ibd_fct_packet(int done, int steps, int first_particle, __global ibd_real* fields,
                             int field_first, __global ibd_real* scratch,
                             __global const ibd_real* kface, __global const ibd_real* barea,
                             __global const uchar* bpatch, __global const ibd_real* inv_vol,
                             __global const ibd_real* params, int pstride,
                             __global const int* info, __global const int* src_cell,
                             __global const ibd_real* src_watts, __global const ibd_acc* acc) {
    const int wg = (int)get_group_id(0), lid = (int)get_local_id(0);
    const int pi = first_particle + wg;
    __global ibd_real* t = fields + (size_t)(field_first + wg) * (size_t)CELLS;
    __global ibd_real* g = scratch + (size_t)wg * (size_t)(IBD_FCT_SCRATCH_FIELDS * CELLS + 3 * BLOCK);
    __global ibd_real* r = g + 3 * CELLS;
    __global ibd_real* low = r + CELLS;
    __global ibd_real* rup = low + CELLS;
    __global ibd_real* rdown = rup + CELLS;
    __global ibd_real* cross = rdown + CELLS;
    __global const ibd_real* row = params + (size_t)pi * (size_t)pstride;
    __global const ibd_real* patch = row + IBD_PARAM_HEAD;
    __global const int* in = info + IBD_INFO_STRIDE * pi;
    const ibd_real fs = row[0], as = row[1];
    const ibd_acc h = acc[2 * pi], ims = acc[2 * pi + 1];
    int todo = in[0] - done;
    if (todo > steps) todo = steps;
    if (in[5] != IBD_SCHEME_FCT) todo = 0; /* uniform over the work-group */
    for (int s = 0; s < todo; ++s) {
        for (int c = lid; c < CELLS; c += L)
            ibd_cell_gradients(N, c / (N * N), (c / N) % N, c % N, t, bpatch, patch, g);
        barrier(CLK_GLOBAL_MEM_FENCE);
        /* cross fluxes of the interior faces: heat gained by the low cell, W */
        for (int fi = lid; fi < 3 * BLOCK; fi += L) {
            const int d = fi / BLOCK, face = fi % BLOCK, pd = face / (N * N);
            if (pd == 0 || pd == N) continue;
            const int e = (d + 1) % 3, f = (d + 2) % 3;
            int p[3];
            p[d] = pd - 1;
            p[e] = (face / N) % N;
            p[f] = face % N;
            const int cl = ibd_cell(N, p[0], p[1], p[2]), ch = cl + ibd_stride(N, d);
            __global const ibd_real* kd = kface + d * 3 * BLOCK;
            const ibd_real full = ibd_face_flux_at(kd, BLOCK, face, cl, ch, t, g + e * CELLS, g + f * CELLS);
            const ibd_real two_point = kd[face] * (t[ch] - t[cl]);
            cross[fi] = fs * (full - two_point);
        }
        /* low-order residual: two-point fluxes and boundary fluxes, per cell in face order */
        for (int c = lid; c < CELLS; c += L) {
            int p[3];
            p[0] = c / (N * N); p[1] = (c / N) % N; p[2] = c % N;
            ibd_real rc = (ibd_real)0;
            for (int d = 0; d < 3; ++d) {
                __global const ibd_real* kd = kface + d * 3 * BLOCK;
                const int s = ibd_stride(N, d), fl = low_face(d, p), fh = fl + N * N;
                if (p[d] == 0) rc += ibd_cell_boundary_flux(N, d, 0, p[0], p[1], p[2], t, kface, barea, bpatch, patch, fs, as);
                else rc -= fs * (kd[fl] * (t[c] - t[c - s]));
                if (p[d] == N - 1) rc += ibd_cell_boundary_flux(N, d, 1, p[0], p[1], p[2], t, kface, barea, bpatch, patch, fs, as);
                else rc += fs * (kd[fh] * (t[c + s] - t[c]));
            }
            r[c] = rc;
        }
        barrier(CLK_GLOBAL_MEM_FENCE);
        if (lid == 0)
            for (int q = in[1]; q < in[2]; ++q) r[src_cell[q]] += src_watts[q];
        barrier(CLK_GLOBAL_MEM_FENCE);
        for (int c = lid; c < CELLS; c += L) {
            const ibd_acc mass = (ibd_acc)1 / ((ibd_acc)inv_vol[c] * ims);
            low[c] = (ibd_real)((ibd_acc)t[c] + h * (ibd_acc)r[c] / mass);
        }
        barrier(CLK_GLOBAL_MEM_FENCE);
        /* Zalesak: P+ / P- from the cell's cross fluxes, Q+ / Q- from its neighbours */
        for (int c = lid; c < CELLS; c += L) {
            int p[3];
            p[0] = c / (N * N); p[1] = (c / N) % N; p[2] = c % N;
            ibd_real up = (ibd_real)0, down = (ibd_real)0;
            ibd_real hi = max_real(t[c], low[c]), lo = min_real(t[c], low[c]);
            for (int d = 0; d < 3; ++d) {
                const int s = ibd_stride(N, d), fl = d * BLOCK + low_face(d, p), fh = fl + N * N;
                if (p[d] > 0) {  /* this cell is the high cell of its low face */
                    const ibd_real a = cross[fl];
                    if (a > 0) down += a; else up -= a;
                    hi = max_real(max_real(hi, t[c - s]), low[c - s]);
                    lo = min_real(min_real(lo, t[c - s]), low[c - s]);
                }
                if (p[d] < N - 1) {
                    const ibd_real a = cross[fh];
                    if (a > 0) up += a; else down -= a;
                    hi = max_real(max_real(hi, t[c + s]), low[c + s]);
                    lo = min_real(min_real(lo, t[c + s]), low[c + s]);
                }
            }
            const ibd_acc m = (ibd_acc)1 / ((ibd_acc)inv_vol[c] * ims) / h;
            ibd_acc x;
            x = m * (ibd_acc)(hi - low[c]) / (ibd_acc)up;
            rup[c] = up > 0 ? (ibd_real)(x < (ibd_acc)1 ? x : (ibd_acc)1) : (ibd_real)1;
            x = m * (ibd_acc)(low[c] - lo) / (ibd_acc)down;
            rdown[c] = down > 0 ? (ibd_real)(x < (ibd_acc)1 ? x : (ibd_acc)1) : (ibd_real)1;
        }
        barrier(CLK_GLOBAL_MEM_FENCE);
        for (int c = lid; c < CELLS; c += L) {
            int p[3];
            p[0] = c / (N * N); p[1] = (c / N) % N; p[2] = c % N;
            ibd_real rc = (ibd_real)0;
            for (int d = 0; d < 3; ++d) {
                const int s = ibd_stride(N, d), fl = d * BLOCK + low_face(d, p), fh = fl + N * N;
                if (p[d] > 0) {
                    const int cl = c - s;
                    const ibd_real a = cross[fl];
                    const ibd_real k = a > 0 ? min_real(rup[cl], rdown[c]) : min_real(rdown[cl], rup[c]);
                    rc -= k * a;
                }
                if (p[d] < N - 1) {
                    const int ch = c + s;
                    const ibd_real a = cross[fh];
                    const ibd_real k = a > 0 ? min_real(rup[c], rdown[ch]) : min_real(rdown[c], rup[ch]);
                    rc += k * a;
                }
            }
            const ibd_acc mass = (ibd_acc)1 / ((ibd_acc)inv_vol[c] * ims);
            t[c] = (ibd_real)((ibd_acc)low[c] + h * (ibd_acc)rc / mass);
        }
        barrier(CLK_GLOBAL_MEM_FENCE);
    }
}
