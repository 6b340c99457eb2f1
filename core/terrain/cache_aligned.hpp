#pragma once
// A standard allocator whose blocks start on a cache line (64 bytes: x86-64 and the ECU's
// Cortex-A cores). The terrain map's cells are 32 bytes: with the array on a line boundary
// no cell straddles two lines, so an ingest or a scroll touches one line per cell, not two
// for half of them (malloc only guarantees 16 bytes). Allocation happens at initialisation
// only (containers sized once, never grown).
#include <cstddef>
#include <new>

namespace terrastat {

inline constexpr std::size_t kCacheLineBytes = 64;

template <class T>
struct CacheAlignedAllocator {
  using value_type = T;
  CacheAlignedAllocator() noexcept = default;
  template <class U>
  explicit CacheAlignedAllocator(const CacheAlignedAllocator<U>& /*other*/) noexcept {}

  [[nodiscard]] T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{kCacheLineBytes}));
  }
  void deallocate(T* p, std::size_t /*n*/) noexcept {
    ::operator delete (p, std::align_val_t{kCacheLineBytes});
  }
  template <class U>
  friend bool operator==(const CacheAlignedAllocator& /*a*/,
                         const CacheAlignedAllocator<U>& /*b*/) noexcept {
    return true;
  }
};

}  // namespace terrastat
