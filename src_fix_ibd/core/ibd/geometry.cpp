#include "ibd/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ibd {

namespace {
// |v|^p with p > 0, defined for v = 0 and any real p (odd and non-integer m).
double abs_pow(double v, double p) { return std::pow(std::fabs(v), p); }
double sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }
}  // namespace

std::string Shape::validate() const {
    std::ostringstream msg;
    if (!(a > 0) || !std::isfinite(a)) msg << "semi-axis a = " << a << " must be > 0";
    else if (!(b > 0) || !std::isfinite(b)) msg << "semi-axis b = " << b << " must be > 0";
    else if (!(c > 0) || !std::isfinite(c)) msg << "semi-axis c = " << c << " must be > 0";
    else if (!(m >= 2) || !std::isfinite(m)) msg << "sharpness m = " << m << " must be >= 2";
    return msg.str();
}

double Shape::largest_semi_axis() const { return std::max({a, b, c}); }

double Shape::volume() const {
    double g1 = std::tgamma(1.0 + 1.0 / m);
    return 8.0 * a * b * c * g1 * g1 * g1 / std::tgamma(1.0 + 3.0 / m);
}

double Shape::implicit(const Vec3& x) const {
    return abs_pow(x[0] / a, m) + abs_pow(x[1] / b, m) + abs_pow(x[2] / c, m);
}

Vec3 map_to_body(const Shape& s, const Vec3& xi) {
    const double semi[3] = {s.a, s.b, s.c};
    const double u[3] = {abs_pow(xi[0], s.m), abs_pow(xi[1], s.m), abs_pow(xi[2], s.m)};
    Vec3 x{};
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        double f = 1.0 - 0.5 * (u[j] + u[k]) + u[j] * u[k] / 3.0;  // f >= 1/3 on the cube
        x[i] = semi[i] * xi[i] * std::pow(f, 1.0 / s.m);
    }
    return x;
}

Mat3 jacobian(const Shape& s, const Vec3& xi) {
    const double semi[3] = {s.a, s.b, s.c};
    const double m = s.m;
    double u[3], du[3];  // u = |xi|^m, du = d u / d xi = m |xi|^(m-1) sign(xi)
    for (int i = 0; i < 3; ++i) {
        u[i] = abs_pow(xi[i], m);
        du[i] = m * abs_pow(xi[i], m - 1.0) * sign(xi[i]);
    }
    Mat3 F{};
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3, k = (i + 2) % 3;
        double f = 1.0 - 0.5 * (u[j] + u[k]) + u[j] * u[k] / 3.0;
        double root = std::pow(f, 1.0 / m);
        double dlog = root / (m * f);  // d(f^(1/m))/df
        F[i][i] = semi[i] * root;
        F[i][j] = semi[i] * xi[i] * dlog * (-0.5 + u[k] / 3.0) * du[j];
        F[i][k] = semi[i] * xi[i] * dlog * (-0.5 + u[j] / 3.0) * du[k];
    }
    return F;
}

Vec3 map_from_body(const Shape& s, const Vec3& x, double* residual) {
    // Guess: the point's direction scaled so that the guess lies on the ray from the centre at
    // the same superquadric "radius" (exact on the axes).
    const double level = std::pow(std::max(s.implicit(x), 1e-300), 1.0 / s.m);
    const double semi[3] = {s.a, s.b, s.c};
    Vec3 xi{};
    double big = 0;
    for (int i = 0; i < 3; ++i) big = std::max(big, std::fabs(x[i] / semi[i]));
    for (int i = 0; i < 3; ++i) xi[i] = big > 0 ? x[i] / semi[i] / big * std::min(level, 1.0) : 0.0;
    double err = 0;
    for (int it = 0; it < 60; ++it) {
        const Vec3 y = map_to_body(s, xi);
        const Vec3 r{x[0] - y[0], x[1] - y[1], x[2] - y[2]};
        err = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        if (err < 1e-14 * s.largest_semi_axis()) break;
        Mat3 f = jacobian(s, xi);
        if (std::fabs(det(f)) < 1e-14 * s.a * s.b * s.c) {  // at a singular corner: nudge inward
            for (double& v : xi) v *= 0.999;
            continue;
        }
        const Mat3 inv = inverse(f);
        for (int i = 0; i < 3; ++i) {
            double step = inv[i][0] * r[0] + inv[i][1] * r[1] + inv[i][2] * r[2];
            xi[i] = std::clamp(xi[i] + step, -1.0, 1.0);
        }
    }
    if (residual) *residual = err;
    return xi;
}

double det(const Mat3& f) {
    return f[0][0] * (f[1][1] * f[2][2] - f[1][2] * f[2][1]) -
           f[0][1] * (f[1][0] * f[2][2] - f[1][2] * f[2][0]) +
           f[0][2] * (f[1][0] * f[2][1] - f[1][1] * f[2][0]);
}

namespace {
// Cofactor matrix: cof_ij = (-1)^(i+j) minor_ij, so that F^-1 = cof^T / det.
Mat3 cofactor(const Mat3& f) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            c[i][j] = f[i1][j1] * f[i2][j2] - f[i1][j2] * f[i2][j1];
        }
    return c;
}
}  // namespace

Mat3 inverse(const Mat3& f) {
    Mat3 c = cofactor(f);
    double d = det(f);
    Mat3 inv{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) inv[i][j] = c[j][i] / d;
    return inv;
}

Mat3 transformed_conductivity(const Mat3& f, const Mat3& k) {
    // Khat = (1/J) beta^T K beta with beta = cof(F) = J F^-T, i.e. J F^-1 K F^-T.
    Mat3 beta = cofactor(f);
    double jdet = det(f);
    Mat3 kb{};  // K beta
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int q = 0; q < 3; ++q) s += k[i][q] * beta[q][j];
            kb[i][j] = s;
        }
    Mat3 out{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int p = 0; p < 3; ++p) s += beta[p][i] * kb[p][j];
            out[i][j] = s / jdet;
        }
    return out;
}

Mat3 rotation_matrix(const Quaternion& q) {
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    Mat3 r{};
    r[0] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)};
    r[1] = {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)};
    r[2] = {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)};
    return r;
}

Vec3 rotate(const Quaternion& q, const Vec3& v) {
    const Mat3 r = rotation_matrix(q);
    return {r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
            r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
            r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2]};
}

Vec3 rotate_inverse(const Quaternion& q, const Vec3& v) {
    const Mat3 r = rotation_matrix(q);
    return {r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
            r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
            r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2]};
}

Mat3 identity3() {
    Mat3 m{};
    for (int i = 0; i < 3; ++i) m[i][i] = 1.0;
    return m;
}

}  // namespace ibd
