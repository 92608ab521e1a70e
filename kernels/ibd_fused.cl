/*
 * ibd_fused.cl -- the fused sub-step of the IBD diffusion operator for a packet of particles:
 * forward Euler in place and the RKL2 stages (docs/method.md sections 5.2, 5.3), the per-face
 * arithmetic of kernels/ibd_kernel.h in the order of the CPU engine's fused sweep
 * (src_fix_ibd/core/ibd/sweep.cpp), so that both give the same bits without contraction.
 *
 * Build options (src_fix_ibd/opencl/program.cpp): -I <kernels dir> -D ibd_real=float|double,
 * -D IBD_DOUBLE=1 (cl_khr_fp64), -D IBD_NO_CONTRACT=1, and per scene -D IBD_GRID=n (cells per
 * direction, n >= 3: the loops and local arrays are sized at compile time) and -D IBD_LOCAL=L
 * (work-items per particle).
 *
 * One work-group per particle. A sub-step is one pass over the x-planes p = 0 .. n-1: the
 * gradients of plane p+1, then every face flux of plane p once (its y and z faces and the x
 * face towards p+1), then the residual of plane p from those fluxes, consumed at once (Euler:
 * the plane is advanced in place, nothing later reads its old values; RKL2: the stage
 * combination is written). Gradients of two planes and the face fluxes live in local memory;
 * the field is read once and written once per sub-step, no global scratch is touched. The
 * x gradients of plane n-1 read planes n-2 and n-3, which the in-place pass has advanced by then,
 * so they are taken first. Point sources are added plane by plane (sorted by cell, stable, so
 * each cell adds its sources in the order given).
 *
 * Per-particle rows (IBD_PARAM_HEAD, IBD_INFO_STRIDE in ibd_kernel.h): params = flux_scale,
 * area_scale, step_scale, 1 / (rho c_p L^3), patch table; info = sub-steps (RKL2: super-steps), first
 * source, end of sources, first RKL2 coefficient, RKL2 stages, scheme; kernels skip the
 * particles of other schemes.
 * The coefficient table (RKL2): for particle p at info[3]: the stage-1 factor, then per stage
 * j = 2 .. s the four numbers mu, nu, mu~ tau, gamma~ tau (src_fix_ibd/core/ibd/rkl2.cpp).
 */
#include "ibd_cl_prelude.h"

#define N IBD_GRID
#define NN (IBD_GRID * IBD_GRID)
#define L IBD_LOCAL

/* What the pass does with the residual r of cell c (W, sources included). */
#define IBD_MODE_EULER 0 /* t[c] += step_scale r inv_vol[c], in place */
#define IBD_MODE_RATE0 1 /* m0 = r inv_vol scale; d1 = e1 m0; d2 = 0 (first RKL2 stage) */
#define IBD_MODE_STAGE 2 /* out = c1 d1 + c2 d2 + e1 (r inv_vol scale) + e0 m0 */

/* Local arrays of one work-group (kernel arguments, restrict, so that the compiler may
 * vectorise the plane loops without alias checks). */
typedef struct {
    __local ibd_real* g;      /* gradients of two planes: [parity][gx, gy, gz][NN] */
    __local ibd_real* gxlast; /* x gradients of plane n-1: NN */
    __local ibd_real* fx;     /* x-face fluxes: [parity of the plane below the face][NN] */
    __local ibd_real* fy;     /* y-face fluxes below cell c, NN + n (faces 0 and n stay 0) */
    __local ibd_real* fz;     /* z-face fluxes below cell c, NN + 1 (k = 0 and the end stay 0) */
    __local ibd_real* rp;     /* residual of a plane: NN */
    __local ibd_real* bc;     /* boundary faces (ibd_bface order), 4 x 6 NN: coef, target, q
                                 (ibd_boundary_coefficients) and 1 for Dirichlet faces */
} ibd_planes;

/* Local reals per work-group the kernels take (IBD_LOCAL_ARGS arguments, in this order). */
#define IBD_LOCAL_ARGS __local ibd_real* restrict lg, __local ibd_real* restrict lgx, \
                       __local ibd_real* restrict lfx, __local ibd_real* restrict lfy, \
                       __local ibd_real* restrict lfz, __local ibd_real* restrict lrp, \
                       __local ibd_real* restrict lbc
