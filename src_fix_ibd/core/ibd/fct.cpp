// Limited forward Euler (scheme "euler-fct").
//
// The linear scheme's cross-derivative terms (Khat_de dT/dxi_e) give negative stencil weights
// where the mapping is strongly skewed (the cube edges and corners, docs/method.md section 1.5), so values
// can leave the initial/boundary range (measured: -5.5e-4 in the report's corner scene at grid
// 16). Each interior face flux is split into the two-point part Khat_dd (T_R - T_L), which with
// the boundary fluxes forms a monotone (M-matrix) low-order scheme, and the cross part, which is
// antidiffusive. The low-order update is a convex combination below its step limit; the cross
// fluxes are then added, scaled per face by Zalesak's limiter (J. Comput. Phys. 31, 1979) so no
// cell leaves the range of its face neighbours' old and low-order values. Both parts are face
// fluxes, so heat is conserved exactly; where nothing is near an extremum the limiter is 1 and
// the scheme is the linear one.
#include "ibd/fct.hpp"
#include "ibd/schemes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "ibd/kernel.hpp"

namespace ibd {

template <class Real>
double fct_low_order_limit(const OperatorView<Real>& op, const Real* inv_vol, double inv_mass_scale) {
    const int n = op.n;
    const std::size_t block = static_cast<std::size_t>(n + 1) * n * n;
    auto mass = [&](std::size_t c) { return 1.0 / (inv_vol[c] * inv_mass_scale); };
    double limit = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const int p[3] = {i, j, k};
                double diag = 0;
                for (int d = 0; d < 3; ++d) {
                    const int e = (d + 1) % 3, f = (d + 2) % 3;
                    for (int side = 0; side < 2; ++side) {
                        const int pd = p[d] + side;  // face coordinate along d
                        const double kdd = op.kface[(d * 3) * block + kernel_double::ibd_face(n, pd, p[e], p[f])];
                        const bool boundary = (side == 0 && p[d] == 0) || (side == 1 && p[d] == n - 1);
                        if (!boundary) {
                            diag += op.flux_scale * kdd;
                            continue;
                        }
                        // Boundary conductance: the kernel's flux with T_P = 1 and zero data.
                        const Real* q = op.patch + IBD_PATCH_STRIDE * op.bpatch[bface_index(n, d, side, p[e], p[f])];
                        const int type = static_cast<int>(q[0]);
                        if (type == IBD_BC_NEUMANN) continue;
                        const double area = op.barea[bface_index(n, d, side, p[e], p[f])];
                        diag -= kernel_double::ibd_boundary_flux(type, 0.0, q[2], 0.0, kdd, area, 1.0,
                                                                op.flux_scale, op.area_scale);
                    }
                }
                const std::size_t c = static_cast<std::size_t>(cell_index(n, i, j, k));
                if (diag > 0) limit = std::min(limit, mass(c) / diag);
            }
    return limit;
}

template double fct_low_order_limit<double>(const OperatorView<double>&, const double*, double);
template double fct_low_order_limit<float>(const OperatorView<float>&, const float*, double);

namespace {

template <class Real> struct FctStep {
    Stepper<Real>& s;
    int n;
    std::size_t cells, block;
    Real *g, *low, *cross, *up, *down, *r;  // gradients, low-order field, cross fluxes,
                                             // P+ then R+, P- then R-, residual

    explicit FctStep(Stepper<Real>& st) : s(st), n(st.op.n), cells(st.cells) {
        block = static_cast<std::size_t>(n + 1) * n * n;
        g = s.gradient_scratch();
        low = s.scratch(0);
        up = s.scratch(1);
        down = s.scratch(2);
        r = s.scratch(3);
        thread_local std::vector<Real> faces;  // one value per face of each direction
        if (faces.size() < 3 * block) faces.resize(3 * block);
        cross = faces.data();
    }

    double mass(std::size_t c) const { return 1.0 / (s.inv_vol[c] * s.inv_mass_scale); }

    // Largest step for which the low-order update is a convex combination.
    double low_order_limit() const { return fct_low_order_limit(s.op, s.inv_vol, s.inv_mass_scale); }

    // One limited step of length h. Returns the heat that entered through the boundary, J.
    double step(double h) {
        const OperatorView<Real>& op = s.op;
        const Real* t = s.t;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k) Kernel<Real>::cell_gradients(n, i, j, k, t, op.bpatch, op.patch, g);
        // Low-order residual: two-point interior fluxes, boundary fluxes, sources.
        std::fill(r, r + cells, Real(0));
        double boundary_rate = 0;
        for (int d = 0; d < 3; ++d) {
            const int e = (d + 1) % 3, f = (d + 2) % 3;
            const Real* kd = op.kface + d * 3 * block;
            for (int pd = 0; pd <= n; ++pd)
                for (int pe = 0; pe < n; ++pe)
                    for (int pf = 0; pf < n; ++pf) {
                        int p[3];
                        p[d] = pd;
                        p[e] = pe;
                        p[f] = pf;
                        const int face = kernel_double::ibd_face(n, pd, pe, pf);
                        Real& a = cross[d * block + face];
                        a = 0;
                        if (pd == 0 || pd == n) {
                            p[d] = pd == 0 ? 0 : n - 1;
                            const double q = Kernel<Real>::cell_boundary_flux(
                                n, d, pd == n, p[0], p[1], p[2], t, op.kface, op.barea, op.bpatch,
                                op.patch, op.flux_scale, op.area_scale);
                            r[cell_index(n, p[0], p[1], p[2])] += q;
                            boundary_rate += q;
                            continue;
                        }
                        p[d] = pd - 1;
                        const int cl = cell_index(n, p[0], p[1], p[2]);
                        const int ch = cl + kernel_double::ibd_stride(n, d);
                        const Real full = Kernel<Real>::face_flux_at(kd, static_cast<int>(block), face, cl, ch,
                                                                     t, g + e * cells, g + f * cells);
                        const Real two_point = kd[face] * (t[ch] - t[cl]);
                        r[cl] += op.flux_scale * two_point;
                        r[ch] -= op.flux_scale * two_point;
                        a = op.flux_scale * (full - two_point);
                    }
        }
        for (const PointSource& p : *s.sources) r[p.cell] += p.watts;
        if (s.generates()) add_generation(s.generation, t, s.inv_vol, cells, s.volume_scale, r);
        for (std::size_t c = 0; c < cells; ++c) low[c] = static_cast<Real>(t[c] + h * r[c] / mass(c));
        limit_and_apply(h);
        return h * boundary_rate;
    }

