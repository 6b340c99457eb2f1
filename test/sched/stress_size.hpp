#pragma once
// Iteration counts for the contention tests: large in optimised builds, smaller under the
// sanitizers, which slow each access by an order of magnitude.
#include <cstdint>

namespace terrastat::test {

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
inline constexpr std::uint64_t kStressItems = 200'000;
#else
inline constexpr std::uint64_t kStressItems = 3'000'000;
#endif

}  // namespace terrastat::test
