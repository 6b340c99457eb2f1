#include <catch2/catch.hpp>

#include "config/config.hpp"

using terrastat::config::load_file;
using terrastat::config::load_string;

TEST_CASE("the shipped configuration is valid and means what it says", "[config]") {
  const auto r = load_file(TERRASTAT_DEFAULT_CONFIG);
  REQUIRE(r.error.empty());
  CHECK(r.config.terrain.cells_x == 300);
  CHECK(r.config.terrain.resolution_m == 0.2);
  CHECK(r.config.terrain.weight.mode == terrastat::WeightMode::kInverseVariance);
  CHECK(r.config.terrain.weight.mount_sigma_rad == 0.0017);
  CHECK(r.config.global.extent_x_m == 400.0);
}

TEST_CASE("bad configurations are refused with the key that is wrong", "[config]") {
  struct Case {
    const char* toml;
    const char* expect;
  };
  const Case cases[] = {
      {"[terrain_map]\ncells_x = 301\n", "block_cells"},
      {"[terrain_map]\ncells_x = -4\n", "cells_x"},
      {"[terrain_map]\nresolution_m = \"fine\"\n", "resolution_m has the wrong type"},
      {"[terrain_map]\ncels_x = 10\n", "unknown key 'cels_x'"},
      {"[terain_map]\n", "unknown section"},
      {"[weights]\nmode = \"median\"\n", "mode must be"},
      {"[weights]\nrange_sigma_m = 0.0\nposition_sigma_m = 0.0\n", "noise floor"},
      {"[global_map]\nresolution_m = 0.5\n", "must equal"},
      {"[global_map]\nextent_x_m = 1e9\n", "2^24"},
      {"[terrain_map\ncells_x = 3", "syntax error"},
      {"terrain_map = 3\n", "is not a table"},
  };
  for (const auto& c : cases) {
    const auto r = load_string(c.toml);
    INFO(c.toml << " -> " << r.error);
    CHECK(r.error.find(c.expect) != std::string::npos);
  }
  CHECK(load_file("/nonexistent/terrastat.toml").error.find("/nonexistent") != std::string::npos);
}

TEST_CASE("absent keys keep the documented defaults", "[config]") {
  const auto r = load_string("[terrain_map]\ncells_x = 100\n");
  REQUIRE(r.error.empty());
  CHECK(r.config.terrain.cells_x == 100);
  CHECK(r.config.terrain.cells_y == 300);
}

TEST_CASE("weight-mode names: one spelling for [weights] mode and --weights", "[config]") {
  using terrastat::WeightMode;
  using terrastat::config::parse_weight_mode;
  CHECK(parse_weight_mode("inverse_variance") == WeightMode::kInverseVariance);
  CHECK(parse_weight_mode("paper_eq5") == WeightMode::kPaperEq5);
  CHECK(parse_weight_mode("uniform") == WeightMode::kUniform);
  CHECK_FALSE(parse_weight_mode("Uniform"));
  CHECK_FALSE(parse_weight_mode(""));
  // Every name the help text lists loads through the file to the mode parse_weight_mode
  // gives, and a name the list lacks is refused by both.
  std::string_view names = terrastat::config::kWeightModeNames;
  int count = 0;
  while (!names.empty()) {
    const auto bar = names.find('|');
    const std::string name(names.substr(0, bar));
    names = bar == std::string_view::npos ? std::string_view{} : names.substr(bar + 1);
    const auto r = load_string("[weights]\nmode = \"" + name + "\"\n");
    REQUIRE(r.error.empty());
    REQUIRE(parse_weight_mode(name));
    CHECK(r.config.terrain.weight.mode == *parse_weight_mode(name));
    ++count;
  }
  CHECK(count == 3);
  CHECK_FALSE(load_string("[weights]\nmode = \"median\"\n").error.empty());
}
