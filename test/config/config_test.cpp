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

TEST_CASE("the traversability method and the sigma floor per weight mode", "[config]") {
  CHECK(load_string("").config.trav.method == terrastat::TravMethod::kFineStep);
  const auto fine = load_string("[traversability]\nmethod = \"fine_step\"\n");
  REQUIRE(fine.error.empty());
  CHECK(fine.config.trav.method == terrastat::TravMethod::kFineStep);
  const auto paper = load_string("[traversability]\nmethod = \"paper\"\n");
  REQUIRE(paper.error.empty());
  CHECK(paper.config.trav.method == terrastat::TravMethod::kPaper);
  CHECK(load_string("[traversability]\nmethod = \"magic\"\n").error.find("method must be") !=
        std::string::npos);
  // 1/S_w is a variance only for inverse-variance weights: the default floor and the
  // fine-step detector are refused with the others (negative control: the accepted
  // combination below).
  for (const char* mode : {"uniform", "paper_eq5"}) {
    const std::string w = std::string("[weights]\nmode = \"") + mode + "\"\n";
    INFO(mode);
    CHECK(load_string(w + "[traversability]\nmethod = \"fine_step\"\n")
              .error.find("needs weights.mode") != std::string::npos);
    CHECK(load_string(w + "[traversability]\nmethod = \"paper\"\n").error.find("floor_from_sw") !=
          std::string::npos);
    CHECK(load_string(w + "[traversability]\nmethod = \"paper\"\nfloor_from_sw = false\n")
              .error.empty());
  }
}
