#pragma once
// The alignment that keeps a producer's and a consumer's hot fields out of each other's
// cache line. std::hardware_destructive_interference_size is not used because GCC warns
// that its value may differ between translation units built with different -mtune.
#include <cstddef>

namespace terrastat::sched {

// 64 B on x86-64 and on the Cortex-A cores of the ECU; 128 B on aarch64 parts whose adjacent
// line prefetcher pulls lines in pairs, so we pay the larger value there.
#if defined(__aarch64__)
inline constexpr std::size_t kCacheLine = 128;
#else
inline constexpr std::size_t kCacheLine = 64;
#endif

}  // namespace terrastat::sched
