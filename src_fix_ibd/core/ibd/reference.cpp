#include "ibd/reference.hpp"

#include <cmath>

namespace ibd::reference {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double sphere_dirichlet(double r, double t, double alpha, double r_sphere, int terms) {
    // T/T0 = (2R/(pi r)) sum (-1)^(n+1) (1/n) sin(n pi r/R) exp(-n^2 pi^2 alpha t/R^2);
    // at r -> 0 the limit is 2 sum (-1)^(n+1) exp(...).
    const double fo = alpha * t / (r_sphere * r_sphere);
    const double rho = r / r_sphere;
    double sum = 0;
    for (int n = 1; n <= terms; ++n) {
        const double decay = std::exp(-n * n * kPi * kPi * fo);
        const double sign = (n % 2 == 1) ? 1.0 : -1.0;
        const double shape = rho < 1e-12 ? 1.0 : std::sin(n * kPi * rho) / (n * kPi * rho);
        sum += sign * 2.0 * decay * shape;
        if (decay < 1e-18) break;
    }
    return sum;
}

double robin_root(int n, double biot) {
    // f(z) = 1 - z cot z - Bi, root in ((n-1) pi, n pi); bisection on the sign change.
    double lo = (n - 1) * kPi + 1e-12, hi = n * kPi - 1e-12;
    auto f = [biot](double z) { return 1.0 - z / std::tan(z) - biot; };
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        if ((f(lo) < 0) == (f(mid) < 0)) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

double sphere_robin(double r, double t, double alpha, double r_sphere, double biot, int terms) {
    // sum C_n exp(-z_n^2 Fo) sin(z_n r/R)/(z_n r/R), C_n = 4(sin z - z cos z)/(2z - sin 2z).
    const double fo = alpha * t / (r_sphere * r_sphere);
    const double rho = r / r_sphere;
    double sum = 0;
    for (int n = 1; n <= terms; ++n) {
        const double z = robin_root(n, biot);
        const double cn = 4.0 * (std::sin(z) - z * std::cos(z)) / (2.0 * z - std::sin(2.0 * z));
        const double decay = std::exp(-z * z * fo);
        const double shape = rho < 1e-12 ? 1.0 : std::sin(z * rho) / (z * rho);
        sum += cn * decay * shape;
        if (decay < 1e-18) break;
    }
    return sum;
}

double slab_dirichlet(double x, double t, double alpha, double length, int terms) {
    // 1 - (4/pi) sum_{n odd} (1/n) sin(n pi x/L) exp(-(n pi/L)^2 alpha t)
    double sum = 0;
    for (int n = 1; n <= 2 * terms; n += 2) {
        const double decay = std::exp(-std::pow(n * kPi / length, 2) * alpha * t);
        sum += std::sin(n * kPi * x / length) * decay / n;
        if (decay < 1e-18) break;
    }
    return 1.0 - 4.0 / kPi * sum;
}

}  // namespace ibd::reference
