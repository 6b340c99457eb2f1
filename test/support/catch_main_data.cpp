// Main for tests that read ../shared/data: without it they report "skipped" (exit 77, the
// ctest SKIP_RETURN_CODE), never "passed".
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cstdio>

#include "test/support/shared_data.hpp"

int main(int argc, char* argv[]) {
  if (!terrastat::test::shared_data_dir()) {
    std::fputs("shared data folder absent (TERRASTAT_SHARED_DATA): test skipped\n", stderr);
    return 77;
  }
  return Catch::Session().run(argc, argv);
}