#define IBD_PLANES(w) ibd_planes w; w.g = lg; w.gxlast = lgx; w.fx = lfx; w.fy = lfy; w.fz = lfz; \
                      w.rp = lrp; w.bc = lbc
#define IBD_BFACES (6 * NN)

/* The particle's boundary faces as coef / target / q and Dirichlet flags, once per launch. */
static inline void prepare_boundary(const ibd_planes* w, __global const ibd_real* kface,
                                    __global const ibd_real* barea, __global const uchar* bpatch,
                                    __global const ibd_real* row, int lid) {
    __global const ibd_real* patch = row + IBD_PARAM_HEAD;
    const int block = (N + 1) * NN;
    for (int bf = lid; bf < IBD_BFACES; bf += L) {
        const int ds = bf / NN, d = ds / 2, side = ds % 2, e = bf % NN;
        __global const ibd_real* q = patch + IBD_PATCH_STRIDE * bpatch[bf];
        const int type = (int)q[0];
        /* ibd_face(n, side n, pe, pf) = side n^3 + pe n + pf */
        const ibd_real kdd = kface[(d * 3) * block + side * N * NN + e];
        ibd_real coef, target, qq;
        ibd_boundary_coefficients(type, q[1], q[2], q[3], kdd, barea[bf], row[0], row[1], &coef,
                                  &target, &qq);
        w->bc[bf] = coef;
        w->bc[IBD_BFACES + bf] = target;
        w->bc[2 * IBD_BFACES + bf] = qq;
        w->bc[3 * IBD_BFACES + bf] = type == IBD_BC_DIRICHLET ? (ibd_real)1 : (ibd_real)0;
    }
    barrier(CLK_LOCAL_MEM_FENCE);
}

/* Heat into cell temperature tp through boundary face bf (ibd_cell_boundary_flux). */
static inline ibd_real face_heat(const ibd_planes* w, int bf, ibd_real tp) {
    return ibd_boundary_heat(w->bc[bf], w->bc[IBD_BFACES + bf], w->bc[2 * IBD_BFACES + bf], tp);
}

/* Per-index gradient next to boundary face (d, side) at tangential (pe, pf), t0 the cell, t1
 * and t2 one and two cells inward (ibd_tangent_gradient). */
static inline ibd_real boundary_gradient_at(const ibd_planes* w, int d, int side, int pe, int pf,
                                            ibd_real t0, ibd_real t1, ibd_real t2) {
    const int bf = ibd_bface(N, d, side, pe, pf);
    const int dirichlet = w->bc[3 * IBD_BFACES + bf] != (ibd_real)0;
    const ibd_real tb = w->bc[IBD_BFACES + bf];  /* the Dirichlet value where dirichlet */
    const int second = ibd_second_order_gradient(N, pe, pf);
    return side == 0 ? ibd_gradient_low(second, dirichlet, tb, t0, t1, t2)
                     : ibd_gradient_high(second, dirichlet, tb, t0, t1, t2);
}

/* Gradients of plane q into g[(q & 1)]: centred differences over whole rows and planes first
 * (branch-free loops that vectorise), then the cells next to a boundary face redone. */
static inline void plane_gradients(int q, __global const ibd_real* t, const ibd_planes* w,
                                   __global const uchar* bpatch, __global const ibd_real* patch,
                                   int lid) {
    __local ibd_real* gx = w->g + (q & 1) * 3 * NN;
    __local ibd_real* gy = gx + NN;
    __local ibd_real* gz = gx + 2 * NN;
    __global const ibd_real* tq = t + q * NN;
    if (q > 0 && q < N - 1) {
        for (int c = lid; c < NN; c += L) gx[c] = ibd_centred_gradient(tq[c - NN], tq[c + NN]);
    } else if (q == 0) {
        for (int c = lid; c < NN; c += L)
            gx[c] = boundary_gradient_at(w, 0, 0, c / N, c % N, tq[c], tq[c + NN], tq[c + 2 * NN]);
    } else {
        for (int c = lid; c < NN; c += L) gx[c] = w->gxlast[c];
    }
    for (int c = N + lid; c < NN - N; c += L) gy[c] = ibd_centred_gradient(tq[c - N], tq[c + N]);
    for (int c = 1 + lid; c < NN - 1; c += L) gz[c] = ibd_centred_gradient(tq[c - 1], tq[c + 1]);
    barrier(CLK_LOCAL_MEM_FENCE);
    for (int k = lid; k < N; k += L) {  /* rows 0 and n-1: the y boundary faces */
        gy[k] = boundary_gradient_at(w, 1, 0, k, q, tq[k], tq[k + N], tq[k + 2 * N]);
        const int c = NN - N + k;
        gy[c] = boundary_gradient_at(w, 1, 1, k, q, tq[c], tq[c - N], tq[c - 2 * N]);
    }
    for (int j = lid; j < N; j += L) {  /* row ends: the z boundary faces */
        const int c0 = j * N, c1 = c0 + N - 1;
        gz[c0] = boundary_gradient_at(w, 2, 0, q, j, tq[c0], tq[c0 + 1], tq[c0 + 2]);
        gz[c1] = boundary_gradient_at(w, 2, 1, q, j, tq[c1], tq[c1 - 1], tq[c1 - 2]);
    }
}

