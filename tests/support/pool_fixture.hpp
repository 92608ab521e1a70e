// A small mixed pool for the pool/engine tests: one shape and grid, Dirichlet, Robin and
// Neumann patches, particles of different size, material, patch values and point sources.
#pragma once
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "ibd/metric.hpp"
#include "ibd/pool.hpp"
#include "ibd/solver.hpp"
#include "test_metrics.hpp"

namespace ibd::test {

inline ibd::Boundary mixed_boundary(int n) {
    using ibd::PatchBc;
    using ibd::PatchSelector;
    return ibd::Boundary::from_rules(n, {{PatchSelector::MinusX, PatchBc::dirichlet(400.0)},
                                         {PatchSelector::PlusX, PatchBc::robin(80.0, 280.0)},
                                         {PatchSelector::Corners, PatchBc::neumann(2.0e4)}});
}

inline std::shared_ptr<const ibd::Metric> test_metric(int n) {
    const ibd::Shape shape{1.0, 0.8, 0.6, 4.0};
    return ibd::test::metrics().get(ibd::normalise(shape).unit, n);
}

// Particle i's parameters (deterministic variety).
struct ParticleCase {
    double scale;
    ibd::Material material;
    std::vector<ibd::PatchBc> values;
    std::vector<ibd::PointSource> sources;
    double t_base;
};

inline ParticleCase particle_case(std::size_t i, int n, const ibd::Boundary& b) {
    ParticleCase c;
    c.scale = 1e-3 * (1.0 + 0.1 * (i % 5));
    c.material = {1.0 + 0.5 * (i % 3), 2500.0, 800.0 + 50.0 * (i % 4)};
    c.values = b.values;
    c.values[1] = ibd::PatchBc::dirichlet(350.0 + 10.0 * (i % 7));
    c.values[2] = ibd::PatchBc::robin(20.0 + 30.0 * (i % 4), 270.0 + i % 3);
    const std::size_t cells = static_cast<std::size_t>(n) * n * n;
    if (i % 4 != 3) {  // some particles have no source
        c.sources.push_back({(7 * i + 3) % cells, 5e-3 * (1 + i % 3)});
        c.sources.push_back({(13 * i + 100) % cells, -2e-3});
        c.sources.push_back({(7 * i + 3) % cells, 1e-3});  // same cell twice: order matters
    }
    c.t_base = 290.0 + 3.0 * (i % 11);
    return c;
}

inline double initial_field(const ParticleCase& c, const ibd::Vec3& x) {
    return c.t_base + 20.0 * std::sin(2000.0 * x[0]) * std::cos(1500.0 * x[1]) + 3000.0 * x[2];
}

// make_pool's particles on the patch map of `b` (which has at least two rules).
template <class Real>
std::unique_ptr<ibd::ParticlePool<Real>> make_pool(int n, std::size_t count, const ibd::Boundary& b) {
    auto pool = std::make_unique<ibd::ParticlePool<Real>>(test_metric(n), b.map);
    for (std::size_t i = 0; i < count; ++i) {
        const ParticleCase c = particle_case(i, n, b);
        const std::size_t k = pool->add(c.scale, c.material, c.values);
        pool->set_field(k, [&](const ibd::Vec3& x) { return initial_field(c, x); });
        pool->set_sources(k, c.sources);
    }
    return pool;
}

template <class Real>
std::unique_ptr<ibd::ParticlePool<Real>> make_pool(int n, std::size_t count) {
    return make_pool<Real>(n, count, mixed_boundary(n));
}

// ParticleSolvers with the same particles as make_pool (fields set, no sources).
inline std::vector<std::unique_ptr<ibd::ParticleSolver>> make_solvers(ibd::Precision precision, int n,
                                                                      std::size_t count) {
    const ibd::Boundary b = mixed_boundary(n);
    std::vector<std::unique_ptr<ibd::ParticleSolver>> solvers;
    for (std::size_t i = 0; i < count; ++i) {
        const ParticleCase c = particle_case(i, n, b);
        auto s = ibd::ParticleSolver::create(precision, test_metric(n), c.scale, c.material,
                                             ibd::Boundary{b.map, c.values});
        s->set_field([&](const ibd::Vec3& x) { return initial_field(c, x); });
        solvers.push_back(std::move(s));
    }
    return solvers;
}

// Largest per-cell |a - b| / |b| over two pools of the same size.
template <class Real>
double max_rel_diff(const ibd::ParticlePool<Real>& a, const ibd::ParticlePool<Real>& b) {
    double worst = 0;
    const std::size_t total = a.size() * a.cells();
    for (std::size_t v = 0; v < total; ++v) {
        const double x = a.data()[v], y = b.data()[v];
        const double d = std::fabs(x - y) / std::max(std::fabs(y), 1e-300);
        worst = std::isnan(d) ? INFINITY : std::max(worst, d);
    }
    return worst;
}

}  // namespace ibd::test
