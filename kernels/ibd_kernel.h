/*
 * ibd_kernel.h -- the per-node arithmetic of the IBD diffusion operator, shared verbatim by the
 * C++ CPU engine and the OpenCL kernels.
 *
 * Written in the C99 subset that OpenCL C also accepts. The file has no include guard on
 * purpose: C++ includes it once per precision inside a namespace with `ibd_real` defined
 * (see src_fix_ibd/core/ibd/kernel.hpp); an OpenCL program includes it once with
 * `-D ibd_real=float|double`.
 *
 * Discretisation (docs/method.md section 2): cell-centred finite volumes on the computational cube
 * [-1,1]^3 with n cells per direction, spacing h = 2/n. The conserved quantity is
 * J rho c_p T; the flux through a face normal to xi_d is
 *     F = h^2 * (Khat_dd dT/dxi_d + Khat_de dT/dxi_e + Khat_df dT/dxi_f)
 * with Khat = J F^-1 K F^-T evaluated at the face centre. Face centres never coincide with the
 * eight singular cube corners, so the metric is never evaluated there (docs/method.md section 1).
 * Every interior face flux is computed by one function with the same operands from both sides,
 * so what leaves one cell enters its neighbour bit for bit and total heat changes only through
 * the boundary.
 *
 * Units: the metric arrays describe the unit shape (largest semi-axis 1) with K = I; the caller
 * passes flux_scale = k * L * h and area_scale = L^2 for a particle of size L and conductivity k.
 * Face coefficients are multiplied by h^2/h = h, tangential gradients are "per index" (h dT/dxi).
 *
 * Layouts (all row-major, x slowest):
 *   cell (i,j,k)                : (i*n + j)*n + k
 *   kface[d][c][face]           : d = normal direction, c = 0,1,2 for Khat_dd, Khat_de, Khat_df
 *                                 with e = (d+1)%3, f = (d+2)%3; face = (p_d*n + p_e)*n + p_f,
 *                                 p_d in [0,n]; block size (n+1)*n*n
 *   barea[d][side][p_e*n + p_f] : boundary face area of the unit shape (h^2 included)
 *   bpatch[d][side][p_e*n + p_f]: patch id of each boundary face
 *   patch[id][4]                : type, value, h_conv, t_inf (IBD_BC_* below, physical units)
 */

#ifndef IBD_FN
#  ifdef __OPENCL_VERSION__
#    define IBD_FN inline
#  else
#    define IBD_FN static inline
#  endif
#endif
#ifndef IBD_GLOBAL
#  ifdef __OPENCL_VERSION__
#    define IBD_GLOBAL __global
#  else
#    define IBD_GLOBAL
#  endif
#endif

#ifdef __OPENCL_VERSION__
/* Interior faces are evaluated from both sides and must agree bit for bit. */
#pragma OPENCL FP_CONTRACT OFF
#endif

#ifndef IBD_BC_TYPES_DEFINED
#define IBD_BC_TYPES_DEFINED
/* Boundary patch types, stored as the first of the four patch parameters. */
#define IBD_BC_NEUMANN 0   /* value = heat flux into the body, W/m^2 (0 = adiabatic) */
#define IBD_BC_DIRICHLET 1 /* value = surface temperature, K */
#define IBD_BC_ROBIN 2     /* h_conv W/(m^2 K) to a fluid at t_inf, K */
#define IBD_PATCH_STRIDE 4
#endif

#ifndef IBD_LAYOUT_DEFINED
#define IBD_LAYOUT_DEFINED
/* Per-particle tables of a pool advance (src_fix_ibd/core/ibd/pool.hpp PoolPlan), read by the
 * OpenCL kernels: a parameter row is IBD_PARAM_HEAD numbers (flux_scale, area_scale,
 * step_scale, 1 / (rho c_p L^3)) followed by the patch table; an info row is IBD_INFO_STRIDE
 * ints (sub-steps, first source, end of sources, first RKL2 coefficient, RKL2 stages, scheme
 * IBD_SCHEME_*). Scratch per particle, in cell arrays: IBD_SCRATCH_FIELDS for the two-pass Euler
 * kernel (gradients, residual), IBD_RKL2_SCRATCH_FIELDS for the fused RKL2 kernel (M(Y0), three
 * stage increments, the stage field), IBD_FCT_SCRATCH_FIELDS plus three face blocks for
 * euler-fct (gradients, residual, low-order field, R+, R-; the cross fluxes). */