/* x gradients of plane n-1, before the in-place pass advances planes n-3 and n-2. */
static inline void last_plane_x_gradients(__global const ibd_real* t, const ibd_planes* w,
                                          __global const uchar* bpatch,
                                          __global const ibd_real* patch, int lid) {
    __global const ibd_real* tq = t + (N - 1) * NN;
    for (int c = lid; c < NN; c += L)
        w->gxlast[c] = boundary_gradient_at(w, 0, 1, c / N, c % N, tq[c], tq[c - NN], tq[c - 2 * NN]);
}

/* Every face flux of plane p once (ibd_interior_flux_halved on the sweep table, sweep.hpp
 * SweepTable): fx of the face towards p+1, fy / fz of the faces below each cell (the z faces
 * at k = 0 are boundary faces: 0). */
static inline void plane_fluxes(int p, __global const ibd_real* t, const ibd_planes* w,
                                __global const ibd_real* table, int stride, int yoff, int zoff,
                                int lid) {
    __global const ibd_real* tp = t + p * NN;
    __local const ibd_real* gx = w->g + (p & 1) * 3 * NN;
    __local const ibd_real* gy = gx + NN;
    __local const ibd_real* gz = gx + 2 * NN;
    __local const ibd_real* hy = w->g + ((p + 1) & 1) * 3 * NN + NN; /* plane p+1 */
    __local const ibd_real* hz = hy + NN;
    __global const ibd_real* kp = table + p * stride;
    __global const ibd_real* kx = kp;
    __global const ibd_real* ky = kp + yoff;
    __global const ibd_real* kz = kp + zoff;
    __local ibd_real* fx = w->fx + (p & 1) * NN;
    if (p + 1 < N)
        for (int c = lid; c < NN; c += L)
            fx[c] = ibd_interior_flux_halved(kx[c], kx[NN + c], kx[2 * NN + c], tp[c], tp[c + NN],
                                             gy[c], hy[c], gz[c], hz[c]);
    for (int c = N + lid; c < NN; c += L)
        w->fy[c] = ibd_interior_flux_halved(ky[c], ky[(N + 1) * N + c], ky[2 * (N + 1) * N + c],
                                            tp[c - N], tp[c], gz[c - N], gz[c], gx[c - N], gx[c]);
    for (int c = 1 + lid; c < NN; c += L) {
        const ibd_real v = ibd_interior_flux_halved(kz[c], kz[NN + c], kz[2 * NN + c], tp[c - 1],
                                                    tp[c], gx[c - 1], gx[c], gy[c - 1], gy[c]);
        w->fz[c] = c % N ? v : (ibd_real)0;
    }
}

/* Residual of plane p into w->rp, in the order of cell_residual: inside the planes one
 * branch-free loop with the inner-cell sum, then the ring of cells next to a y or z boundary
 * face (rows 0 and n-1, the row ends) redone; on the two boundary planes the boundary heats are
 * summed first (x, then y, then z faces: b = ((0 + x) + y) + z) and every cell takes the edge sum. */
