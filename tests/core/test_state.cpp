// Explicit state (docs/method.md section 8): the tables derived from a metric live and
// die with it and cannot be handed to another metric; two cache owners share nothing.
#include <gtest/gtest.h>

#include <memory>
#include <new>

#include "ibd/integrator.hpp"
#include "ibd/metric.hpp"
#include "ibd/operator.hpp"
#include "ibd/solver.hpp"
#include "ibd/sweep.hpp"

namespace ibd {
namespace {

const Shape kSphere = normalise({1, 1, 1, 2}).unit;
const Shape kRod = normalise({4, 1, 1, 6}).unit;

Boundary cold(int n) { return Boundary::from_rules(n, {{PatchSelector::All, PatchBc::dirichlet(0)}}); }

// A process-wide table keyed by the metric's address kept the table after the metric was freed
// (until the next look-up); the metric's own tables go with it.
TEST(State, DerivedTablesAreFreedWithTheirMetric) {
    auto metric = std::make_shared<const Metric>(kSphere, 8);
    std::weak_ptr<const SweepTable<double>> table = sweep_table<double>(metric);
    std::weak_ptr<const Metric> coarse = metric->on_grid(4);
    rate_bounds_unit(*metric, cold(8), 1.0);
    EXPECT_GE(metric->derived().size(), 3u);  // sweep table, siblings, rate bounds
    ASSERT_FALSE(table.expired());
    ASSERT_FALSE(coarse.expired());
    metric.reset();
    EXPECT_TRUE(table.expired());
    EXPECT_TRUE(coarse.expired());
}

// A metric built where a freed one lived (the same address) gets tables of its own: the table of
// grid 6 for the rod, never the sphere's of grid 8.
TEST(State, NoStaleSweepTableForAMetricAtAReusedAddress) {
    alignas(Metric) unsigned char storage[sizeof(Metric)];
    auto unowned = [](const Metric* m) { return std::shared_ptr<const Metric>(m, [](const Metric*) {}); };
    const Metric* first = new (storage) Metric(kSphere, 8);
    const auto sphere_table = sweep_table<double>(unowned(first));
    EXPECT_EQ(sphere_table->n(), 8);
    first->~Metric();
    const Metric* second = new (storage) Metric(kRod, 6);
    ASSERT_EQ(static_cast<const void*>(second), static_cast<const void*>(first));
    const auto rod_table = sweep_table<double>(unowned(second));
    ASSERT_EQ(rod_table->n(), 6);
    const SweepTable<double> fresh(Metric(kRod, 6));
    for (int p = 0; p < 6; ++p)
        for (std::size_t i = 0; i < fresh.plane_stride(); ++i)
            ASSERT_EQ(rod_table->plane(p)[i], fresh.plane(p)[i]) << "plane " << p << " entry " << i;
    second->~Metric();
}

// The same metric asked twice gives the same table; the metric on another grid is built once,
// kept by the metric, and has the numbers of one built directly.
TEST(State, TablesAreBuiltOncePerMetric) {
    auto metric = std::make_shared<const Metric>(kRod, 8);
    EXPECT_EQ(sweep_table<float>(metric), sweep_table<float>(metric));
    EXPECT_NE(static_cast<const void*>(sweep_table<float>(metric).get()),
              static_cast<const void*>(sweep_table<double>(metric).get()));
    const auto fine = metric->on_grid(16);
    EXPECT_EQ(fine, metric->on_grid(16));
    const Metric direct(kRod, 16);
    ASSERT_EQ(fine->n(), 16);
    EXPECT_EQ(fine->volume(), direct.volume());
    EXPECT_EQ(fine->kface<double>(), direct.kface<double>());
    EXPECT_THROW(metric->on_grid(8), std::invalid_argument);
}

// Two owners (two fixes, two tests) share no metric and no table: clearing one leaves the
// other's metrics, and the tables of each owner's metric are its own.
TEST(State, TwoCacheOwnersShareNothing) {
    MetricCache a, b;
    const auto ma = a.get(kSphere, 8), mb = b.get(kSphere, 8);
    EXPECT_NE(ma, mb);
    EXPECT_EQ(a.get(kSphere, 8), ma);
    EXPECT_EQ(ma->kface<double>(), mb->kface<double>());
    EXPECT_NE(sweep_table<double>(ma), sweep_table<double>(mb));
    a.clear();
    EXPECT_EQ(a.size(), 0u);
    EXPECT_EQ(b.size(), 1u);
    EXPECT_EQ(b.get(kSphere, 8), mb);
    EXPECT_NE(a.get(kSphere, 8), ma);  // a builds anew: ma is no longer its entry
}

// Solvers made through different caches step to the same bits (the cache holds no numbers of
// its own), and each cache holds the metric of its solver only.
TEST(State, SolversOfTwoCachesGiveTheSameField) {
    MetricCache a, b;
    auto run = [](MetricCache& cache) {
        auto s = make_solver(cache, {1, 0.8, 0.6, 4}, 8, {1.5, 2500, 800}, cold(8));
        s->fill(400.0);
        EXPECT_TRUE(s->advance(2e-3, "implicit-be").ok);
        EXPECT_TRUE(s->advance(2e-3, "euler").ok);
        std::vector<double> f(s->cells());
        for (std::size_t c = 0; c < f.size(); ++c) f[c] = s->value(c);
        return f;
    };
    EXPECT_EQ(run(a), run(b));
    EXPECT_EQ(a.size(), 1u);
    EXPECT_EQ(b.size(), 1u);
}

// The enum the library carries and the user's words: every name of the table parses to its own
// entry and back; an unknown or differently spelt name is refused (the caller's message names it).
TEST(State, SchemeEnumRoundTripsEveryNameOfTheTable) {
    const std::vector<SchemeEntry>& table = scheme_table();
    ASSERT_EQ(table.size(), 7u);
    for (std::size_t i = 0; i < table.size(); ++i) {
        const Scheme id = table[i].id;
        EXPECT_EQ(static_cast<std::size_t>(id), i) << table[i].name;
        Scheme parsed = id == Scheme::Euler ? Scheme::Auto : Scheme::Euler;
        ASSERT_TRUE(parse_scheme(table[i].name, parsed)) << table[i].name;
        EXPECT_EQ(parsed, id);
        EXPECT_STREQ(scheme_name(id), table[i].name);
        EXPECT_EQ(&scheme_entry(id), &table[i]);
        EXPECT_EQ(find_scheme(table[i].name), &table[i]);
    }
    EXPECT_EQ(scheme_names(), "euler|euler-fct|rkl2|implicit|implicit-be|trbdf2|auto");
    for (const char* bad : {"", "Euler", "implicit_be", "crank-nicolson", "auto "}) {
        Scheme untouched = Scheme::Trbdf2;
        EXPECT_FALSE(parse_scheme(bad, untouched)) << bad;
        EXPECT_EQ(untouched, Scheme::Trbdf2);
    }
}

// The overload by name (tests, tools) steps exactly as the enum and refuses an unknown name.
TEST(State, AdvanceByNameEqualsAdvanceByEnum) {
    MetricCache cache;
    for (const SchemeEntry& e : scheme_table()) {
        auto by_name = make_solver(cache, {1, 0.8, 0.6, 4}, 8, {1.5, 2500, 800}, cold(8));
        auto by_enum = make_solver(cache, {1, 0.8, 0.6, 4}, 8, {1.5, 2500, 800}, cold(8));
        by_name->fill(400.0);
        by_enum->fill(400.0);
        const AdvanceResult a = by_name->advance(5e-3, std::string(e.name));
        const AdvanceResult b = by_enum->advance(5e-3, e.id);
        EXPECT_TRUE(a.ok && b.ok) << e.name;
        EXPECT_EQ(a.message, b.message) << e.name;
        for (std::size_t c = 0; c < by_name->cells(); ++c)
            ASSERT_EQ(by_name->value(c), by_enum->value(c)) << e.name << " cell " << c;
    }
    auto s = make_solver(cache, {1, 1, 1, 2}, 8, {1, 1, 1}, cold(8));
    try {
        s->advance(1e-3, "bogus");
        ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "unknown scheme 'bogus'");
    }
}

}  // namespace
}  // namespace ibd
