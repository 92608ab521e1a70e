// ibd::PhaseTimer: exclusive time per phase (nested phases pause their parent), so the parts
// of an entry point add up to its wall time.
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>

#include "ibd/phase_timer.hpp"

namespace {

void busy(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
    }
}

}  // namespace

TEST(PhaseTimer, NestedPhaseIsExclusiveAndPartsAddUpToTheWall) {
    ibd::PhaseTimer t({"outer", "inner", "never"});
    const auto t0 = std::chrono::steady_clock::now();
    {
        auto outer = t.scope(0);
        busy(0.02);
        {
            auto inner = t.scope(1);
            busy(0.03);
        }
        busy(0.01);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_FALSE(t.running());
    EXPECT_GE(t.seconds(1), 0.03);
    EXPECT_GE(t.seconds(0), 0.03);
    EXPECT_EQ(t.seconds(2), 0.0);
    // Inner time is not counted twice: outer + inner is the wall time of the block.
    EXPECT_LE(t.total_seconds(), wall);
    EXPECT_GE(t.total_seconds(), 0.06);
    EXPECT_EQ(t.name(1), "inner");
    EXPECT_EQ(t.starts(0), 1);
    EXPECT_EQ(t.starts(2), 0);
}

TEST(PhaseTimer, ResetZeroesAndARunningPhaseCountsFromThen) {
    ibd::PhaseTimer t({"a", "b"});
    t.start(0);
    busy(0.02);
    const auto since = std::chrono::steady_clock::now();
    t.reset();
    busy(0.01);
    t.stop();
    const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
    EXPECT_GE(t.seconds(0), 0.01);
    EXPECT_LE(t.seconds(0), after);  // the 0.02 s before the reset are gone
    t.reset();
    EXPECT_EQ(t.total_seconds(), 0.0);
    EXPECT_EQ(t.starts(0), 0);
}

TEST(PhaseTimer, MisuseThrows) {
    ibd::PhaseTimer t({"a"});
    EXPECT_THROW(t.stop(), std::logic_error);
    EXPECT_THROW(t.start(1), std::out_of_range);
    EXPECT_THROW(t.start(-1), std::out_of_range);
}
