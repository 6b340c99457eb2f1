#include "test/support/shared_data.hpp"

#include <cstdlib>
#include <system_error>

namespace terrastat::test {

std::optional<std::filesystem::path> shared_data_dir() {
  const char* env = std::getenv("TERRASTAT_SHARED_DATA");  // NOLINT(concurrency-mt-unsafe)
  if (env == nullptr || *env == '\0') {
    return std::nullopt;
  }
  std::error_code ec;
  std::filesystem::path p(env);
  if (!std::filesystem::is_directory(p, ec)) {
    return std::nullopt;
  }
  return p;
}

std::filesystem::path shared_data(const std::filesystem::path& relative) {
  const auto dir = shared_data_dir();
  return dir ? *dir / relative : relative;
}

}  // namespace terrastat::test
