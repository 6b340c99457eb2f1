#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "config/config.hpp"
#include "config/config_paths.hpp"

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
      // config_fuzz crash (UBSan: float-to-integer overflow inside toml++): an integer key
      // given a float beyond int64 is a type error, never a conversion.
      {"[terrain_map]\ncells_x = 2999999999999999999999999999999999999999999.0",
       "cells_x has the "
       "wrong type"},
      {"[terrain_map]\ncells_x = 300.0\n", "expected an integer"},
      // The face-edge keys (face_edge.hpp): the zone below half a cell, the ground band sane.
      {"[terrain_map]\nedge_zone_m = 0.1\n", "edge_zone_m must be in [0, resolution_m / 2)"},
      {"[terrain_map]\nedge_ground_m = 0.01\n", "edge_ground_m must be in [0.02, 1] m"},
      {"[traversability]\nclaim_edge_faces = 1\n", "claim_edge_faces has the wrong type"},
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

TEST_CASE("the face-edge keys are read", "[config]") {
  const auto r = load_string(
      "[terrain_map]\nedge_zone_m = 0.03\nedge_ground_m = 0.2\n"
      "[traversability]\nclaim_edge_faces = false\n");
  REQUIRE(r.error.empty());
  CHECK(r.config.terrain.edge_zone_m == 0.03);
  CHECK(r.config.terrain.edge_ground_m == 0.2);
  CHECK_FALSE(r.config.trav.claim_edge_faces);
}

TEST_CASE("compiled defaults equal the shipped configuration, key by key", "[config]") {
  const auto shipped = load_file(TERRASTAT_DEFAULT_CONFIG);
  REQUIRE(shipped.error.empty());
  const terrastat::config::Config d;  // what a command uses without --config
  const auto& f = shipped.config;
  // Exact equality: both are the same decimal literals parsed to the nearest double.
  CHECK(f.terrain.cells_x == d.terrain.cells_x);
  CHECK(f.terrain.cells_y == d.terrain.cells_y);
  CHECK(f.terrain.resolution_m == d.terrain.resolution_m);
  CHECK(f.terrain.block_cells == d.terrain.block_cells);
  CHECK(f.terrain.min_height_m == d.terrain.min_height_m);
  CHECK(f.terrain.max_height_m == d.terrain.max_height_m);
  CHECK(f.terrain.min_range_m == d.terrain.min_range_m);
  CHECK(f.terrain.max_range_m == d.terrain.max_range_m);
  CHECK(f.terrain.edge_zone_m == d.terrain.edge_zone_m);
  CHECK(f.terrain.edge_ground_m == d.terrain.edge_ground_m);
  CHECK(f.terrain.weight.mode == d.terrain.weight.mode);
  CHECK(f.terrain.weight.mount_sigma_rad == d.terrain.weight.mount_sigma_rad);
  CHECK(f.terrain.weight.timing_sigma_rad == d.terrain.weight.timing_sigma_rad);
  CHECK(f.terrain.weight.range_sigma_m == d.terrain.weight.range_sigma_m);
  CHECK(f.terrain.weight.position_sigma_m == d.terrain.weight.position_sigma_m);
  CHECK(f.global.extent_x_m == d.global.extent_x_m);
  CHECK(f.global.extent_y_m == d.global.extent_y_m);
  CHECK(f.global.resolution_m == d.global.resolution_m);
  CHECK(f.trav.dz_max_m == d.trav.dz_max_m);
  CHECK(f.trav.min_returns == d.trav.min_returns);
  CHECK(f.trav.rule == d.trav.rule);
  CHECK(f.trav.confidence == d.trav.confidence);
  CHECK(f.trav.p_max == d.trav.p_max);
  CHECK(f.trav.floor_from_sw == d.trav.floor_from_sw);
  CHECK(f.trav.min_sigma2_m2 == d.trav.min_sigma2_m2);
  CHECK(f.trav.rise_prior_flat_weight == d.trav.rise_prior_flat_weight);
  CHECK(f.trav.rise_prior_flat_sigma_m == d.trav.rise_prior_flat_sigma_m);
  CHECK(f.trav.rise_prior_span_m == d.trav.rise_prior_span_m);
  CHECK(f.trav.claim_edge_faces == d.trav.claim_edge_faces);
  CHECK(f.rollover.vehicle.track_width_m == d.rollover.vehicle.track_width_m);
  CHECK(f.rollover.vehicle.wheelbase_m == d.rollover.vehicle.wheelbase_m);
  CHECK(f.rollover.vehicle.patch_length_m == d.rollover.vehicle.patch_length_m);
  CHECK(f.rollover.vehicle.patch_width_m == d.rollover.vehicle.patch_width_m);
  CHECK(f.rollover.roll_max_rad == d.rollover.roll_max_rad);
  CHECK(f.rollover.min_returns_per_cell == d.rollover.min_returns_per_cell);
  CHECK(f.rollover.min_cells_per_patch == d.rollover.min_cells_per_patch);
  const auto& fl = f.firmware.live;
  const auto& dl = d.firmware.live;
  CHECK(fl.lidar_address == dl.lidar_address);
  CHECK(fl.lidar_interface == dl.lidar_interface);
  CHECK(fl.lidar_sensor_address == dl.lidar_sensor_address);
  CHECK(fl.lidar_data_port == dl.lidar_data_port);
  CHECK(fl.lidar_position_port == dl.lidar_position_port);
  CHECK(fl.lidar_sensor_data_source_port == dl.lidar_sensor_data_source_port);
  CHECK(fl.lidar_sensor_position_source_port == dl.lidar_sensor_position_source_port);
  CHECK(fl.ins_source == dl.ins_source);
  CHECK(fl.ins_can_interface == dl.ins_can_interface);
  CHECK(f.firmware.lidar_calibration == d.firmware.lidar_calibration);
  CHECK(f.firmware.lidar_calibration_path == d.firmware.lidar_calibration_path);
  CHECK(f.firmware.lidar_calibration_table.has_value() ==
        d.firmware.lidar_calibration_table.has_value());
  CHECK(f.firmware.lidar_return_mode == d.firmware.lidar_return_mode);
  CHECK(f.firmware.pipeline.lidar.hdl64e_return_mode ==
        d.firmware.pipeline.lidar.hdl64e_return_mode);
  const auto& fg = f.firmware.gpio;
  const auto& dg = d.firmware.gpio;
  for (const auto& [a, b] : {std::pair{&fg.heartbeat, &dg.heartbeat},
                             {&fg.map_valid, &dg.map_valid},
                             {&fg.inhibit, &dg.inhibit},
                             {&fg.pps, &dg.pps}}) {
    CHECK(a->chip == b->chip);
    CHECK(a->line == b->line);
  }
  CHECK(fg.heartbeat_toggle_s == dg.heartbeat_toggle_s);
  CHECK(fg.inhibit_active_low == dg.inhibit_active_low);
  CHECK(f.can_output.live_socket == d.can_output.live_socket);
  CHECK(f.can_output.check_txqueuelen == d.can_output.check_txqueuelen);
  // Negative control: a file that changes one value is seen as different.
  const auto changed = load_string("[weights]\nmount_sigma_rad = 0.0\n");
  REQUIRE(changed.error.empty());
  CHECK(changed.config.terrain.weight.mount_sigma_rad != d.terrain.weight.mount_sigma_rad);
  const auto sensor = load_string("[lidar]\nsensor_address = \"192.168.1.201\"\n");
  REQUIRE(sensor.error.empty());
  CHECK(sensor.config.firmware.live.lidar_sensor_address != dl.lidar_sensor_address);
}

