// [global_tiles]: defaults equal the shipped file, resolutions follow the local map, bad
// values and budgets are refused with the key or "needs N MiB".
#include <catch2/catch.hpp>

#include "config/config.hpp"

using terrastat::config::load_file;
using terrastat::config::load_string;

TEST_CASE("the shipped [global_tiles] equals the compiled defaults", "[config][tiles]") {
  const auto shipped = load_file(TERRASTAT_DEFAULT_CONFIG);
  REQUIRE(shipped.error.empty());
  const auto defaults = load_string("[terrain_map]\n");  // a section, no keys: every default
  REQUIRE(defaults.error.empty());
  for (const auto* c : {&shipped.config.global_tiles, &defaults.config.global_tiles}) {
    CHECK(c->terrain.tile_cells == 256);
    CHECK(c->terrain.pool_tiles == 64);
    CHECK(c->terrain.max_tiles == 65536);
    CHECK(c->terrain.memory_budget_mib == 256);
    CHECK(c->terrain.resolution_m == 0.2);  // terrain_map.resolution_m
    CHECK(c->trav.tile_cells == 128);
    CHECK(c->trav.pool_tiles == 64);
    CHECK(c->trav.memory_budget_mib == 64);
    CHECK(c->trav.resolution_m == Approx(0.4).epsilon(1e-15));  // × block_cells
    CHECK(c->checkpoint_period_s == 10.0);
  }
}

TEST_CASE("bad [global_tiles] values are refused with the key or the memory needed",
          "[config][tiles]") {
  struct Case {
    const char* toml;
    const char* expect;
  };
  const Case cases[] = {
      {"[global_tiles]\nterrain_tile_cells = 100\n", "power of two"},
      {"[global_tiles]\nterrain_pool_tiles = -1\n", "terrain_pool_tiles has the wrong type"},
      {"[global_tiles]\ntrav_max_tiles = \"many\"\n", "trav_max_tiles has the wrong type"},
      {"[global_tiles]\nterrain_pool_tiles = 1000\n", "needs 2"},
      {"[global_tiles]\ntrav_pool_tiles = 400\n", "[global_tiles] trav: needs 1"},
      {"[global_tiles]\npool_tiles = 4\n", "unknown key 'pool_tiles'"},
      {"[global_tiles]\ncheckpoint_period_s = -1.0\n", "checkpoint_period_s must be"},
      {"global_tiles = 3\n", "is not a table"},
  };
  for (const auto& c : cases) {
    const auto r = load_string(c.toml);
    INFO(c.toml << " -> " << r.error);
    CHECK(r.error.find(c.expect) != std::string::npos);
  }
}
