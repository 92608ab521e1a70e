// Cache-line (64-byte) aligned std::vector storage: the fused sweep (sweep.hpp) loads whole
// vector registers from these arrays, and aligned rows never straddle two cache lines.
#pragma once
#include <cstddef>
#include <new>
#include <vector>

namespace ibd {

template <class T> struct CacheAligned {
    using value_type = T;
    static constexpr std::align_val_t kAlign{64};
    CacheAligned() = default;
    template <class U> CacheAligned(const CacheAligned<U>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
    void deallocate(T* p, std::size_t) { ::operator delete(p, kAlign); }
    template <class U> bool operator==(const CacheAligned<U>&) const { return true; }
    template <class U> bool operator!=(const CacheAligned<U>&) const { return false; }
};
template <class T> using AlignedVector = std::vector<T, CacheAligned<T>>;

}  // namespace ibd