#define IBD_PARAM_HEAD 4
#define IBD_INFO_STRIDE 6
#define IBD_SCRATCH_FIELDS 4
#define IBD_RKL2_SCRATCH_FIELDS 5
#define IBD_FCT_SCRATCH_FIELDS 7
#define IBD_SCHEME_EULER 0
#define IBD_SCHEME_RKL2 1
#define IBD_SCHEME_FCT 2
#endif

/* Index of cell p = (p0,p1,p2). */
IBD_FN int ibd_cell(int n, int p0, int p1, int p2) { return (p0 * n + p1) * n + p2; }

/* Index of the face of direction d whose normal coordinate is pd, tangential pe, pf. */
IBD_FN int ibd_face(int n, int pd, int pe, int pf) { return (pd * n + pe) * n + pf; }

/* Offset of boundary face (d, side) with tangential coordinates pe, pf in barea/bpatch. */
IBD_FN int ibd_bface(int n, int d, int side, int pe, int pf) {
    return ((d * 2 + side) * n + pe) * n + pf;
}

/* Stride of the cell index along direction d. */
IBD_FN int ibd_stride(int n, int d) { return d == 0 ? n * n : (d == 1 ? n : 1); }

/* Interior face flux, heat gained by the low-side cell L from its high-side neighbour R, in
 * units of flux_scale: Khat_dd (T_R - T_L) + Khat_de <dT_e> + Khat_df <dT_f>, where <dT_e> is
 * the mean of the per-index tangential gradients of the two cells (docs/method.md section 2). */
IBD_FN ibd_real ibd_interior_flux(ibd_real kdd, ibd_real kde, ibd_real kdf,
                                  ibd_real t_low, ibd_real t_high,
                                  ibd_real ge_low, ibd_real ge_high,
                                  ibd_real gf_low, ibd_real gf_high) {
    return kdd * (t_high - t_low) +
           (ibd_real)0.5 * (kde * (ge_low + ge_high) + kdf * (gf_low + gf_high));
}

/* ibd_interior_flux with the cross coefficients pre-halved (kde_half = Khat_de / 2, kdf_half =
 * Khat_df / 2, the fused sweeps' tables): halving is exact, so the result is bit-identical. */
IBD_FN ibd_real ibd_interior_flux_halved(ibd_real kdd, ibd_real kde_half, ibd_real kdf_half,
                                         ibd_real t_low, ibd_real t_high,
                                         ibd_real ge_low, ibd_real ge_high,
                                         ibd_real gf_low, ibd_real gf_high) {
    return kdd * (t_high - t_low) + (kde_half * (ge_low + ge_high) + kdf_half * (gf_low + gf_high));
}

/* Boundary face flux, heat gained by cell P (temperature tp), in watts. The normal gradient
 * uses the half-cell distance to the face; tangential derivatives of the boundary data are
 * left out (they vanish for data uniform on a patch). Robin: the convective resistance
 * 1/(h A) in series with the half-cell conduction resistance 1/G. */
IBD_FN ibd_real ibd_boundary_flux(int type, ibd_real value, ibd_real h_conv, ibd_real t_inf,
                                  ibd_real kdd, ibd_real area, ibd_real tp,
                                  ibd_real flux_scale, ibd_real area_scale);

/* A boundary face as three numbers, heat into the cell = coef (target - T_P) + q (the fused
 * sweeps prepare them once per particle): Dirichlet coef = G, target = the value; Robin coef =
 * G h A / (G + h A), target = t_inf; Neumann q = value A. The products are associated as in
 * ibd_boundary_flux, G = (2 flux_scale) kdd, h A = (h_conv area_scale) area, so both give the
 * same bits. */
