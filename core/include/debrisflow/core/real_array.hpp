#pragma once
// Storage of the per-particle fields: std::vector with an allocator that starts every large
// array at its own offset within a 4 KiB page.
//
// Why: large allocations come straight from mmap, so every field array would start at the same
// offset in its page, and x[j], ax[j], L_xy[j], ... would share their low 12 address bits. The
// pair loops read and write many fields at the same index j one after the other; a load whose
// low 12 bits match an earlier, not yet completed store is held back until the store's address is
// known ("4K aliasing", a false dependence: Intel optimisation manual, sect. 3.6.8.1; AMD cores
// disambiguate loads from stores the same way). The offset is a multiple of 64 bytes (a cache line,
// so vector blocks stay aligned as before) taken from the page address, so it needs no state.
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "debrisflow/core/real.hpp"

namespace debrisflow {

template <class T>
struct SpreadAllocator {
    using value_type = T;
    SpreadAllocator() = default;
    template <class U> SpreadAllocator(const SpreadAllocator<U>&) {}

    static constexpr std::size_t kLarge = 1 << 16;  // smaller arrays: plain operator new
    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < kLarge) return static_cast<T*>(::operator new(bytes));
        char* base = static_cast<char*>(::operator new(bytes + 4096 + 64));
        char* p = base + start_offset(reinterpret_cast<std::uintptr_t>(base));
        reinterpret_cast<void**>(p)[-1] = base;  // for deallocate()
        return reinterpret_cast<T*>(p);
    }
    /// Where a large array starts in a block allocated at `base`: past a pointer-sized header,
    /// on a 64-byte boundary, then a whole number of cache lines further, 0 to 60 of them, chosen
    /// from the page number (consecutive pages get different offsets). At most 4096 + 64 bytes.
    static std::size_t start_offset(std::uintptr_t base) {
        const std::uintptr_t first = (base + sizeof(void*) + 63) & ~std::uintptr_t(63);
        return static_cast<std::size_t>(first - base) + 64 * static_cast<std::size_t>(((base >> 12) * 37) % 61);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (n * sizeof(T) < kLarge) ::operator delete(p);
        else ::operator delete(reinterpret_cast<void**>(p)[-1]);
    }
    template <class U> bool operator==(const SpreadAllocator<U>&) const { return true; }
    template <class U> bool operator!=(const SpreadAllocator<U>&) const { return false; }
};

/// A per-particle field of Real values.
using RealArray = std::vector<Real, SpreadAllocator<Real>>;

}  // namespace debrisflow
