#include "ibd/contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "ibd/kernel.hpp"
#include "ibd/table.hpp"

namespace ibd {

namespace {
constexpr double kPi = 3.14159265358979323846;

using Vec2 = std::array<double, 2>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 unit(const Vec3& a) {
    const double l = std::sqrt(dot(a, a));
    return {a[0] / l, a[1] / l, a[2] / l};
}

// The four corners of every boundary face of one metric (unit shape), in cyclic order (e, f) =
// (0,0), (1,0), (1,1), (0,1), and each face's largest centre-to-corner distance. Built once per
// metric (6 (n+1)^2 map_to_body calls) and kept while the metric lives.
struct FaceCorners {
    std::vector<std::array<Vec3, 4>> corners;
    std::vector<double> reach;
};

FaceCorners build_face_corners(const Metric& m) {
    const int n = m.n();
    const double h = m.h();
    FaceCorners fc;
    fc.corners.resize(6 * static_cast<std::size_t>(n) * n);
    fc.reach.resize(fc.corners.size());
    for (int d = 0; d < 3; ++d)
        for (int side = 0; side < 2; ++side) {
            std::vector<Vec3> node(static_cast<std::size_t>(n + 1) * (n + 1));
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j) {
                    Vec3 xi{};
                    xi[d] = side ? 1.0 : -1.0;
                    xi[(d + 1) % 3] = -1.0 + i * h;
                    xi[(d + 2) % 3] = -1.0 + j * h;
                    node[i * (n + 1) + j] = map_to_body(m.unit_shape(), xi);
                }
            for (int pe = 0; pe < n; ++pe)
                for (int pf = 0; pf < n; ++pf) {
                    const int bf = bface_index(n, d, side, pe, pf);
                    auto at = [&](int i, int j) { return node[(pe + i) * (n + 1) + pf + j]; };
                    fc.corners[bf] = {at(0, 0), at(1, 0), at(1, 1), at(0, 1)};
                    double r2 = 0;
                    for (const Vec3& c : fc.corners[bf]) {
                        const Vec3 v = sub(c, m.boundary_face_centres()[bf]);
                        r2 = std::max(r2, dot(v, v));
                    }
                    fc.reach[bf] = std::sqrt(r2);
                }
        }
    return fc;
}

// Kept by the metric (DerivedTables): freed with it, never handed to another.
const FaceCorners& face_corners(const std::shared_ptr<const Metric>& metric) {
    const Metric& m = *metric;
    return *m.derived().get<const FaceCorners>(
        [&m] { return std::make_shared<const FaceCorners>(build_face_corners(m)); });
}

// Gauss-Legendre nodes and weights on [-1, 1], 16 points.
constexpr int kGauss = 16;
const std::array<std::pair<double, double>, kGauss>& gauss16() {
    static const std::array<std::pair<double, double>, kGauss> g = [] {
        std::array<std::pair<double, double>, kGauss> out{};
        for (int i = 0; i < kGauss; ++i) {  // Newton on P_16 from the Chebyshev guess
            double x = std::cos(kPi * (i + 0.75) / (kGauss + 0.5)), dp = 1;
            for (int it = 0; it < 100; ++it) {
                double p0 = 1, p1 = x;
                for (int k = 2; k <= kGauss; ++k) {
                    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = kGauss * (x * p1 - p0) / (x * x - 1);
                const double step = p1 / dp;
                x -= step;
                if (std::fabs(step) < 1e-16) break;
            }
            out[i] = {x, 2.0 / ((1 - x * x) * dp * dp)};
        }
        return out;
    }();
    return g;
}

// Zeroth and first moments of a radial weight w(r) over a region of the tangent plane.
struct Moments {
    double m0 = 0, mx = 0, my = 0;  // int w dA, int w x dA, int w y dA
    Moments& operator+=(const Moments& o) {
        m0 += o.m0, mx += o.mx, my += o.my;
        return *this;
    }
};

// Radial primitives G0(s) = int_0^s w r dr and G1(s) = int_0^s w r^2 dr of the patch weights:
// area, w = 1; isothermal disc, w = 1 / (2 pi b sqrt(b^2 - r^2)).
std::array<double, 2> radial_primitives(double s, double b, bool isothermal) {
    if (!isothermal) return {0.5 * s * s, s * s * s / 3};
    const double root = std::sqrt(std::max(0.0, b * b - s * s));
    return {(1.0 - root / b) / (2 * kPi),
            (0.5 * b * b * std::asin(std::min(s / b, 1.0)) - 0.5 * s * root) / (2 * kPi * b)};
}

// Moments over the triangle (origin, p1, p2) cut by the disc |x| < b, signed by the triangle's
// orientation: int dtheta (1, cos, sin) G(min(rho(theta), b)), rho the distance along the ray
// to the edge p1 p2; split where the edge crosses the circle, Gauss-Legendre on each piece.
Moments edge_sector(const Vec2& p1, const Vec2& p2, double b, bool isothermal) {
    Moments out;
    const double t1 = std::atan2(p1[1], p1[0]);
    double sweep = std::atan2(p2[1], p2[0]) - t1;
    if (sweep > kPi) sweep -= 2 * kPi;
    if (sweep < -kPi) sweep += 2 * kPi;
    const Vec2 e{p2[0] - p1[0], p2[1] - p1[1]};
    const double len = std::hypot(e[0], e[1]);
    const double d = len > 0 ? std::fabs(p1[0] * e[1] - p1[1] * e[0]) / len : 0.0;  // origin to the line
    if (sweep == 0 || d == 0) return out;
    // Foot of the perpendicular: rho(theta) = d / cos(theta - phi).
    const double along = -(p1[0] * e[0] + p1[1] * e[1]) / (len * len);
    const double phi = std::atan2(p1[1] + along * e[1], p1[0] + along * e[0]);
    auto rel = [&](double theta) {  // theta - phi in (-pi, pi]
        double x = theta - phi;
        while (x > kPi) x -= 2 * kPi;
        while (x <= -kPi) x += 2 * kPi;
        return x;
    };
    const double lo = std::min(t1, t1 + sweep), hi = std::max(t1, t1 + sweep);
    std::vector<double> cuts{lo, hi};
    if (d < b) {  // |theta - phi| = acos(d / b): the edge crosses the circle
        const double c = std::acos(d / b);
        for (double x : {c, -c}) {
            double cand = lo + (x - rel(lo));
            while (cand < lo) cand += 2 * kPi;
            if (cand < hi) cuts.push_back(cand);
        }
    }
    std::sort(cuts.begin(), cuts.end());
    const std::array<double, 2> full = radial_primitives(b, b, isothermal);
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        const double a0 = cuts[i], a1 = cuts[i + 1];
        if (a1 <= a0) continue;
        if (d >= b * std::cos(rel(0.5 * (a0 + a1)))) {  // the ray leaves the disc before the edge
            out += {full[0] * (a1 - a0), full[1] * (std::sin(a1) - std::sin(a0)),
                    full[1] * (std::cos(a0) - std::cos(a1))};
            continue;
        }
        Moments piece;
        for (const auto& [x, w] : gauss16()) {
            const double theta = 0.5 * (a0 + a1) + 0.5 * (a1 - a0) * x;
            const std::array<double, 2> g = radial_primitives(std::min(d / std::cos(rel(theta)), b), b, isothermal);
            piece += {w * g[0], w * g[1] * std::cos(theta), w * g[1] * std::sin(theta)};
        }
        out += {0.5 * (a1 - a0) * piece.m0, 0.5 * (a1 - a0) * piece.mx, 0.5 * (a1 - a0) * piece.my};
    }
    if (sweep < 0) out = {-out.m0, -out.mx, -out.my};
    return out;
}

// Moments of the weight over a polygon (counter-clockwise) cut by the disc |x| < b.
Moments polygon_disc(const std::array<Vec2, 4>& poly, double b, bool isothermal) {
    Moments s;
    for (int i = 0; i < 4; ++i) s += edge_sector(poly[i], poly[(i + 1) % 4], b, isothermal);
    if (!(s.m0 > 0)) return {};
    return s;
}

double polygon_area(const std::array<Vec2, 4>& poly) {
    double s = 0;
    for (int i = 0; i < 4; ++i) s += poly[i][0] * poly[(i + 1) % 4][1] - poly[(i + 1) % 4][0] * poly[i][1];
    return 0.5 * s;
}

// The surface point above a body point (unit shape) and the outward normal there.
struct SurfaceFrame {
    Vec3 point, normal, u, v;
};

SurfaceFrame surface_frame(const Metric& m, const SurfaceLocation& hit) {
    Vec3 xi = hit.xi;
    xi[hit.d] = hit.side ? 1.0 : -1.0;
    SurfaceFrame f;
    f.point = map_to_body(m.unit_shape(), xi);
    const Mat3 jac = jacobian(m.unit_shape(), xi);
    auto column = [&](int c) { return Vec3{jac[0][c], jac[1][c], jac[2][c]}; };
    Vec3 nrm = cross(column((hit.d + 1) % 3), column((hit.d + 2) % 3));
    if (!(dot(nrm, nrm) > 1e-24)) nrm = f.point;  // degenerate (a cube corner): radial
    if (dot(nrm, f.point) < 0) nrm = {-nrm[0], -nrm[1], -nrm[2]};  // outward (convex body)
    f.normal = unit(nrm);
    const Vec3 any = std::fabs(f.normal[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    f.u = unit(cross(f.normal, any));
    f.v = cross(f.normal, f.u);
    return f;
}

// One boundary face's share of a patch.
struct PatchFace {
    int face = 0;
    double flux = 0;   // overlap area with the disc (unit shape)
    double probe = 0;  // temperature weight (isothermal density or area over the overlap)
    Vec2 shift{};      // the probe's centroid in the face, in face widths along e and f
};

// The face's overlap with the disc of radius b in the tangent plane at `frame`, or flux 0.
PatchFace face_overlap(const Metric& m, const FaceCorners& fc, const SurfaceFrame& frame, int f, double b,
                       bool isothermal) {
    const int n = m.n(), side = (f / (n * n)) % 2;
    PatchFace pf{f};
    std::array<Vec2, 4> quad;
    for (int c = 0; c < 4; ++c) {
        const Vec3 r = sub(fc.corners[f][c], frame.point);
        quad[c] = {dot(r, frame.u), dot(r, frame.v)};
    }
    // One face width along e (corner 0 -> 1) and along f (0 -> 3), and the corners' mean.
    auto half_sum = [&](int a, int b0, int c, int d) {
        return Vec2{0.5 * (quad[a][0] - quad[b0][0] + quad[c][0] - quad[d][0]),
                    0.5 * (quad[a][1] - quad[b0][1] + quad[c][1] - quad[d][1])};
    };
    const Vec2 ee = half_sum(1, 0, 2, 3), ef = half_sum(3, 0, 2, 1);
    const Vec2 mid{0.25 * (quad[0][0] + quad[1][0] + quad[2][0] + quad[3][0]),
                   0.25 * (quad[0][1] + quad[1][1] + quad[2][1] + quad[3][1])};
    if (!side) std::reverse(quad.begin(), quad.end());  // counter-clockwise seen from outside
    const double projected = polygon_area(quad);
    if (!(projected > 0)) return pf;  // seen edge-on or from behind
    const Moments area = polygon_disc(quad, b, false);
    pf.flux = area.m0 / projected * m.barea<double>()[f];
    if (!(pf.flux > 0)) return pf;
    const Moments w = isothermal ? polygon_disc(quad, b, true) : area;
    pf.probe = isothermal ? w.m0 : pf.flux;
    // Centroid of the probe weight relative to the face's middle, solved in (ee, ef).
    const double det = ee[0] * ef[1] - ee[1] * ef[0];
    if (w.m0 > 0 && std::fabs(det) > 0) {
        const Vec2 c{w.mx / w.m0 - mid[0], w.my / w.m0 - mid[1]};
        pf.shift = {(c[0] * ef[1] - c[1] * ef[0]) / det, (ee[0] * c[1] - ee[1] * c[0]) / det};
    }
    return pf;
}

// Probe of face f with weight t. `surface` (PatchRule::isothermal_probe): the surface value
// T1 + (T1 - T2)/8 of the quadratic through the face flux and the two layer centres (uniform
// layers; the flux part is the model's probe_lag), read at the probe's centroid in the face
// through the tangential differences of the first layer (centred where both neighbours lie on
// the same cube face, one-sided else). Otherwise the cell behind the face.
void add_probe(int n, const PatchFace& pf, std::size_t cell, double t, bool surface, ContactPatch& p) {
    auto put = [&](std::size_t c, double w) {
        p.probe_cells.push_back(c);
        p.probe.push_back(w);
    };
    if (!surface) return put(cell, t);
    const int d = pf.face / (2 * n * n), side = (pf.face / (n * n)) % 2;
    const int idx[2] = {(pf.face / n) % n, pf.face % n};
    put(cell, 1.125 * t);
    put(cell + (side ? -1 : 1) * kernel_double::ibd_stride(n, d), -0.125 * t);
    for (int k = 0; k < 2; ++k) {
        const double s = pf.shift[k];
        if (s == 0) continue;
        const long step = kernel_double::ibd_stride(n, (d + 1 + k) % 3);
        const bool lo = idx[k] > 0, hi = idx[k] < n - 1;
        if (lo && hi) {
            put(cell + step, 0.5 * s * t);
            put(cell - step, -0.5 * s * t);
        } else if (hi) {
            put(cell + step, s * t);
            put(cell, -s * t);
        } else if (lo) {
            put(cell, s * t);
            put(cell - step, -s * t);
        }
    }
}

}  // namespace

ContactPatch make_contact_patch(const ParticleSolver& body, const Vec3& body_point, double radius,
                                const PatchRule& rule) {
    const Metric& m = body.metric();
    const int n = m.n();
    const double scale = body.scale();
    const SurfaceLocation hit = locate_surface(m, scale, body_point);
    const std::vector<double>& barea = m.barea<double>();
    const std::vector<Vec3>& centre = m.boundary_face_centres();
    const FaceCorners& fc = face_corners(body.metric_ptr());
    const SurfaceFrame frame = surface_frame(m, hit);
    const int own = bface_index(n, hit.d, hit.side, hit.pe, hit.pf);
    // Unit-shape lengths from here on; the disc radius b (PatchRule::spread).
    const double b = std::max(radius / scale, rule.spread * std::sqrt(barea[own]));
    std::vector<PatchFace> faces;
    // Faces in index order (d, side, pe, pf): the source order, hence the result, is fixed.
    for (int f = 0; f < static_cast<int>(centre.size()); ++f) {
        const Vec3 off = sub(centre[f], frame.point);
        if (dot(off, off) > std::pow(b + fc.reach[f], 2)) continue;
        const PatchFace pf = face_overlap(m, fc, frame, f, b, rule.isothermal_probe);
        if (pf.flux > 0) faces.push_back(pf);
    }
    if (faces.empty()) faces.push_back({own, barea[own], barea[own], {0, 0}});  // round-off: the face under the point
    double flux_sum = 0, probe_sum = 0;
    for (const PatchFace& pf : faces) flux_sum += pf.flux, probe_sum += pf.probe;
    const std::vector<double>& kface = m.kface<double>();
    const std::size_t block = static_cast<std::size_t>(n + 1) * n * n;
    ContactPatch p;
    double lag = 0, lag_depth = 0;
    for (const PatchFace& pf : faces) {
        const std::size_t cell = m.boundary_face_cells()[pf.face];
        const int d = pf.face / (2 * n * n), side = (pf.face / (n * n)) % 2;
        p.cells.push_back(cell);
        p.weights.push_back(pf.flux / flux_sum);
        const double t = pf.probe / probe_sum;
        add_probe(n, pf, cell, t, rule.isothermal_probe, p);
        // Twice the Dirichlet half-cell distance of the face: area / (h Khat_dd).
        const double kdd = kface[(d * 3) * block + kernel_double::ibd_face(n, side * n, (pf.face / n) % n, pf.face % n)];
        const double c = p.weights.back() * t / barea[pf.face];
        lag += c;
        lag_depth += c * barea[pf.face] / (m.h() * kdd);
    }
    p.area = flux_sum * scale * scale;
    p.equivalent_radius = b * scale;
    p.inverse_area = lag / (scale * scale);
    p.cell_depth = lag_depth / lag * scale;
    return p;
}

const ContactPatch& ContactPatchCache::patch(const ParticleSolver& body, const Vec3& body_point, double radius,
                                             const PatchRule& rule, double tolerance) {
    if (body.lumps()) {
        rebuilt_ = !(valid_ && patch_.whole_body);
        patch_ = make_lumped_contact_patch(radius);
        capacity_ = body.heat_capacity();
        valid_ = true;
        return patch_;
    }
    const double reach = tolerance * body.scale() * body.metric().h();
    const Vec3 moved = sub(body_point, point_);
    rebuilt_ = !(valid_ && !patch_.whole_body && tolerance > 0 && metric_ == &body.metric() &&
                 scale_ == body.scale() && dot(moved, moved) <= reach * reach &&
                 std::fabs(radius - radius_) <= reach);
    if (rebuilt_) {
        patch_ = make_contact_patch(body, body_point, radius, rule);
        capacity_ = patch_heat_capacity(body, patch_);
        point_ = body_point;
        radius_ = radius;
        metric_ = &body.metric();
        scale_ = body.scale();
        valid_ = true;
    }
    return patch_;
}

ContactPatch make_lumped_contact_patch(double radius) {
    ContactPatch p;
    p.cells = {0};
    p.weights = {1.0};
    p.area = kPi * radius * radius;
    p.equivalent_radius = radius;
    p.whole_body = true;
    return p;
}

double patch_temperature(const ParticleSolver& body, const ContactPatch& p) {
    if (p.whole_body) return body.energy() / body.heat_capacity();
    double t = 0;
    for (std::size_t i = 0; i < p.probe_cells.size(); ++i) t += p.probe[i] * body.value(p.probe_cells[i]);
    return t;
}

double probe_gain(const ContactPatch& p) {
    double gain = 0;
    for (const double w : p.probe) gain += std::fabs(w);
    return std::max(gain, 1.0);
}

double patch_heat_capacity(const ParticleSolver& body, const ContactPatch& p) {
    if (p.whole_body) return body.heat_capacity();
    const Material& mat = body.material();
    const double l3 = std::pow(body.scale(), 3);
    double v = 0;
    for (std::size_t c : p.cells) v += body.metric().volume()[c] * l3;
    return mat.rho * mat.cp * v;
}

void add_patch_sources(const ContactPatch& p, double watts, std::vector<PointSource>& sources) {
    for (std::size_t i = 0; i < p.cells.size(); ++i) sources.push_back({p.cells[i], watts * p.weights[i]});
}

void ContactHistory::update(double start, double area) {
    double shrink = this->area() - area;
    while (shrink > 0 && used_ > 0) {  // youngest first
        const double take = std::min(shrink, da_[used_ - 1]);
        da_[used_ - 1] -= take;
        shrink -= take;
        if (da_[used_ - 1] <= 0) --used_;
    }
    if (shrink >= 0) return;
    if (used_ == kSlots) {
        // Merge the neighbours closest in log-age (older annuli are merged first), keeping their
        // area and their flux weight dA / sqrt(age) at this time.
        int best = 0;
        double closest = std::numeric_limits<double>::infinity();
        for (int i = 0; i + 1 < used_; ++i) {
            const double ratio = (start - t0_[i]) / std::max(start - t0_[i + 1], 1e-300);
            if (ratio < closest) {
                closest = ratio;
                best = i;
            }
        }
        const double a = da_[best] + da_[best + 1];
        const double w = da_[best] / std::sqrt(std::max(start - t0_[best], 1e-300)) +
                         da_[best + 1] / std::sqrt(std::max(start - t0_[best + 1], 1e-300));
        t0_[best] = start - (a / w) * (a / w);
        da_[best] = a;
        for (int i = best + 1; i + 1 < used_; ++i) {
            da_[i] = da_[i + 1];
            t0_[i] = t0_[i + 1];
        }
        --used_;
    }
    da_[used_] = -shrink;
    t0_[used_] = start;
    ++used_;
}

double ContactHistory::area() const {
    double a = 0;
    for (int i = 0; i < used_; ++i) a += da_[i];
    return a;
}

double ContactHistory::effective_age(double now) const {
    double a = 0, weighted = 0;
    for (int i = 0; i < used_; ++i) {
        a += da_[i];
        weighted += da_[i] / std::sqrt(std::max(now - t0_[i], 1e-300));
    }
    return weighted > 0 ? std::pow(a / weighted, 2) : 0.0;
}

void ContactHistory::pack(double* out) const {
    out[0] = used_;
    for (int i = 0; i < kSlots; ++i) {
        out[1 + i] = da_[i];
        out[1 + kSlots + i] = t0_[i];
    }
}

void ContactHistory::unpack(const double* in) {
    used_ = static_cast<int>(in[0]);
    for (int i = 0; i < kSlots; ++i) {
        da_[i] = in[1 + i];
        t0_[i] = in[1 + kSlots + i];
    }
}

namespace contact {

double slab_shape(double xi, double tau) {
    if (tau <= 0) return 1.0;  // profile not yet formed: the slab sits at T_s
    if (tau < 2e-3) {
        // Semi-infinite limit (images beyond the slab are below exp(-1/(4 tau)) < 1e-54):
        // (T_c - T)/(T_c - T_s) = erf(x / (2 sqrt(alpha t))).
        return std::erf(xi / (2.0 * std::sqrt(tau)));
    }
    double sum = 0;
    for (int n = 1; n < 100000; ++n) {
        const double decay = std::exp(-std::pow(n * kPi, 2) * tau);
        sum += std::sin(n * kPi * xi) * decay / n;
        if (decay < 1e-17) break;
    }
    return xi + 2.0 / kPi * sum;
}

double slab_conductance(double k, double alpha, double age, double slab_width) {
    const double dx = std::min(0.5 * std::sqrt(alpha * std::max(age, 0.0)), slab_width);
    if (dx <= 0) return std::numeric_limits<double>::infinity();
    return k * slab_shape(dx / slab_width, alpha * age / (slab_width * slab_width)) / dx;
}

double disc_conductance_factor(double tau) {
    // f = Q / (4 k a dT). The one-dimensional term sqrt(pi)/(4 sqrt(tau)) plus an edge term that
    // rises from pi/4 (short times, Norminton & Blackwell's second term) to 1 (steady
    // constriction); kDiscTauC fixes its late-time tail so that f -> 1 + 2/(pi^1.5 sqrt(tau))
    // (the disc's capacitance 2a/pi), kDiscBlend is fitted to post/contact_reference.py --far.
    constexpr double kRootPi = 1.7724538509055160273;
    constexpr double kDiscTauC = 0.152990;  // ((sqrt(pi)/4 - 2/pi^1.5) / (1 - pi/4))^2
    constexpr double kDiscBlend = 0.86;
    const double x = std::max(tau, 1e-300);
    const double edge = 1.0 - (1.0 - kPi / 4) / std::pow(1.0 + std::pow(x / kDiscTauC, kDiscBlend), 0.5 / kDiscBlend);
    return kRootPi / (4.0 * std::sqrt(x)) + edge;
}

double disc_resistance(double k, double alpha, double a, double t) {
    return 1.0 / (4.0 * k * a * disc_conductance_factor(alpha * std::max(t, 0.0) / (a * a)));
}

namespace {
// K(tau) = int_0^inf J1(x) sin(x) erf(x sqrt(tau)) / x^2 dx by Gauss-Legendre panels (breaks
// where erf turns, x ~ 1/sqrt(tau), then every pi/2 up to kProbeCut) plus the mean of the tail,
// J1(x) sin(x) ~ 1/sqrt(2 pi x) on average, whose integral beyond X is 1/(3 sqrt(pi) X^1.5).
constexpr double kProbeCut = 2000.0;
double probe_integral_quadrature(double tau) {
    const double s = 1.0 / std::sqrt(tau);
    std::vector<double> cuts{0.0};
    for (double c : {s / 16, s / 8, s / 4, s / 2, s, 2 * s, 4 * s})
        if (c < kProbeCut) cuts.push_back(c);
    for (double c = kPi / 2; c < kProbeCut; c += kPi / 2) cuts.push_back(c);
    cuts.push_back(kProbeCut);
    std::sort(cuts.begin(), cuts.end());
    double sum = 0;
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        const double a = cuts[i], b = cuts[i + 1];
        if (b <= a) continue;
        double part = 0;
        for (const auto& [x, w] : gauss16()) {
            const double u = 0.5 * (a + b) + 0.5 * (b - a) * x;
            part += w * ::j1(u) * std::sin(u) * std::erf(u * std::sqrt(tau)) / (u * u);
        }
        sum += 0.5 * (b - a) * part;
    }
    return sum + 1.0 / (3.0 * std::sqrt(kPi) * std::pow(kProbeCut, 1.5));
}

// ln K at ln tau = -4 ln 10 ... 4 ln 10, 8 points per decade, built once.
constexpr int kProbePerDecade = 8, kProbeDecades = 8;
const std::vector<double>& probe_table() {
    static const std::vector<double> table = [] {
        std::vector<double> t(kProbePerDecade * kProbeDecades + 1);
        for (std::size_t i = 0; i < t.size(); ++i)
            t[i] = std::log(probe_integral_quadrature(std::pow(10.0, -4.0 + double(i) / kProbePerDecade)));
        return t;
    }();
    return table;
}
}  // namespace

double probe_integral(double tau) {
    const std::vector<double>& t = probe_table();
    const double pos = (std::log10(std::max(tau, 1e-300)) + 4.0) * kProbePerDecade;
    const int last = static_cast<int>(t.size()) - 1;
    if (pos <= 0) {
        // One-dimensional, 2 sqrt(tau/pi), less the rim's lateral loss: the isothermal weight of
        // the rim strip sqrt(alpha t) wide scales as tau^(1/4) (measured from the table: 0.252).
        const double one_d = 2 * std::sqrt(tau / kPi), at_end = 2 * std::sqrt(1e-4 / kPi);
        return one_d * (1 - (1 - std::exp(t[0]) / at_end) * std::pow(tau * 1e4, 0.25));
    }
    if (pos >= last)  // K -> pi/4 - c / sqrt(tau)
        return kPi / 4 - (kPi / 4 - std::exp(t[last])) * std::sqrt(1e4 / tau);
    // Catmull-Rom in ln tau on ln K (ends: linear extrapolation of the neighbours).
    const int i = std::min(static_cast<int>(pos), last - 1);
    const double u = pos - i;
    auto at = [&](int j) {
        if (j < 0) return 2 * t[0] - t[1];
        if (j > last) return 2 * t[last] - t[last - 1];
        return t[j];
    };
    const double p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
    const double v = p1 + 0.5 * u * (p2 - p0 + u * (2 * p0 - 5 * p1 + 4 * p2 - p3 + u * (3 * (p1 - p2) + p3 - p0)));
    return std::exp(v);
}

double resolved_resistance(double k, double alpha, double b, double t) {
    return probe_integral(alpha * std::max(t, 0.0) / (b * b)) / (kPi * k * b);
}

namespace {
// 1/4 - i2erfc(z), i2erfc the second repeated integral of erfc (Abramowitz & Stegun 7.2.3);
// its Taylor series below z = 0.05, where the closed form loses digits.
double quarter_minus_i2erfc(double z) {
    const double rpi = std::sqrt(kPi);
    if (z < 0.05) return z / rpi - 0.5 * z * z + z * z * z / (3 * rpi) - std::pow(z, 5) / (30 * rpi);
    return 0.25 - ((1 + 2 * z * z) * std::erfc(z) - 2 / rpi * z * std::exp(-z * z)) / 4;
}
}  // namespace

double probe_lag(double alpha, double t, double depth) {
    const double root = std::sqrt(alpha * std::max(t, 0.0));
    if (!(root > 0)) return 0.0;
    // T(x) = (2 q sqrt(alpha t)/k) ierfc(x / 2 sqrt(alpha t)); layer means by i2erfc.
    const double z = depth / (2 * root), rpi = std::sqrt(kPi);
    if (z < 0.05)  // late: series (the closed form cancels to 3/8 here)
        return depth * (0.375 - z / (12 * rpi) - 11.0 / 120.0 * z * z * z / rpi);
    const double a1 = quarter_minus_i2erfc(z), a2 = quarter_minus_i2erfc(2 * z);
    return depth * (1 / (z * rpi) - (1.25 * a1 - 0.125 * a2) / (z * z));
}
}  // namespace contact

namespace {

class NoContact final : public ContactModel {
public:
    ContactHeat evaluate(const ContactGeometry&, const ContactSide& s1, const ContactSide&) const override {
        ContactHeat h;
        h.t_contact = s1.t_near;
        h.r1 = h.r2 = std::numeric_limits<double>::infinity();
        return h;
    }
};

// Exchange with a total resistance r1 + r2, bounded so that one explicit step cannot carry the
// two patches past their common temperature (the contact is coupled explicitly per thermal step).
ContactHeat exchange(double r1, double r2, const ContactGeometry& g, const ContactSide& s1,
                     const ContactSide& s2) {
    ContactHeat h;
    double r = r1 + r2;
    if (g.dt > 0 && s1.heat_capacity > 0 && s2.heat_capacity > 0) {
        const double c_pair = s1.heat_capacity * s2.heat_capacity / (s1.heat_capacity + s2.heat_capacity);
        const double r_min = g.dt / c_pair;
        if (r < r_min) {
            h.stretch = r_min / r;
            r1 *= h.stretch;
            r2 *= h.stretch;
            r = r_min;
        }
    }
    h.r1 = r1;
    h.r2 = r2;
    h.q1 = (s2.t_near - s1.t_near) / r;
    h.t_contact = s1.t_near + h.q1 * r1;
    return h;
}

// LIGGGHTS fix heat/gran/conduction: conductance 4 k1 k2 / (k1 + k2) sqrt(A) (docs/method.md section 3.7),
// between the two patch temperatures, split per side as 1/(4 k_i sqrt(A)).
class LiggghtsContact final : public ContactModel {
public:
    ContactHeat evaluate(const ContactGeometry& g, const ContactSide& s1, const ContactSide& s2) const override {
        const double root = std::sqrt(g.area);
        return exchange(1.0 / (4.0 * s1.k * root), 1.0 / (4.0 * s2.k * root), g, s1, s2);
    }
};

// Grid-converged contact heat (docs/contacts.md, "Grid-converged contact heat"). Per side, the
// resistance from the contact (radius a, isothermal) to the body is split at the patch disc
// b >= a the grid receives the heat over: the grid carries b's own spreading (uniform flux in,
// read with the isothermal weight and extrapolated to the surface), the model the rest,
//   R_side = R_disc(a, t) - min(R_resolved(b, t), one-dimensional rise) + lag(t),
// the lag being the flux part of the surface extrapolation that cell values cannot show.
// b = max(a, kSpreadCells h): once the contact spans that many cells the first two terms cancel
// (exactly in steady state) and only the lag (-> 0 with h) remains; far below a cell it is the
// constriction from a to b.
constexpr double kSpreadCells = 2.0;

class SlabPointSource final : public ContactModel {
public:
    ContactHeat evaluate(const ContactGeometry& g, const ContactSide& s1, const ContactSide& s2) const override {
        return exchange(side_resistance(g, s1), side_resistance(g, s2), g, s1, s2);
    }
    PatchRule patch_rule() const override { return {kSpreadCells, true}; }

private:
    static double side_resistance(const ContactGeometry& g, const ContactSide& s) {
        const double a = std::sqrt(g.area / kPi);
        const double whole = contact::disc_resistance(s.k, s.alpha, a, g.age);
        if (!(s.inverse_area > 0)) return whole;  // nothing resolved behind this side (a wall)
        const double b = std::max(s.patch_radius, a);
        // Before heat has spread sideways over the patch the grid shows no more than the
        // one-dimensional rise under its faces (the rim's lateral loss is below a cell).
        const double one_d = s.inverse_area * 2 * std::sqrt(s.alpha * std::max(g.age, 0.0) / kPi) / s.k;
        const double resolved = std::min(contact::resolved_resistance(s.k, s.alpha, b, g.age), one_d);
        const double lag = s.inverse_area * contact::probe_lag(s.alpha, g.age, s.cell_depth) / s.k;
        return std::max(whole - resolved, 0.0) + lag;
    }
};

template <class M> std::unique_ptr<ContactModel> make() { return std::make_unique<M>(); }

const std::vector<ContactModelEntry> kContactModels = {
    {"slab_pointsource", "grid-converged contact heat: isothermal disc split at the patch (docs/method.md 3.8)", &make<SlabPointSource>},
    {"liggghts", "conductance 4 k1 k2/(k1+k2) sqrt(A) of fix heat/gran/conduction", &make<LiggghtsContact>},
    {"none", "no contact heat", &make<NoContact>},
};

}  // namespace

const std::vector<ContactModelEntry>& contact_model_table() { return kContactModels; }

std::unique_ptr<ContactModel> make_contact_model(const std::string& name) {
    const ContactModelEntry* e = find_entry(kContactModels, name);
    return e ? e->create() : nullptr;
}

std::string contact_model_names() { return entry_names(kContactModels); }

}  // namespace ibd