    // Zalesak: per cell the room to its local bounds, per face the smaller admissible fraction.
    void limit_and_apply(double h) {
        const Real* t = s.t;
        std::fill(up, up + cells, Real(0));
        std::fill(down, down + cells, Real(0));
        for_each_interior_face([&](int, std::size_t fi, int cl, int ch) {
            const Real a = cross[fi];  // heat gained by cl
            if (a > 0) { up[cl] += a; down[ch] += a; } else { down[cl] -= a; up[ch] -= a; }
        });
        Real* ratio_up = up;  // P+ becomes R+ cell by cell (each read once before it is written)
        Real* ratio_down = down;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k) {
                    const int c = cell_index(n, i, j, k);
                    Real hi = std::max(t[c], low[c]), lo = std::min(t[c], low[c]);
                    const int p[3] = {i, j, k};
                    for (int d = 0; d < 3; ++d)
                        for (int sgn : {-1, 1}) {
                            const int q = p[d] + sgn;
                            if (q < 0 || q >= n) continue;
                            const int nb = c + sgn * kernel_double::ibd_stride(n, d);
                            hi = std::max({hi, t[nb], low[nb]});
                            lo = std::min({lo, t[nb], low[nb]});
                        }
                    const double m = mass(c) / h;
                    ratio_up[c] = up[c] > 0 ? static_cast<Real>(std::min(1.0, m * (hi - low[c]) / up[c])) : Real(1);
                    ratio_down[c] = down[c] > 0 ? static_cast<Real>(std::min(1.0, m * (low[c] - lo) / down[c])) : Real(1);
                }
        std::fill(r, r + cells, Real(0));
        for_each_interior_face([&](int, std::size_t fi, int cl, int ch) {
            const Real a = cross[fi];
            const Real c = a > 0 ? std::min(ratio_up[cl], ratio_down[ch]) : std::min(ratio_down[cl], ratio_up[ch]);
            r[cl] += c * a;
            r[ch] -= c * a;
        });
        for (std::size_t c = 0; c < cells; ++c) s.t[c] = static_cast<Real>(low[c] + h * r[c] / mass(c));
    }

    template <class Fn> void for_each_interior_face(Fn&& fn) const {
        for (int d = 0; d < 3; ++d) {
            const int e = (d + 1) % 3, f = (d + 2) % 3;
            for (int pd = 1; pd < n; ++pd)
                for (int pe = 0; pe < n; ++pe)
                    for (int pf = 0; pf < n; ++pf) {
                        int p[3];
                        p[d] = pd - 1;
                        p[e] = pe;
                        p[f] = pf;
                        const int cl = cell_index(n, p[0], p[1], p[2]);
                        fn(d, d * block + kernel_double::ibd_face(n, pd, pe, pf), cl,
                           cl + kernel_double::ibd_stride(n, d));
                    }
        }
    }
};

}  // namespace

template <class Real> AdvanceResult advance_euler_fct(Stepper<Real>& s, double dt) {
    FctStep<Real> fct(s);
    AdvanceResult res;
    const double limit = std::min({fct.low_order_limit(), s.dt_stable, s.dt_source});
    const double need = std::max(1.0, std::ceil(dt / limit * (1.0 - 1e-12)));
    std::ostringstream what;
    what << "euler-fct sub-steps of at most " << limit << " s";
    if (!schemes::check_sweeps(s, dt, need, what.str(), res)) return res;
    const long steps = static_cast<long>(need);
    const double h = dt / steps;
    for (long k = 0; k < steps; ++k) {
        s.ledger->generated_J += h * s.generated_rate(s.t);  // the field step() starts from
        s.ledger->boundary_J += fct.step(h);
        s.ledger->source_J += h * s.source_rate();
    }
    res.substeps = steps;
    res.sweeps = steps;
    res.dt_sub = h;
    return res;  // the guard scans the result
}

template AdvanceResult advance_euler_fct<double>(Stepper<double>&, double);
template AdvanceResult advance_euler_fct<float>(Stepper<float>&, double);

}  // namespace ibd