IBD_FN void ibd_boundary_coefficients(int type, ibd_real value, ibd_real h_conv, ibd_real t_inf,
                                      ibd_real kdd, ibd_real area, ibd_real flux_scale,
                                      ibd_real area_scale, ibd_real* coef, ibd_real* target,
                                      ibd_real* q) {
    ibd_real g = (ibd_real)2 * flux_scale * kdd;
    *coef = (ibd_real)0;
    *target = (ibd_real)0;
    *q = (ibd_real)0;
    if (type == IBD_BC_DIRICHLET) {
        *coef = g;
        *target = value;
    } else if (type == IBD_BC_ROBIN) {
        ibd_real ha = h_conv * area_scale * area;
        *coef = ha > (ibd_real)0 ? g * ha / (g + ha) : (ibd_real)0;
        *target = t_inf;
    } else {
        *q = value * area_scale * area;
    }
}

IBD_FN ibd_real ibd_boundary_heat(ibd_real coef, ibd_real target, ibd_real q, ibd_real tp) {
    return coef * (target - tp) + q;
}

IBD_FN ibd_real ibd_boundary_flux(int type, ibd_real value, ibd_real h_conv, ibd_real t_inf,
                                  ibd_real kdd, ibd_real area, ibd_real tp,
                                  ibd_real flux_scale, ibd_real area_scale) {
    ibd_real coef, target, q;
    ibd_boundary_coefficients(type, value, h_conv, t_inf, kdd, area, flux_scale, area_scale,
                              &coef, &target, &q);
    return ibd_boundary_heat(coef, target, q, tp);
}

#if !defined(__OPENCL_VERSION__) || defined(IBD_DOUBLE) || defined(IBD_FP64)
/* Temperature on a boundary face (the surface column is the area-weighted mean of these,
 * docs/method.md 2.5): Dirichlet the imposed value; Robin from flux continuity across the
 * half cell, G (ts - tp) = h A (t_inf - ts) with G = 2 flux_scale kdd and h A = (h_conv
 * area_scale) area; Neumann the adjacent cell's. In double (needs cl_khr_fp64 in OpenCL). */
IBD_FN double ibd_surface_temperature(int type, ibd_real value, ibd_real h_conv, ibd_real t_inf,
                                      ibd_real kdd, ibd_real area, ibd_real tp,
                                      ibd_real flux_scale, ibd_real area_scale) {
    if (type == IBD_BC_DIRICHLET) return (double)value;
    if (type == IBD_BC_ROBIN) {
        double g = 2.0 * (double)flux_scale * (double)kdd;
        double ha = (double)(h_conv * area_scale) * (double)area;
        return (g * (double)tp + ha * (double)t_inf) / (g + ha);
    }
    return (double)tp;
}
#endif

/* Per-index gradient h dT/dxi at a cell whose two neighbours along xi are cells: the centred
 * difference (halving is exact: the same bits as dividing by 2). */
IBD_FN ibd_real ibd_centred_gradient(ibd_real t_low, ibd_real t_high) {
    return (t_high - t_low) * (ibd_real)0.5;
}

/* Per-index gradients next to a boundary face, second order in h (docs/method.md section 2.3):
 * the derivative at the cell centre of the quadratic through the cell and its two inner
 * neighbours (a flux face: Neumann or Robin), or through the face value half a cell away, the
 * cell and its inner neighbour (a Dirichlet face). t0 is the boundary cell, t1 (t2) one (two)
 * cells inward, tb the Dirichlet value; "low" faces sit at index 0, "high" faces at n - 1. The
 * first-order one-sided difference t1 - t0 these replace made the grid's surface temperature
 * converge at first order on curved grids (the cross terms read it). */
IBD_FN ibd_real ibd_gradient_low_flux(ibd_real t0, ibd_real t1, ibd_real t2) {
    return ((ibd_real)3 * (t1 - t0) - (t2 - t1)) * (ibd_real)0.5;
}
IBD_FN ibd_real ibd_gradient_high_flux(ibd_real t0, ibd_real t1, ibd_real t2) {
    return ((ibd_real)3 * (t0 - t1) - (t1 - t2)) * (ibd_real)0.5;
}
IBD_FN ibd_real ibd_gradient_low_dirichlet(ibd_real tb, ibd_real t0, ibd_real t1) {
    return ((ibd_real)4 * (t0 - tb) + (t1 - t0)) / (ibd_real)3;
}
IBD_FN ibd_real ibd_gradient_high_dirichlet(ibd_real tb, ibd_real t0, ibd_real t1) {
    return ((ibd_real)4 * (tb - t0) + (t0 - t1)) / (ibd_real)3;
}

