/*
 * ibd_diffusion.cl -- forward Euler sub-steps of the IBD diffusion operator for a packet of
 * particles, the same per-cell arithmetic as the CPU engine (kernels/ibd_kernel.h).
 *
 * Build options (src_fix_ibd/opencl/program.cpp): -I <kernels dir> -D ibd_real=float|double,
 * -D IBD_DOUBLE=1 for double (enables cl_khr_fp64), -D IBD_NO_CONTRACT=1 to forbid fused
 * multiply-add contraction (closest to the CPU engine's rounding).
 *
 * One work-group per particle; its work-items stride over the particle's cells. A sub-step is
 * the CPU engine's sequence (integrators.cpp advance_euler):
 *   pass 1  g = per-index gradients of every cell            (ibd_cell_gradients)
 *   pass 2  r = heat gained by every cell, W                  (ibd_cell_residual)
 *   pass 3  r[cell] += watts for the particle's point sources, in order (work-item 0)
 *   pass 4  T += step_scale * r * inv_vol, step_scale = h_sub / (rho c_p L^3)
 * with work-group barriers between passes. A launch runs `steps` sub-steps, stopping early
 * for particles that need fewer this advance (info[0]); `done` sub-steps were run before.
 *
 * Per-particle rows (src_fix_ibd/core/ibd/pool.hpp PoolPlan): params[p * pstride + ...] =
 * flux_scale, area_scale, step_scale, 1 / (rho c_p L^3), patch table; info[IBD_INFO_STRIDE p ..]
 * = sub-steps, first source, end of sources, (RKL2), (RKL2), scheme (ibd_kernel.h). The fused
 * kernel of ibd_fused.cl replaces this one where the grid's planes fit the local memory.
 */
#include "ibd_cl_prelude.h"

/* Cell coordinates of linear index c (x slowest), see ibd_cell. */
static inline void ibd_cell_coords(int n, int c, int* p0, int* p1, int* p2) {
    *p0 = c / (n * n);
    *p1 = (c / n) % n;
    *p2 = c % n;
}

__kernel void ibd_euler_packet(int n, int done, int steps,
                               int first_particle,  /* row of work-group 0 in params/info */
                               __global ibd_real* fields,
                               int field_first,     /* work-group w owns particle field_first + w */
                               __global ibd_real* scratch, /* IBD_SCRATCH_FIELDS cells per work-group */
                               __global const ibd_real* kface,
                               __global const ibd_real* barea,
                               __global const uchar* bpatch,
                               __global const ibd_real* inv_vol,
                               __global const ibd_real* params, int pstride,
                               __global const int* info,
                               __global const int* src_cell,
                               __global const ibd_real* src_watts) {
    const int w = (int)get_group_id(0);
    const int p = first_particle + w;
    const int cells = n * n * n;
    const int lid = (int)get_local_id(0), lsize = (int)get_local_size(0);
    __global ibd_real* t = fields + (size_t)(field_first + w) * (size_t)cells;
    __global ibd_real* g = scratch + (size_t)w * IBD_SCRATCH_FIELDS * (size_t)cells;
    __global ibd_real* r = g + 3 * cells;
    __global const ibd_real* row = params + (size_t)p * (size_t)pstride;
    const ibd_real flux_scale = row[0], area_scale = row[1], step_scale = row[2];
    __global const ibd_real* patch = row + IBD_PARAM_HEAD;
    __global const int* in = info + IBD_INFO_STRIDE * p;
    const int nsub = in[5] == IBD_SCHEME_EULER ? in[0] : 0, src_begin = in[1], src_end = in[2];
    int todo = nsub - done;
    if (todo > steps) todo = steps;  /* uniform over the work-group */
    int p0, p1, p2;
    for (int s = 0; s < todo; ++s) {
        for (int c = lid; c < cells; c += lsize) {
            ibd_cell_coords(n, c, &p0, &p1, &p2);
            ibd_cell_gradients(n, p0, p1, p2, t, bpatch, patch, g);
        }
        barrier(CLK_GLOBAL_MEM_FENCE);
        for (int c = lid; c < cells; c += lsize) {
            ibd_cell_coords(n, c, &p0, &p1, &p2);
            r[c] = ibd_cell_residual(n, p0, p1, p2, t, g, kface, barea, bpatch, patch,
                                     flux_scale, area_scale);
        }
        barrier(CLK_GLOBAL_MEM_FENCE);
        if (lid == 0)
            for (int q = src_begin; q < src_end; ++q) r[src_cell[q]] += src_watts[q];
        barrier(CLK_GLOBAL_MEM_FENCE);
        for (int c = lid; c < cells; c += lsize) t[c] += step_scale * r[c] * inv_vol[c];
        barrier(CLK_GLOBAL_MEM_FENCE);
    }
}

/* Fill n values with a quiet NaN (debug poisoning of device-side scratch). */
__kernel void ibd_fill_nan(__global ibd_real* x, int count) {
    const int i = (int)get_global_id(0);
    if (i < count) x[i] = (ibd_real)NAN;
}

/* out[k] = x[index[k]]: the cells of fields held on the device that the host reads (contact
 * patches' probe cells, ParticlePool::gather_requested). */
__kernel void ibd_gather(__global const ibd_real* x, __global const long* index, int count,
                         __global ibd_real* out) {
    const int k = (int)get_global_id(0);
    if (k < count) out[k] = x[index[k]];
}

/* x[first .. first + count) = value: a field the host set uniform (ParticlePool::fill) is set
 * on the device from its one value. */
__kernel void ibd_fill_value(__global ibd_real* x, long first, int count, ibd_real value) {
    const int i = (int)get_global_id(0);
    if (i < count) x[first + i] = value;
}
