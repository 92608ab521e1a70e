// The metric cache of a test binary (the binary is the runner that owns it: docs/method.md
// section 8), and make_solver without a cache argument for the many tests that build
// solvers of a few shapes.
#pragma once
#include <memory>

#include "ibd/metric.hpp"
#include "ibd/solver.hpp"

namespace ibd::test {

inline MetricCache& metrics() {
    static MetricCache cache;
    return cache;
}

}  // namespace ibd::test

namespace ibd {

inline std::unique_ptr<ParticleSolver> make_solver(const Shape& shape, int n, const Material& material,
                                                   const Boundary& boundary,
                                                   Precision precision = Precision::Double,
                                                   const Mat3& k_ratio = identity3(),
                                                   std::shared_ptr<PoolRegistry> pools = nullptr) {
    return make_solver(test::metrics(), shape, n, material, boundary, precision, k_ratio, std::move(pools));
}

}  // namespace ibd