/* Is the one-sided gradient along e at cell p second order? Yes next to one boundary face;
 * cells on a cube edge or corner (a boundary face also across e's tangential directions), the
 * most skewed cells of the map, and grids of fewer than 3 cells keep the first-order forms: the
 * second-order ones there made RKL2 leave its stability region (docs/method.md section 2.3). */
IBD_FN int ibd_second_order_gradient(int n, int pe, int pf) {
    return n >= 3 && pe > 0 && pe < n - 1 && pf > 0 && pf < n - 1;
}

/* One-sided per-index gradient at a cell next to a low (index 0) or high (index n - 1) boundary
 * face along e: the second-order forms above where `second` (ibd_second_order_gradient), else the
 * first-order difference to the inner neighbour t1 and the face (a Dirichlet value tb half a cell
 * away) or the cell itself. t2 is read only when `second`. */
IBD_FN ibd_real ibd_gradient_low(int second, int dirichlet, ibd_real tb, ibd_real t0,
                                 ibd_real t1, ibd_real t2) {
    if (!second) return (t1 - (dirichlet ? tb : t0)) / (dirichlet ? (ibd_real)1.5 : (ibd_real)1);
    return dirichlet ? ibd_gradient_low_dirichlet(tb, t0, t1) : ibd_gradient_low_flux(t0, t1, t2);
}
IBD_FN ibd_real ibd_gradient_high(int second, int dirichlet, ibd_real tb, ibd_real t0,
                                  ibd_real t1, ibd_real t2) {
    if (!second) return ((dirichlet ? tb : t0) - t1) / (dirichlet ? (ibd_real)1.5 : (ibd_real)1);
    return dirichlet ? ibd_gradient_high_dirichlet(tb, t0, t1) : ibd_gradient_high_flux(t0, t1, t2);
}

/* Sums of a cell's six face fluxes in units of flux_scale, times flux_scale (the order of
 * ibd_cell_residual): an inner cell ((Xh - Xl) + (Yh - Yl)) + (Zh - Zl); a cell next to the
 * boundary (((((Xh - Xl) + Yh) - Yl) + Zh) - Zl), its boundary faces 0, plus b, its boundary
 * heat summed 0 + x + y + z. */
IBD_FN ibd_real ibd_inner_sum(ibd_real fs, ibd_real xl, ibd_real xh, ibd_real yl, ibd_real yh,
                              ibd_real zl, ibd_real zh) {
    return fs * (((xh - xl) + (yh - yl)) + (zh - zl));
}
IBD_FN ibd_real ibd_edge_sum(ibd_real fs, ibd_real xl, ibd_real xh, ibd_real yl, ibd_real yh,
                             ibd_real zl, ibd_real zh, ibd_real b) {
    return fs * (((((xh - xl) + yh) - yl) + zh) - zl) + b;
}

/* Per-index gradient h dT/dxi_e at cell p: centred inside; next to a boundary face the
 * second-order one-sided forms above, or (ibd_second_order_gradient false) the first-order ones:
 * the missing neighbour is the boundary face, a Dirichlet value half a cell away, otherwise the
 * cell itself. */