static inline void plane_residual(int p, __global const ibd_real* t, const ibd_planes* w,
                                  ibd_real fs, int lid) {
    __global const ibd_real* tq = t + p * NN;
    const ibd_real zero = (ibd_real)0;
    __local const ibd_real* xl = w->fx + ((p - 1) & 1) * NN;
    __local const ibd_real* xh = w->fx + (p & 1) * NN;
    __local const ibd_real* fy = w->fy;
    __local const ibd_real* fz = w->fz;
    __local ibd_real* r = w->rp;
    if (p == 0 || p == N - 1) {
        const int side = p == 0 ? 0 : 1;
        for (int c = lid; c < NN; c += L) r[c] = zero + face_heat(w, ibd_bface(N, 0, side, c / N, c % N), tq[c]);
        barrier(CLK_LOCAL_MEM_FENCE);
        for (int e = lid; e < 2 * N; e += L) {  /* y faces of rows 0 and n-1 */
            const int ys = e / N, k = e % N, c = (ys ? N - 1 : 0) * N + k;
            r[c] = r[c] + face_heat(w, ibd_bface(N, 1, ys, k, p), tq[c]);
        }
        barrier(CLK_LOCAL_MEM_FENCE);
        for (int e = lid; e < 2 * N; e += L) {  /* z faces of the row ends */
            const int zs = e % 2, j = e / 2, c = j * N + (zs ? N - 1 : 0);
            r[c] = r[c] + face_heat(w, ibd_bface(N, 2, zs, p, j), tq[c]);
        }
        barrier(CLK_LOCAL_MEM_FENCE);
        for (int c = lid; c < NN; c += L)
            r[c] = ibd_edge_sum(fs, p > 0 ? xl[c] : zero, p < N - 1 ? xh[c] : zero, fy[c], fy[c + N],
                                fz[c], fz[c + 1], r[c]);
        return;
    }
    for (int c = lid; c < NN; c += L) r[c] = ibd_inner_sum(fs, xl[c], xh[c], fy[c], fy[c + N], fz[c], fz[c + 1]);
    barrier(CLK_LOCAL_MEM_FENCE);
    for (int e = lid; e < 2 * N; e += L) {  /* rows 0 and n-1: a y face, the ends a z face too */
        const int ys = e / N, k = e % N, j = ys ? N - 1 : 0, c = j * N + k;
        ibd_real b = zero + face_heat(w, ibd_bface(N, 1, ys, k, p), tq[c]);
        if (k == 0) b = b + face_heat(w, ibd_bface(N, 2, 0, p, j), tq[c]);
        if (k == N - 1) b = b + face_heat(w, ibd_bface(N, 2, 1, p, j), tq[c]);
        r[c] = ibd_edge_sum(fs, xl[c], xh[c], fy[c], fy[c + N], fz[c], fz[c + 1], b);
    }
    for (int e = lid; e < 2 * (N - 2); e += L) {  /* the ends of rows 1 .. n-2 */
        const int zs = e % 2, j = 1 + e / 2, c = j * N + (zs ? N - 1 : 0);
        const ibd_real b = zero + face_heat(w, ibd_bface(N, 2, zs, p, j), tq[c]);
        r[c] = ibd_edge_sum(fs, xl[c], xh[c], fy[c], fy[c + N], fz[c], fz[c + 1], b);
    }
}

/* The stage coefficients of one pass (IBD_MODE_RATE0: e1 only). */
typedef struct {
    ibd_real c1, c2, e1, e0, scale;
} ibd_stage;

/* Consumes the residual r of cell cg (global index within the particle). */
static inline void consume(int mode, int cg, ibd_real r, __global ibd_real* t,
                           __global const ibd_real* inv_vol, ibd_real step_scale, ibd_stage st,
                           __global ibd_real* m0, __global ibd_real* d1, __global ibd_real* d2,
                           __global ibd_real* out) {
    if (mode == IBD_MODE_EULER) {
        t[cg] += step_scale * r * inv_vol[cg];
    } else if (mode == IBD_MODE_RATE0) {
        const ibd_real v = r * (inv_vol[cg] * st.scale);
        m0[cg] = v;
        d1[cg] = st.e1 * v;
        d2[cg] = (ibd_real)0;
    } else {
        const ibd_real v = r * (inv_vol[cg] * st.scale);
        out[cg] = st.c1 * d1[cg] + st.c2 * d2[cg] + st.e1 * v + st.e0 * m0[cg];
    }
}

