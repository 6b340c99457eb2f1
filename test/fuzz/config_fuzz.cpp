// libFuzzer target for the configuration loader: any text must give either a configuration
// every component check accepts or an error message, never a crash, an exception or a hang.
#include <cstdint>
#include <string>

#include "config/config.hpp"
#include "test/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto r = terrastat::config::load_string(text);
  if (r.error.empty()) {
    // What the loader lets through must pass the components' own checks.
    terrastat::fuzz::require(terrastat::check_config(r.config.terrain) == nullptr);
    terrastat::fuzz::require(terrastat::check_config(r.config.global) == nullptr);
    terrastat::fuzz::require(terrastat::check_config(r.config.trav) == nullptr);
    terrastat::fuzz::require(terrastat::check_config(r.config.rollover) == nullptr);
  }
  return 0;
}