IBD_FN ibd_real ibd_tangent_gradient(int n, int p0, int p1, int p2, int e,
                                     IBD_GLOBAL const ibd_real* t,
                                     IBD_GLOBAL const unsigned char* bpatch,
                                     IBD_GLOBAL const ibd_real* patch) {
    int p[3];
    p[0] = p0; p[1] = p1; p[2] = p2;
    int c = ibd_cell(n, p0, p1, p2);
    int s = ibd_stride(n, e);
    int pe = p[(e + 1) % 3], pf = p[(e + 2) % 3];
    if (p[e] > 0 && p[e] < n - 1) return ibd_centred_gradient(t[c - s], t[c + s]);
    if (n >= 2) {
        int side = p[e] == 0 ? 0 : 1;
        int second = ibd_second_order_gradient(n, pe, pf);
        int two = second ? 2 * s : s; /* t2 is read only by the second-order forms */
        IBD_GLOBAL const ibd_real* q = patch + IBD_PATCH_STRIDE * bpatch[ibd_bface(n, e, side, pe, pf)];
        int dirichlet = (int)q[0] == IBD_BC_DIRICHLET;
        if (side == 0) return ibd_gradient_low(second, dirichlet, q[1], t[c], t[c + s], t[c + two]);
        return ibd_gradient_high(second, dirichlet, q[1], t[c], t[c - s], t[c - two]);
    }
    /* one cell across: both neighbours are boundary faces */
    ibd_real lo, hi, dist = (ibd_real)0;
    if (p[e] > 0) {
        lo = t[c - s]; dist += (ibd_real)1;
    } else {
        IBD_GLOBAL const ibd_real* q = patch + IBD_PATCH_STRIDE * bpatch[ibd_bface(n, e, 0, pe, pf)];
        if ((int)q[0] == IBD_BC_DIRICHLET) { lo = q[1]; dist += (ibd_real)0.5; } else { lo = t[c]; }
    }
    if (p[e] < n - 1) {
        hi = t[c + s]; dist += (ibd_real)1;
    } else {
        IBD_GLOBAL const ibd_real* q = patch + IBD_PATCH_STRIDE * bpatch[ibd_bface(n, e, 1, pe, pf)];
        if ((int)q[0] == IBD_BC_DIRICHLET) { hi = q[1]; dist += (ibd_real)0.5; } else { hi = t[c]; }
    }
    return (hi - lo) / dist;
}

/* Is cell p at least one cell away from every boundary face? Such cells take the branch-free
 * paths below, which give bit-identical results to the general ones. */
IBD_FN int ibd_is_inner(int n, int p0, int p1, int p2) {
    return p0 > 0 && p1 > 0 && p2 > 0 && p0 < n - 1 && p1 < n - 1 && p2 < n - 1;
}

/* The three per-index gradients of cell c, stored as g[d * cells + c] (pass 1 of a sweep). */
IBD_FN void ibd_cell_gradients(int n, int p0, int p1, int p2,
                               IBD_GLOBAL const ibd_real* t,
                               IBD_GLOBAL const unsigned char* bpatch,
                               IBD_GLOBAL const ibd_real* patch,
                               IBD_GLOBAL ibd_real* g) {
    int cells = n * n * n;
    int c = ibd_cell(n, p0, p1, p2);
    if (ibd_is_inner(n, p0, p1, p2)) {
        g[c] = ibd_centred_gradient(t[c - n * n], t[c + n * n]);
        g[cells + c] = ibd_centred_gradient(t[c - n], t[c + n]);
        g[2 * cells + c] = ibd_centred_gradient(t[c - 1], t[c + 1]);
        return;
    }
    for (int d = 0; d < 3; ++d)
        g[d * cells + c] = ibd_tangent_gradient(n, p0, p1, p2, d, t, bpatch, patch);
}

/* Heat gained by cell (low) through its face towards cell low + e_d, both cells inside, in
 * units of flux_scale; g holds the gradients of pass 1. */
/* Flux through the face of direction d at face index `face` between cells cl and ch = cl + s_d;
 * e, f the tangential directions. Same operands as ibd_face_flux_between. */
IBD_FN ibd_real ibd_face_flux_at(IBD_GLOBAL const ibd_real* kd, int block, int face, int cl, int ch,
                                 IBD_GLOBAL const ibd_real* t, IBD_GLOBAL const ibd_real* ge,
                                 IBD_GLOBAL const ibd_real* gf) {
    return ibd_interior_flux(kd[face], kd[block + face], kd[2 * block + face], t[cl], t[ch],
                             ge[cl], ge[ch], gf[cl], gf[ch]);
}

IBD_FN ibd_real ibd_face_flux_between(int n, int d, int l0, int l1, int l2,
                                      IBD_GLOBAL const ibd_real* t,
                                      IBD_GLOBAL const ibd_real* g,
                                      IBD_GLOBAL const ibd_real* kface) {
    int e = (d + 1) % 3, f = (d + 2) % 3;
    int lp[3];
    lp[0] = l0; lp[1] = l1; lp[2] = l2;
    int cells = n * n * n;
    int block = (n + 1) * n * n;
    int cl = ibd_cell(n, l0, l1, l2);
    return ibd_face_flux_at(kface + d * 3 * block, block, ibd_face(n, lp[d] + 1, lp[e], lp[f]), cl,
                            cl + ibd_stride(n, d), t, g + e * cells, g + f * cells);
}