TEST_CASE("a directory, an empty file or a bad value is refused with file, line and key",
          "[config]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("cfg-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  CHECK(load_file(dir.string()).error.find("not a regular file") != std::string::npos);
  const fs::path empty = dir / "empty.toml";
  std::ofstream(empty).close();
  CHECK(load_file(empty.string()).error.find("empty configuration") != std::string::npos);
  const fs::path bad = dir / "bad.toml";
  std::ofstream(bad) << "# comment\n[terrain_map]\ncells_x = 300\ncells_y = \"many\"\n";
  const auto e = load_file(bad.string()).error;
  INFO(e);
  CHECK(e.find(bad.string() + ": line 4: [terrain_map] cells_y") == 0);
  CHECK(e.find("an integer in") != std::string::npos);
  std::ofstream(bad) << "[traversability]\nconfidence = 1.5\n";
  const auto range = load_file(bad.string()).error;
  INFO(range);
  CHECK(range.find("line 1: [traversability]") != std::string::npos);
  CHECK(range.find("strictly between 0 and 1") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("paths from the configuration stay inside their folder", "[config]") {
  using terrastat::config::path_within;
  std::string why;
  CHECK(path_within("/var/lib/terrastat", "maps/terrain.tstat", "storage.map_file", &why) ==
        std::string("/var/lib/terrastat/maps/terrain.tstat"));
  CHECK(path_within("/var/lib/terrastat/", "a/../b.tstat", "k", &why) ==
        std::string("/var/lib/terrastat/a/../b.tstat"));  // stays inside: accepted as given
  struct Bad {
    const char* name;
    const char* reason;
  };
  for (const Bad& b : {Bad{"/etc/passwd", "absolute"}, Bad{"../escaped", "climbs out"},
                       Bad{"a/../../x", "climbs out"}, Bad{"", "empty"}, Bad{".", "folder itself"},
                       Bad{"a/..", "folder itself"}, Bad{"x\ny", "control character"}}) {
    INFO(b.name);
    CHECK_FALSE(path_within("/var/lib/terrastat", b.name, "storage.map_file", &why));
    CHECK(why.find(b.reason) != std::string::npos);
    CHECK(why.find("storage.map_file") == 0);
  }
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
    // The paper's method without the 1/S_w floor: the combination every weight mode allows.
    const auto r = load_string("[weights]\nmode = \"" + name +
                               "\"\n[traversability]\nmethod = \"paper\"\nfloor_from_sw = false\n");
    REQUIRE(r.error.empty());
    REQUIRE(parse_weight_mode(name));
    CHECK(r.config.terrain.weight.mode == *parse_weight_mode(name));
    ++count;
  }
  CHECK(count == 3);
  CHECK_FALSE(load_string("[weights]\nmode = \"median\"\n").error.empty());
}

TEST_CASE("the traversability method and the sigma floor per weight mode", "[config]") {
  CHECK(load_string("[terrain_map]\n").config.trav.method == terrastat::TravMethod::kFineStep);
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

TEST_CASE("the firmware sections' errors name the line too (file:line for every section)",
          "[config]") {
  namespace fs = std::filesystem;
  const fs::path bad =
      fs::temp_directory_path() / ("cfg-fw-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(bad) << "# comment\n[gpio]\nheartbeat_chip = \"c\"\nheartbeat_period_s = 1.0\n";
  const auto e = load_file(bad.string()).error;
  INFO(e);
  CHECK(e.find(bad.string() + ": line 4: [gpio] unknown key 'heartbeat_period_s'") == 0);
  std::ofstream(bad) << "[tasks.map]\n\nperiod_s = \"fast\"\n";
  const auto t = load_file(bad.string()).error;
  INFO(t);
  CHECK(t.find(bad.string() + ": line 3: [tasks.map] period_s has the wrong type") == 0);
  fs::remove(bad);
}
