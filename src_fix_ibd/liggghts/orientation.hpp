// Orientation of a sphere-host particle's thermal body (docs/liggghts.md, keyword orientation):
// a random initial rotation per atom and its integration from the atom's angular velocity.
// Without LIGGGHTS; the superquadric host reads its atoms' quaternions instead (sq_atoms.hpp).
#pragma once
#include <cmath>
#include <cstdint>

#include "ibd/geometry.hpp"

namespace ibd::lig {

// splitmix64: a per-atom random stream from (seed, atom id), the same on any rank count.
inline double uniform(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

// Uniform random rotation (Shoemake, Graphics Gems III, 1992).
inline Quaternion random_quaternion(long seed, long tag) {
    std::uint64_t s = static_cast<std::uint64_t>(seed) * 0x100000001B3ull + static_cast<std::uint64_t>(tag);
    const double u1 = uniform(s), u2 = 2 * M_PI * uniform(s), u3 = 2 * M_PI * uniform(s);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    return {b * std::cos(u3), a * std::sin(u2), a * std::cos(u2), b * std::sin(u3)};
}

// q <- exp(omega dt / 2) q for a world-frame angular velocity w (exact for constant omega).
inline void rotate_by(Quaternion& q, const double* w, double dt) {
    const double rate = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (rate == 0) return;
    const double half = 0.5 * rate * dt, s = std::sin(half) / rate;
    const double dw = std::cos(half), dx = s * w[0], dy = s * w[1], dz = s * w[2];
    const Quaternion p = q;
    q = {dw * p[0] - dx * p[1] - dy * p[2] - dz * p[3], dw * p[1] + dx * p[0] + dy * p[3] - dz * p[2],
         dw * p[2] - dx * p[3] + dy * p[0] + dz * p[1], dw * p[3] + dx * p[2] - dy * p[1] + dz * p[0]};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= n;
}

}  // namespace ibd::lig
