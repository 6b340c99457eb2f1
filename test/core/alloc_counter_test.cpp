// The zero-allocation tests are only as good as the counter: show it sees each kind.
#include <catch2/catch.hpp>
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
