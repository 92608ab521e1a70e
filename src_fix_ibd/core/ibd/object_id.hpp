// A process-wide serial number for the objects caches are keyed on (Metric, PatchMap, and the
// pools an engine keeps device buffers for). A cache keyed on an object's address can return an
// entry built for a freed object to a new one that reuses the address (after
// MetricCache::clear(), say); serial numbers are never reused.
#pragma once
#include <atomic>
#include <cstdint>

namespace ibd {

inline std::uint64_t next_object_id() {
    static std::atomic<std::uint64_t> next{1};
    return next.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace ibd