/* ibd_cell_residual for an inner cell (ibd_is_inner): six interior faces, no branches. */
IBD_FN ibd_real ibd_inner_cell_residual(int n, int i, int j, int k,
                                        IBD_GLOBAL const ibd_real* t,
                                        IBD_GLOBAL const ibd_real* g,
                                        IBD_GLOBAL const ibd_real* kface, ibd_real flux_scale) {
    int cells = n * n * n, block = (n + 1) * n * n;
    int c = ibd_cell(n, i, j, k), sx = n * n, sy = n;
    IBD_GLOBAL const ibd_real* gx = g;
    IBD_GLOBAL const ibd_real* gy = g + cells;
    IBD_GLOBAL const ibd_real* gz = g + 2 * cells;
    IBD_GLOBAL const ibd_real* kx = kface;
    IBD_GLOBAL const ibd_real* ky = kface + 3 * block;
    IBD_GLOBAL const ibd_real* kz = kface + 6 * block;
    /* x faces: e = y, f = z; y faces: e = z, f = x; z faces: e = x, f = y */
    return ibd_inner_sum(flux_scale,
                         ibd_face_flux_at(kx, block, ibd_face(n, i, j, k), c - sx, c, t, gy, gz),
                         ibd_face_flux_at(kx, block, ibd_face(n, i + 1, j, k), c, c + sx, t, gy, gz),
                         ibd_face_flux_at(ky, block, ibd_face(n, j, k, i), c - sy, c, t, gz, gx),
                         ibd_face_flux_at(ky, block, ibd_face(n, j + 1, k, i), c, c + sy, t, gz, gx),
                         ibd_face_flux_at(kz, block, ibd_face(n, k, i, j), c - 1, c, t, gx, gy),
                         ibd_face_flux_at(kz, block, ibd_face(n, k + 1, i, j), c, c + 1, t, gx, gy));
}

/* Heat gained by cell p through its boundary face (d, side), in watts. */
IBD_FN ibd_real ibd_cell_boundary_flux(int n, int d, int side, int p0, int p1, int p2,
                                       IBD_GLOBAL const ibd_real* t,
                                       IBD_GLOBAL const ibd_real* kface,
                                       IBD_GLOBAL const ibd_real* barea,
                                       IBD_GLOBAL const unsigned char* bpatch,
                                       IBD_GLOBAL const ibd_real* patch,
                                       ibd_real flux_scale, ibd_real area_scale) {
    int p[3];
    p[0] = p0; p[1] = p1; p[2] = p2;
    int e = (d + 1) % 3, f = (d + 2) % 3;
    int block = (n + 1) * n * n;
    int bf = ibd_bface(n, d, side, p[e], p[f]);
    IBD_GLOBAL const ibd_real* q = patch + IBD_PATCH_STRIDE * bpatch[bf];
    ibd_real kdd = kface[(d * 3 + 0) * block + ibd_face(n, side * n, p[e], p[f])];
    return ibd_boundary_flux((int)q[0], q[1], q[2], q[3], kdd, barea[bf],
                             t[ibd_cell(n, p0, p1, p2)], flux_scale, area_scale);
}

/* Net heat gained by cell p per unit time, in watts (sources excluded): the sum over its six
 * faces (pass 2 of a sweep; g from ibd_cell_gradients). Dividing by rho c_p L^3 vol[p] gives
 * dT/dt. */
