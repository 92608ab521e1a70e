// splitmix64: a small generator that gives the same sequence on every platform, so that a fuzz
// test draws the same inputs everywhere (a failure names its iteration and can be replayed).
#pragma once
#include <cstdint>
#include <vector>

namespace ibd::test {

struct SplitMix {
    std::uint64_t s;
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    // 0 .. n-1, in the type of n.
    template <class N> N below(N n) { return static_cast<N>(next() % static_cast<std::uint64_t>(n)); }
    // [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    template <class T> const T& pick(const std::vector<T>& v) { return v[below(v.size())]; }
};

}  // namespace ibd::test