/* One pass over the planes of field t (advanced in place in IBD_MODE_EULER). */
static inline void fused_pass(int mode, __global ibd_real* t, const ibd_planes* w,
                              __global const ibd_real* table, int stride, int yoff, int zoff,
                              __global const ibd_real* kface, __global const ibd_real* barea,
                              __global const uchar* bpatch, __global const ibd_real* inv_vol,
                              __global const ibd_real* row, int src_begin, int src_end,
                              __global const int* src_cell, __global const ibd_real* src_watts,
                              ibd_stage st, __global ibd_real* m0, __global ibd_real* d1,
                              __global ibd_real* d2, __global ibd_real* out, int lid) {
    const ibd_real fs = row[0], step_scale = row[2];
    __global const ibd_real* patch = row + IBD_PARAM_HEAD;
    last_plane_x_gradients(t, w, bpatch, patch, lid);
    barrier(CLK_LOCAL_MEM_FENCE);
    plane_gradients(0, t, w, bpatch, patch, lid);
    int next = src_begin;
    for (int p = 0; p < N; ++p) {
        if (p + 1 < N) plane_gradients(p + 1, t, w, bpatch, patch, lid);
        barrier(CLK_LOCAL_MEM_FENCE);
        plane_fluxes(p, t, w, table, stride, yoff, zoff, lid);
        barrier(CLK_LOCAL_MEM_FENCE);
        plane_residual(p, t, w, fs, lid);
        barrier(CLK_LOCAL_MEM_FENCE);
        const int end = (p + 1) * NN;
        if (next < src_end && src_cell[next] < end) {  /* point sources of the plane, in order */
            if (lid == 0)
                for (int q = next; q < src_end && src_cell[q] < end; ++q)
                    w->rp[src_cell[q] - p * NN] += src_watts[q];
            barrier(CLK_LOCAL_MEM_FENCE);
            while (next < src_end && src_cell[next] < end) ++next;
        }
        for (int c = lid; c < NN; c += L)
            consume(mode, p * NN + c, w->rp[c], t, inv_vol, step_scale, st, m0, d1, d2, out);
        barrier(CLK_GLOBAL_MEM_FENCE | CLK_LOCAL_MEM_FENCE);
    }
}

/* Zero faces of the flux arrays (never written by plane_fluxes). */
static inline void clear_boundary_fluxes(const ibd_planes* w, int lid) {
    for (int c = lid; c < NN + N; c += L)
        if (c < N || c >= NN) w->fy[c] = (ibd_real)0;
    for (int c = lid; c <= NN; c += L)
        if (c % N == 0) w->fz[c] = (ibd_real)0;
    barrier(CLK_LOCAL_MEM_FENCE);
}

#ifdef IBD_LOCAL
__attribute__((reqd_work_group_size(IBD_LOCAL, 1, 1)))
#endif
__kernel void ibd_euler_fused(int done, int steps,
                              int first_particle, /* row of work-group 0 in params/info */
                              __global ibd_real* restrict fields,
                              int field_first, /* work-group w owns particle field_first + w */
                              __global const ibd_real* table, int stride, int yoff, int zoff,
                              __global const ibd_real* kface, __global const ibd_real* barea,
                              __global const uchar* bpatch, __global const ibd_real* inv_vol,
                              __global const ibd_real* params, int pstride,
                              __global const int* info, __global const int* src_cell,
                              __global const ibd_real* src_watts, IBD_LOCAL_ARGS) {
    IBD_PLANES(w);
    const int g = (int)get_group_id(0), lid = (int)get_local_id(0);
    const int p = first_particle + g;
    __global ibd_real* t = fields + (size_t)(field_first + g) * (size_t)(N * NN);
    __global const ibd_real* row = params + (size_t)p * (size_t)pstride;
    __global const int* in = info + IBD_INFO_STRIDE * p;
    int todo = in[0] - done;
    if (todo > steps) todo = steps; /* uniform over the work-group */
    if (in[5] != IBD_SCHEME_EULER) todo = 0;
    ibd_stage st = {0, 0, 0, 0, 0};
    clear_boundary_fluxes(&w, lid);
    if (todo > 0) prepare_boundary(&w, kface, barea, bpatch, row, lid);
    for (int s = 0; s < todo; ++s)
        fused_pass(IBD_MODE_EULER, t, &w, table, stride, yoff, zoff, kface, barea, bpatch, inv_vol,
                   row, in[1], in[2], src_cell, src_watts, st, 0, 0, 0, 0, lid);
}

