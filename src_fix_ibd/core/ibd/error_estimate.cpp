#include "ibd/error_estimate.hpp"
#include "ibd/kernel.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

namespace ibd {

namespace {

// The estimate's copies are always stepped in full: a copy that skipped or lumped would
// compare nothing.
StepEconomy resolved_economy() {
    StepEconomy e;
    e.skip = false;
    e.lumped_biot = 0;
    return e;
}

void copy_setup(const ParticleSolver& from, ParticleSolver& to) {
    to.set_economy(resolved_economy());
    to.set_generation(from.generation());
    to.set_properties(from.properties());  // k(T), c_p(T) tables (properties.hpp)
}

// Cell (i, j, k) of grid n is (i n + j) n + k (kernels/ibd_kernel.h); its parent on grid n / 2.
std::size_t parent_cell(std::size_t c, int n) {
    const std::size_t nn = static_cast<std::size_t>(n);
    const std::size_t k = c % nn, j = (c / nn) % nn, i = c / (nn * nn);
    const std::size_t h = nn / 2;
    return ((i / 2) * h + j / 2) * h + k / 2;
}

// Cell (i, j, k) of grid n (kernels/ibd_kernel.h).
std::size_t cell_of(int n, int i, int j, int k) { return static_cast<std::size_t>(cell_index(n, i, j, k)); }

// The 3 cells of grid n, with their weights, that interpolate (quadratic Lagrange, in
// computational coordinates) to the centre of cell `child` of grid 2n along one direction: the
// parent and its two neighbours, one sided at the grid's ends. The interpolation error of the
// prolonged field is diffused by the fine step and adds to the difference of the two steps:
// linear interpolation (its error of the order of the grid error itself) read the sphere's error
// 2.1-5.9x high, cubic the m = 4 body's at grid 16 6x low; quadratic is within 2 on the m = 4 body
// at grids 8 to 16 (docs/accuracy.md, "The estimate inside the fix").
std::array<std::pair<int, double>, 3> child_weights(int child, int n) {
    constexpr int points = 3;
    const double x = (child + 0.5) / 2 - 0.5;  // the child's centre in parent cell indices
    const int start = std::min(std::max(child / 2 - 1, 0), n - points);
    std::array<std::pair<int, double>, points> w;
    for (int a = 0; a < points; ++a) {
        double weight = 1;
        for (int b = 0; b < points; ++b)
            if (b != a) weight *= (x - (start + b)) / (a - b);
        w[a] = {start + a, weight};
    }
    return w;
}

// The scheme a step used: auto reports its choice as "auto: NAME[: ...]".
Scheme scheme_used(Scheme scheme, const AdvanceResult& r) {
    if (scheme != Scheme::Auto) return scheme;
    const std::string prefix = "auto: ";
    if (r.message.compare(0, prefix.size(), prefix) != 0) return scheme;
    const std::string rest = r.message.substr(prefix.size());
    Scheme choice = scheme;
    parse_scheme(rest.substr(0, rest.find(':')), choice);
    return choice;
}

// Volume-weighted root mean square of a - b: the pointwise maximum of a one-step difference sits
// on a few skewed cells near the singular cube corners, where neither grid is in its asymptotic
// range (docs/accuracy.md, "The estimate inside the fix").
double rms_difference(const std::vector<double>& a, const std::vector<double>& b,
                      const std::vector<double>& volume) {
    double sum = 0, total = 0;
    for (std::size_t c = 0; c < a.size(); ++c) {
        sum += volume[c] * (a[c] - b[c]) * (a[c] - b[c]);
        total += volume[c];
    }
    return std::sqrt(sum / total);
}

bool failed(const AdvanceResult& r, const char* what, StepErrors& out) {
    if (r.ok) return false;
    out.ok = false;
    out.message = std::string(what) + ": " + r.message;
    return true;
}

// The patch map of the copies on `metric` (another grid), one per (rules, corner width), kept by
// that metric (DerivedTables): the step bounds are cached by map (operator.cpp), so a map made
// per estimate would be bounded anew each time.
std::shared_ptr<const PatchMap> grid_map(const Metric& metric, const PatchMap& fine) {
    using Key = std::tuple<std::vector<PatchSelector>, double>;
    struct Maps {
        std::mutex mutex;
        std::map<Key, std::shared_ptr<const PatchMap>> by_rules;
    };
    Maps& maps = metric.derived().get<Maps>();
    const Key key{fine.rules(), fine.corner_width()};
    std::lock_guard<std::mutex> lock(maps.mutex);
    auto& map = maps.by_rules[key];
    if (!map) map = std::make_shared<const PatchMap>(metric.n(), fine.rules(), fine.corner_width());
    return map;
}

}  // namespace

int scheme_time_order(Scheme scheme) {
    if (scheme == Scheme::Euler || scheme == Scheme::EulerFct || scheme == Scheme::ImplicitBe) return 1;
    if (scheme == Scheme::Rkl2 || scheme == Scheme::Implicit || scheme == Scheme::Trbdf2) return 2;
    return 0;
}

std::string estimate_grid_problem(int grid) {
    if (grid < kMinEstimateGrid || grid > kMaxEstimateGrid)
        return "needs a grid of " + std::to_string(kMinEstimateGrid) + " to " + std::to_string(kMaxEstimateGrid) +
               " (the grid estimate steps the particle on twice the cells per direction)";
    return "";
}

std::vector<double> field_of(const ParticleSolver& solver) {
    std::vector<double> f(solver.cells());
    for (std::size_t c = 0; c < f.size(); ++c) f[c] = solver.value(c);
    return f;
}

std::unique_ptr<ParticleSolver> copy_solver(const ParticleSolver& solver) {
    auto copy = ParticleSolver::create(solver.precision(), solver.metric_ptr(), solver.scale(),
                                       solver.material(), solver.boundary());
    copy_setup(solver, *copy);
    copy->set_sources(solver.sources());
    std::vector<double> state(solver.state_size());
    solver.pack(state.data());
    copy->unpack(state.data());
    return copy;
}

std::vector<double> restrict_field(const Metric& fine, const std::vector<double>& field) {
    const int n = fine.n();
    const std::vector<double> volume = parent_volumes(fine);
    std::vector<double> heat(volume.size(), 0.0);
    for (std::size_t c = 0; c < field.size(); ++c) heat[parent_cell(c, n)] += fine.volume()[c] * field[c];
    for (std::size_t p = 0; p < heat.size(); ++p) heat[p] /= volume[p];
    return heat;
}

std::vector<double> parent_volumes(const Metric& fine) {
    const int n = fine.n();
    std::vector<double> volume(static_cast<std::size_t>(n / 2) * (n / 2) * (n / 2), 0.0);
    for (std::size_t c = 0; c < fine.cells(); ++c) volume[parent_cell(c, n)] += fine.volume()[c];
    return volume;
}

namespace {

// The copy of `solver` on `metric` (its own patch map of the same rules): `field` on the copy's
// cells, `sources` already on its cells, a fresh ledger (the copy's field is its initial heat).
std::unique_ptr<ParticleSolver> copy_on_grid(const ParticleSolver& solver, std::shared_ptr<const Metric> metric,
                                             std::vector<double> field, std::vector<PointSource> sources) {
    Boundary boundary{grid_map(*metric, *solver.boundary().map), solver.boundary().values};
    auto copy = ParticleSolver::create(solver.precision(), std::move(metric), solver.scale(), solver.material(),
                                       boundary);
    copy_setup(solver, *copy);
    copy->set_sources(std::move(sources));
    std::vector<double> state = std::move(field);
    const std::size_t cells = state.size();
    state.resize(cells + ParticleSolver::kLedgerDoubles, 0.0);
    copy->unpack(state.data());
    state[cells] = copy->energy();  // a fresh ledger: the copied field is its initial heat
    copy->unpack(state.data());
    return copy;
}

}  // namespace

std::unique_ptr<ParticleSolver> coarse_copy(const ParticleSolver& solver) {
    const Metric& fine = solver.metric();
    auto metric = fine.on_grid(fine.n() / 2);
    std::vector<PointSource> sources = solver.sources();
    for (PointSource& s : sources) s.cell = parent_cell(s.cell, fine.n());
    return copy_on_grid(solver, std::move(metric), restrict_field(fine, field_of(solver)), std::move(sources));
}

std::vector<double> prolong_field(int n, const std::vector<double>& field) {
    const int m = 2 * n;
    std::vector<double> fine(static_cast<std::size_t>(m) * m * m);
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
            for (int k = 0; k < m; ++k) {
                double v = 0;
                for (const auto& wi : child_weights(i, n))
                    for (const auto& wj : child_weights(j, n))
                        for (const auto& wk : child_weights(k, n))
                            v += wi.second * wj.second * wk.second * field[cell_of(n, wi.first, wj.first, wk.first)];
                fine[cell_of(m, i, j, k)] = v;
            }
    return fine;
}

std::unique_ptr<ParticleSolver> fine_copy(const ParticleSolver& solver) {
    const Metric& coarse = solver.metric();
    const int n = coarse.n(), m = 2 * n;
    auto metric = coarse.on_grid(m);
    std::vector<PointSource> sources;
    for (const PointSource& s : solver.sources()) {
        const std::size_t nn = static_cast<std::size_t>(n);
        const int i = static_cast<int>(s.cell / (nn * nn)), j = static_cast<int>((s.cell / nn) % nn),
                  k = static_cast<int>(s.cell % nn);
        std::vector<std::size_t> children;
        double volume = 0;
        for (int di = 0; di < 2; ++di)
            for (int dj = 0; dj < 2; ++dj)
                for (int dk = 0; dk < 2; ++dk) {
                    children.push_back(cell_of(m, 2 * i + di, 2 * j + dj, 2 * k + dk));
                    volume += metric->volume()[children.back()];
                }
        for (std::size_t c : children) sources.push_back({c, s.watts * metric->volume()[c] / volume});
    }
    return copy_on_grid(solver, std::move(metric), prolong_field(n, field_of(solver)), std::move(sources));
}

StepErrors estimate_step_errors(const ParticleSolver& solver, double dt, Scheme scheme, GridCopy grid_copy) {
    StepErrors out;
    // The step the run takes, on a copy.
    auto full = copy_solver(solver);
    const AdvanceResult step = full->advance(dt, scheme);
    if (failed(step, "step", out)) return out;
    const Scheme used = scheme_used(scheme, step);
    out.scheme = scheme_name(used);
    const int p = scheme_time_order(used);
    const std::vector<double> t_full = field_of(*full);

    // Step doubling: twice the sub-steps, each half as long (a sub-cycled step halved as a whole
    // would take the same sub-steps again).
    auto half = copy_solver(solver);
    const long pieces = 2 * std::max(step.substeps, 1L);
    for (long k = 0; k < pieces; ++k)
        if (failed(half->advance(dt / static_cast<double>(pieces), used), "half steps", out))
            return out;
    const double two_p = std::pow(2.0, p > 0 ? p : 1);
    out.time_K = rms_difference(t_full, field_of(*half), solver.metric().volume()) * two_p / (two_p - 1);

    const double spatial = std::pow(2.0, 2);
    if (grid_copy == GridCopy::Finer) {
        // The same step on twice the cells per direction, from the prolonged state; increments
        // are compared, so that the restriction of the prolonged field (not exactly the field)
        // cancels.
        auto fine = fine_copy(solver);
        const std::vector<double> fine_before = restrict_field(fine->metric(), field_of(*fine));
        if (failed(fine->advance(dt, used), "fine step", out)) return out;
        std::vector<double> fine_step = restrict_field(fine->metric(), field_of(*fine));
        const std::vector<double> before = field_of(solver);
        for (std::size_t c = 0; c < fine_step.size(); ++c) fine_step[c] += before[c] - fine_before[c];
        out.grid_K = rms_difference(fine_step, t_full, solver.metric().volume()) * spatial / (spatial - 1);
        return out;
    }
    // The same step on half the cells per direction, from the restricted state.
    if (solver.metric().n() % 2 != 0 || solver.metric().n() < 8) {
        out.ok = false;
        out.message = "the half-grid estimate needs an even grid >= 8";
        return out;
    }
    auto coarse = coarse_copy(solver);
    if (failed(coarse->advance(dt, used), "coarse step", out)) return out;
    out.grid_K = rms_difference(restrict_field(solver.metric(), t_full), field_of(*coarse),
                                parent_volumes(solver.metric())) /
                 (spatial - 1);
    return out;
}

std::uint64_t sample_rank(long tag) {
    std::uint64_t z = static_cast<std::uint64_t>(tag) + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

std::vector<long> choose_sample(std::vector<long> tags, int count) {
    std::sort(tags.begin(), tags.end(), [](long a, long b) {
        const std::uint64_t ra = sample_rank(a), rb = sample_rank(b);
        return ra != rb ? ra < rb : a < b;
    });
    tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
    if (static_cast<int>(tags.size()) > count) tags.resize(static_cast<std::size_t>(count));
    std::sort(tags.begin(), tags.end());
    return tags;
}

SampleSummary summarise(std::vector<TaggedErrors> errors) {
    std::sort(errors.begin(), errors.end(),
              [](const TaggedErrors& a, const TaggedErrors& b) { return a.tag < b.tag; });
    SampleSummary s;
    s.count = static_cast<int>(errors.size());
    if (errors.empty()) return s;
    for (const TaggedErrors& e : errors) {
        s.time_max = std::max(s.time_max, e.time_K);
        s.grid_max = std::max(s.grid_max, e.grid_K);
        s.time_mean += e.time_K;
        s.grid_mean += e.grid_K;
    }
    s.time_mean /= s.count;
    s.grid_mean /= s.count;
    return s;
}

}  // namespace ibd
