#pragma once
// Counts heap allocations made by this process, so that tests can prove a periodic path
// allocates nothing after initialisation. Every test executable links the counting
// replacements of operator new (all forms) and, outside sanitizer builds, of malloc,
// calloc, realloc and aligned_alloc (which forward to glibc's __libc_* entry points).
#include <cstdint>

namespace terrastat::test {

// Allocations (operator new and the C allocators) since process start.
std::uint64_t allocation_count() noexcept;

// Bytes those allocations asked for (not less what was freed: a gross figure, for tests that
// measure what a constructor allocates; realloc counts its new size).
std::uint64_t allocated_bytes() noexcept;

// True when C allocators are counted too (false under ASan/TSan, which own malloc).
bool counts_c_allocations() noexcept;

// Allocations made while an instance is alive, for `REQUIRE(scope.count() == 0)`.
class AllocationScope {
 public:
  AllocationScope() noexcept : start_(allocation_count()), start_bytes_(allocated_bytes()) {}
  [[nodiscard]] std::uint64_t count() const noexcept { return allocation_count() - start_; }
  [[nodiscard]] std::uint64_t bytes() const noexcept { return allocated_bytes() - start_bytes_; }

 private:
  std::uint64_t start_;
  std::uint64_t start_bytes_;
};

}  // namespace terrastat::test
