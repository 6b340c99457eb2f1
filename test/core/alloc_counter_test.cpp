// The zero-allocation tests are only as good as the counter: show it sees each kind.
#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <vector>

#include "test/support/alloc_counter.hpp"

TEST_CASE("allocation counter sees operator new and containers", "[alloc]") {
  const terrastat::test::AllocationScope scope;
  auto p = std::make_unique<int>(3);
  std::vector<double> v(100);
  CHECK(scope.count() >= 2);
  CHECK(*p + static_cast<int>(v.size()) == 103);
}

TEST_CASE("allocation counter sees malloc where it can", "[alloc]") {
  if (!terrastat::test::counts_c_allocations()) {
    SUCCEED("C allocations belong to the sanitizer in this build");
    return;
  }
  // The volatile store keeps the optimiser from pairing and deleting the malloc/free.
  static void* volatile escape = nullptr;
  const terrastat::test::AllocationScope scope;
  escape = std::malloc(64);  // NOLINT(cppcoreguidelines-no-malloc)
  const auto after_malloc = scope.count();
  std::free(escape);  // NOLINT(cppcoreguidelines-no-malloc)
  CHECK(after_malloc == 1);
}

TEST_CASE("allocation counter counts the bytes asked for", "[alloc]") {
  // The memory report's test (test/cli/memory_check_test.cpp) stands on these figures.
  const terrastat::test::AllocationScope scope;
  std::vector<double> v(1000);
  const std::uint64_t after_vector = scope.bytes();
  auto a = std::make_unique<std::array<char, 4096>>();
  const std::uint64_t after_array = scope.bytes();
  CHECK(after_vector == 1000 * sizeof(double));
  CHECK(after_array - after_vector == 4096);
  CHECK(v.size() + a->size() == 5096);
}
