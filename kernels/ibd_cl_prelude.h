/*
 * ibd_cl_prelude.h -- what every OpenCL program of kernels/ starts with: the build options'
 * precision (-D ibd_real=float|double, -D IBD_DOUBLE=1 or -D IBD_FP64=1 enable cl_khr_fp64),
 * no fused multiply-add under -D IBD_NO_CONTRACT=1 (closest to the CPU engine's rounding), the
 * per-scene sizes of the fused kernels (-D IBD_GRID=n, -D IBD_LOCAL=L; the defaults let a file
 * compile on its own), then the shared kernel header.
 */
#if defined(IBD_DOUBLE) || defined(IBD_FP64)
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif
#ifdef IBD_NO_CONTRACT
#pragma OPENCL FP_CONTRACT OFF
#endif
#ifndef ibd_real
#define ibd_real float
#endif
#ifndef IBD_GRID
#define IBD_GRID 8
#endif
#ifndef IBD_LOCAL
#define IBD_LOCAL 1
#endif
#define IBD_FN static inline
#include "ibd_kernel.h"
