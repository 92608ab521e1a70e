// Superquadric shape and the cube-to-superquadric mapping (MATH.md section 1).
#pragma once
#include <array>
#include <string>

namespace ibd {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;  // m[row][col]

// |x/a|^m + |y/b|^m + |z/c|^m = 1, a, b, c > 0, m >= 2 (m = 2 ellipsoid, m -> inf box).
struct Shape {
    double a = 1, b = 1, c = 1, m = 2;
    // Empty when the shape is valid, otherwise a message naming the offending value.
    std::string validate() const;
    double largest_semi_axis() const;
    Shape scaled(double factor) const { return {a * factor, b * factor, c * factor, m}; }
    // Exact volume 8abc Gamma(1+1/m)^3 / Gamma(1+3/m).
    double volume() const;
    // |x/a|^m + |y/b|^m + |z/c|^m (1 on the surface).
    double implicit(const Vec3& x) const;
};

// Maps xi in [-1,1]^3 to the body frame (MATH.md section 1, with the semi-axis factor):
// x_i = s_i xi_i [1 - (|xi_j|^m + |xi_k|^m)/2 + |xi_j|^m |xi_k|^m / 3]^(1/m).
Vec3 map_to_body(const Shape& s, const Vec3& xi);

// F_ij = dx_i/dxi_j, differentiated analytically. Singular (rank 2) at the 8 cube corners.
Mat3 jacobian(const Shape& s, const Vec3& xi);

// Inverse of map_to_body: xi in [-1,1]^3 with map_to_body(s, xi) = x, by damped Newton from a
// radial guess; points outside the body come back on the cube surface (clamped). `residual`
// (optional) receives |map_to_body(xi) - x|.
Vec3 map_from_body(const Shape& s, const Vec3& x, double* residual = nullptr);

double det(const Mat3& f);
Mat3 inverse(const Mat3& f);

// Khat = J F^-1 K F^-T (MATH.md section 2) for a symmetric conductivity tensor K.
Mat3 transformed_conductivity(const Mat3& f, const Mat3& k);

Mat3 identity3();

// Orientation of a body: unit quaternion q = (w, x, y, z) taking body-frame vectors to the world.
using Quaternion = std::array<double, 4>;
Mat3 rotation_matrix(const Quaternion& q);
Vec3 rotate(const Quaternion& q, const Vec3& body);          // R(q) v
Vec3 rotate_inverse(const Quaternion& q, const Vec3& world);  // R(q)^T v

}  // namespace ibd