/* One RKL2 stage of one super-step (rkl2.cpp Rkl2Step::run, stages kept as increments D_j =
 * Y_j - Y_0; Y_0 is the field itself until the super-step ends), for the particles whose
 * super-step `superstep` (counted from `done`) has a stage j: the host enqueues j = 1 .. s + 1
 * in order (one launch per stage: pocl compiles barriers inside nested loops slowly):
 *   j = 1       m0 = M(Y_0), D_1 = mu~_1 tau m0, D_0 = 0
 *   2 <= j <= s  Y = Y_0 + D_{j-1}; D_j = mu_j D_{j-1} + nu_j D_{j-2} + mu~_j tau M(Y) + gamma~_j tau m0
 *   j = s + 1   T = Y_0 + D_s (the super-step's result)
 * D_j is kept in increment buffer (j - 1) mod 3 (D_0 in buffer 2). scratch holds
 * IBD_RKL2_SCRATCH_FIELDS fields per work-group: m0, the three increments, the stage field. The
 * rate scale 1 / (rho c_p L^3) is params[3]. */
#ifdef IBD_LOCAL
__attribute__((reqd_work_group_size(IBD_LOCAL, 1, 1)))
#endif
__kernel void ibd_rkl2_stage(int done, int superstep, int j, int first_particle,
                             __global ibd_real* restrict fields, int field_first,
                             __global ibd_real* restrict scratch,
                             __global const ibd_real* table, int stride, int yoff, int zoff,
                             __global const ibd_real* kface, __global const ibd_real* barea,
                             __global const uchar* bpatch, __global const ibd_real* inv_vol,
                             __global const ibd_real* params, int pstride,
                             __global const int* info, __global const int* src_cell,
                             __global const ibd_real* src_watts, __global const ibd_real* coef,
                             IBD_LOCAL_ARGS) {
    IBD_PLANES(w);
    const int g = (int)get_group_id(0), lid = (int)get_local_id(0);
    const int p = first_particle + g;
    const int cells = N * NN;
    __global const int* in = info + IBD_INFO_STRIDE * p;
    const int stages = in[4];
    /* uniform over the work-group */
    if (in[5] != IBD_SCHEME_RKL2 || done + superstep >= in[0] || j > stages + 1) return;
    __global ibd_real* t = fields + (size_t)(field_first + g) * (size_t)cells;
    __global ibd_real* m0 = scratch + (size_t)g * IBD_RKL2_SCRATCH_FIELDS * (size_t)cells;
    __global ibd_real* buf0 = m0 + cells;
    __global ibd_real* field = m0 + 4 * cells;
    __global const ibd_real* row = params + (size_t)p * (size_t)pstride;
    __global const ibd_real* k = coef + in[3];
    if (j == stages + 1) {
        __global const ibd_real* last = buf0 + ((stages - 1) % 3) * cells;
        for (int c = lid; c < cells; c += L) t[c] = t[c] + last[c];
        return;
    }
    clear_boundary_fluxes(&w, lid);
    prepare_boundary(&w, kface, barea, bpatch, row, lid);
    if (j == 1) {
        ibd_stage st = {0, 0, k[0], 0, row[3]};
        fused_pass(IBD_MODE_RATE0, t, &w, table, stride, yoff, zoff, kface, barea, bpatch, inv_vol,
                   row, in[1], in[2], src_cell, src_watts, st, m0, buf0, buf0 + 2 * cells, 0, lid);
        return;
    }
    __global ibd_real* prev1 = buf0 + ((j - 2) % 3) * cells;
    __global ibd_real* prev2 = buf0 + (j % 3) * cells;
    __global ibd_real* out = buf0 + ((j - 1) % 3) * cells;
    for (int c = lid; c < cells; c += L) field[c] = t[c] + prev1[c];
    barrier(CLK_GLOBAL_MEM_FENCE);
    __global const ibd_real* kj = k + 1 + 4 * (j - 2);
    ibd_stage st = {kj[0], kj[1], kj[2], kj[3], row[3]};
    fused_pass(IBD_MODE_STAGE, field, &w, table, stride, yoff, zoff, kface, barea, bpatch, inv_vol,
               row, in[1], in[2], src_cell, src_watts, st, m0, prev1, prev2, out, lid);
}
