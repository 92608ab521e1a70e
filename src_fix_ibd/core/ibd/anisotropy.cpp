#include "ibd/anisotropy.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ibd {

std::string split_conductivity(const Mat3& k, ConductivityTensor& out) {
    std::ostringstream msg;
    double largest = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            if (!std::isfinite(k[i][j])) {
                msg << "conductivity tensor entry K" << i + 1 << j + 1 << " = " << k[i][j] << " is not finite";
                return msg.str();
            }
            largest = std::max(largest, std::fabs(k[i][j]));
        }
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (std::fabs(k[i][j] - k[j][i]) > 1e-12 * largest) {
                msg << "conductivity tensor is not symmetric: K" << i + 1 << j + 1 << " = " << k[i][j] << ", K"
                    << j + 1 << i + 1 << " = " << k[j][i];
                return msg.str();
            }
    // Sylvester's criterion: every leading principal minor > 0.
    const double m1 = k[0][0], m2 = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    const double m3 = k[0][0] * (k[1][1] * k[2][2] - k[1][2] * k[2][1]) -
                      k[0][1] * (k[1][0] * k[2][2] - k[1][2] * k[2][0]) +
                      k[0][2] * (k[1][0] * k[2][1] - k[1][1] * k[2][0]);
    const double minors[3] = {m1, m2, m3};
    for (int i = 0; i < 3; ++i)
        if (!(minors[i] > 0)) {
            msg << "conductivity tensor is not positive definite (leading minor " << i + 1 << " = " << minors[i] << ")";
            return msg.str();
        }
    out.k = (k[0][0] + k[1][1] + k[2][2]) / 3.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) out.ratio[i][j] = 0.5 * (k[i][j] + k[j][i]) / out.k;
    return "";
}

Mat3 conductivity_from_principal(const Vec3& principal, const Quaternion& q) {
    const Mat3 r = rotation_matrix(q);
    Mat3 k{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int a = 0; a < 3; ++a) k[i][j] += r[i][a] * principal[a] * r[j][a];
    return k;
}

}  // namespace ibd