IBD_FN ibd_real ibd_cell_residual(int n, int p0, int p1, int p2,
                                  IBD_GLOBAL const ibd_real* t,
                                  IBD_GLOBAL const ibd_real* g,
                                  IBD_GLOBAL const ibd_real* kface,
                                  IBD_GLOBAL const ibd_real* barea,
                                  IBD_GLOBAL const unsigned char* bpatch,
                                  IBD_GLOBAL const ibd_real* patch,
                                  ibd_real flux_scale, ibd_real area_scale) {
    if (ibd_is_inner(n, p0, p1, p2))
        return ibd_inner_cell_residual(n, p0, p1, p2, t, g, kface, flux_scale);
    int p[3];
    p[0] = p0; p[1] = p1; p[2] = p2;
    ibd_real interior = (ibd_real)0, boundary = (ibd_real)0;
    for (int d = 0; d < 3; ++d) {
        if (p[d] < n - 1) {
            interior += ibd_face_flux_between(n, d, p0, p1, p2, t, g, kface);
        } else {
            boundary += ibd_cell_boundary_flux(n, d, 1, p0, p1, p2, t, kface, barea, bpatch,
                                               patch, flux_scale, area_scale);
        }
        if (p[d] > 0) {
            int q[3];
            q[0] = p0; q[1] = p1; q[2] = p2;
            q[d] -= 1;
            interior -= ibd_face_flux_between(n, d, q[0], q[1], q[2], t, g, kface);
        } else {
            boundary += ibd_cell_boundary_flux(n, d, 0, p0, p1, p2, t, kface, barea, bpatch,
                                               patch, flux_scale, area_scale);
        }
    }
    return flux_scale * interior + boundary;
}

/*
 * Heat generated inside the particle (docs/method.md, "Heat generated inside particles"), W/m^3:
 * a constant part q0 plus a zero-order Arrhenius part rho Q A exp(-E / (R T)), passed as
 * rho_qa = rho Q A (W/m^3) and e_over_r = E / R_gas (K). At T <= 0 K the Arrhenius part is 0.
 * The slope d q'''/dT is what the implicit schemes linearise with and what bounds the step.
 */
IBD_FN ibd_real ibd_arrhenius_rate(ibd_real rho_qa, ibd_real e_over_r, ibd_real t) {
    return t > (ibd_real)0 ? rho_qa * exp(-e_over_r / t) : (ibd_real)0;
}

IBD_FN ibd_real ibd_generation_rate(ibd_real q0, ibd_real rho_qa, ibd_real e_over_r, ibd_real t) {
    return q0 + ibd_arrhenius_rate(rho_qa, e_over_r, t);
}

IBD_FN ibd_real ibd_generation_slope(ibd_real rho_qa, ibd_real e_over_r, ibd_real t) {
    return t > (ibd_real)0 ? ibd_arrhenius_rate(rho_qa, e_over_r, t) * e_over_r / (t * t) : (ibd_real)0;
}

/*
 * Temperature-dependent properties (docs/method.md section 2.9). The metric arrays stay those of
 * unit conductivity (K / k for an anisotropic material); each face multiplies its whole flux,
 * cross terms included, by its own conductivity k_face (W/(m K)), taken from the temperatures on
 * its two sides. With flux_scale = L h (k = 1) the result is in watts.
 */
IBD_FN ibd_real ibd_face_flux_conducting(ibd_real k_face, ibd_real flux_scale,
                                         IBD_GLOBAL const ibd_real* kd, int block, int face,
                                         int cl, int ch, IBD_GLOBAL const ibd_real* t,
                                         IBD_GLOBAL const ibd_real* ge,
                                         IBD_GLOBAL const ibd_real* gf) {
    return flux_scale * k_face * ibd_face_flux_at(kd, block, face, cl, ch, t, ge, gf);
}

/* Boundary face flux (ibd_boundary_flux) of a face whose conductivity is k_face. */
IBD_FN ibd_real ibd_boundary_flux_conducting(ibd_real k_face, int type, ibd_real value,
                                             ibd_real h_conv, ibd_real t_inf, ibd_real kdd,
                                             ibd_real area, ibd_real tp, ibd_real flux_scale,
                                             ibd_real area_scale) {
    return ibd_boundary_flux(type, value, h_conv, t_inf, kdd, area, tp, flux_scale * k_face,
                             area_scale);
}

/* Explicit increment of a cell's stored-heat variable (T, or the specific enthalpy H with a c_p
 * table) by `heat` W over a step: step_per_capacity = h / (rho c L^3), c = c_p for T and 1 for
 * H; inv_vol the unit-shape 1 / cell volume. */
IBD_FN ibd_real ibd_stored_heat_increment(ibd_real heat, ibd_real inv_vol, ibd_real step_per_capacity) {
    return step_per_capacity * heat * inv_vol;
}
