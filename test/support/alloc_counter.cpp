#include "test/support/alloc_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

// GCC says it is sanitizing with __SANITIZE_*__, Clang only through __has_feature. Under a
// sanitizer, malloc belongs to the sanitizer's allocator: interposing glibc's would hand it
// memory it never saw (false overflow reports on new[] cookies, seen with clang ASan).
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TERRASTAT_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TERRASTAT_SANITIZED 1
#endif
#if defined(TERRASTAT_SANITIZED)
#define TERRASTAT_COUNT_C_ALLOC 0
#else
#define TERRASTAT_COUNT_C_ALLOC 1
#endif

namespace {
// Relaxed: a monotonic event counter read by the thread that wants the total; no other
// data is published through it.
std::atomic<std::uint64_t> g_allocations{0};
std::atomic<std::uint64_t> g_bytes{0};

void note(std::size_t bytes) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(bytes, std::memory_order_relaxed);
}

#if TERRASTAT_COUNT_C_ALLOC
extern "C" {
void* __libc_malloc(std::size_t);                 // NOLINT(bugprone-reserved-identifier)
void* __libc_calloc(std::size_t, std::size_t);    // NOLINT(bugprone-reserved-identifier)
void* __libc_realloc(void*, std::size_t);         // NOLINT(bugprone-reserved-identifier)
void* __libc_memalign(std::size_t, std::size_t);  // NOLINT(bugprone-reserved-identifier)
void __libc_free(void*);                          // NOLINT(bugprone-reserved-identifier)
}
#endif

void* raw_alloc(std::size_t n, std::size_t align) {
  note(n);
  void* p = nullptr;
#if TERRASTAT_COUNT_C_ALLOC
  p = align <= alignof(std::max_align_t) ? __libc_malloc(n == 0 ? 1 : n)
                                         : __libc_memalign(align, n == 0 ? 1 : n);
#else
  p = align <= alignof(std::max_align_t)
          ? std::malloc(n == 0 ? 1 : n)  // NOLINT
          : std::aligned_alloc(align, ((n + align - 1) / align) * align);
#endif
  return p;
}

void raw_free(void* p) noexcept {
#if TERRASTAT_COUNT_C_ALLOC
  __libc_free(p);
#else
  std::free(p);  // NOLINT(cppcoreguidelines-no-malloc)
#endif
}

}  // namespace

namespace terrastat::test {
std::uint64_t allocation_count() noexcept { return g_allocations.load(std::memory_order_relaxed); }
std::uint64_t allocated_bytes() noexcept { return g_bytes.load(std::memory_order_relaxed); }
bool counts_c_allocations() noexcept { return TERRASTAT_COUNT_C_ALLOC != 0; }
}  // namespace terrastat::test

#if TERRASTAT_COUNT_C_ALLOC
// NOLINTBEGIN(readability-inconsistent-declaration-parameter-name)
extern "C" void* malloc(std::size_t n) {
  note(n);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t s) {
  note(n * s);
  return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note(n);
  return __libc_realloc(p, n);
}
extern "C" void* aligned_alloc(std::size_t a, std::size_t n) {
  note(n);
  return __libc_memalign(a, n);
}
extern "C" void free(void* p) { __libc_free(p); }
// NOLINTEND(readability-inconsistent-declaration-parameter-name)
#endif

// Replacement operator new/delete: every form funnels into raw_alloc/raw_free.
void* operator new(std::size_t n) {
  void* p = raw_alloc(n, alignof(std::max_align_t));
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return raw_alloc(n, alignof(std::max_align_t));
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return raw_alloc(n, alignof(std::max_align_t));
}
void* operator new(std::size_t n, std::align_val_t a) {
  void* p = raw_alloc(n, static_cast<std::size_t>(a));
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { raw_free(p); }
void operator delete[](void* p) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t) noexcept { raw_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { raw_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { raw_free(p); }
