// [can_output] through the configuration loader: the shipped file gives the documented
// defaults; unknown keys, wrong types and impossible budgets or regions are refused with
// the key's name.
#include <catch2/catch.hpp>
#include <string>

#include "config/config.hpp"

using terrastat::config::load_string;

namespace {
std::string with(const std::string& body) { return "[can_output]\n" + body + "\n"; }
}  // namespace

TEST_CASE("the shipped terrastat.toml carries the default CAN output", "[cancost][config]") {
  const auto r = terrastat::config::load_file(TERRASTAT_DEFAULT_CONFIG);
  REQUIRE(r.error.empty());
  const auto& c = r.config.can_output.protocol;
  CHECK(r.config.can_output.interface == "can0");
  CHECK(r.config.can_output.live_socket);
  CHECK(r.config.can_output.check_txqueuelen);
  CHECK(c.base_id == 0x600);
  CHECK_FALSE(c.fd);
  CHECK(c.bit_rate == 500000);
  CHECK(c.budget_fraction == 0.4);
  CHECK(c.roi_ahead_m == 30.0);
  CHECK(c.roi_width_m == 20.0);
  CHECK(c.roi_resolution_m == 0.4);
  CHECK(terrastat::cancost::roi_cells_x(c) == 75);
  CHECK(terrastat::cancost::roi_cells_y(c) == 50);
}

TEST_CASE("[can_output] values are read and bad ones refused", "[cancost][config]") {
  auto r = load_string(
      with("fd = true\nbase_id = 0x18DA0000\nextended_ids = true\ninterface = \"vcan0\""));
  REQUIRE(r.error.empty());
  CHECK(r.config.can_output.protocol.fd);
  CHECK(r.config.can_output.protocol.base_id == 0x18DA0000U);
  CHECK(r.config.can_output.interface == "vcan0");
  const auto live = load_string(with("live_socket = false\ncheck_txqueuelen = false"));
  REQUIRE(live.error.empty());
  CHECK_FALSE(live.config.can_output.live_socket);
  CHECK_FALSE(live.config.can_output.check_txqueuelen);
  CHECK(load_string(with("live_socket = 1")).error.find("live_socket has the wrong type") !=
        std::string::npos);
  CHECK(load_string(with("bogus = 1")).error.find("unknown key 'bogus'") != std::string::npos);
  CHECK(load_string(with("fd = 1")).error.find("fd has the wrong type") != std::string::npos);
  CHECK(load_string(with("base_id = 0x7FA")).error.find("base_id") != std::string::npos);
  CHECK(load_string(with("budget_fraction = 0.01")).error.find("budget") != std::string::npos);
  CHECK(load_string(with("roi_width_m = 40.0")).error.find("4096") != std::string::npos);
  CHECK(load_string(with("cost_levels = 15")).error.find("cost_levels") != std::string::npos);
  CHECK(load_string(with("bit_rate = -5")).error.find("bit_rate") != std::string::npos);
  CHECK(load_string(with("interface = \"a-very-long-ifname\"")).error.find("interface") !=
        std::string::npos);
}
