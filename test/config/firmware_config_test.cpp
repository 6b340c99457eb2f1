// The firmware's sections of terrastat.toml: defaults as documented, values read with their
// units, every kind of mistake refused with the section's name.
#include <catch2/catch.hpp>

#include "config/config.hpp"

using terrastat::config::load_string;

TEST_CASE("firmware config: defaults are the design intent and valid", "[config][firmware]") {
  const auto r = load_string("[terrain_map]\n");  // a section, no keys: every default
  REQUIRE(r.error.empty());
  const auto& fw = r.config.firmware;
  CHECK(fw.tasks[0].name == "monitor");
  CHECK(fw.tasks[3].name == "map");
  CHECK(fw.tasks[3].period_s == 0.010);
  CHECK(fw.pipeline.map.mount.z == 1.8);
  CHECK(fw.pipeline.lidar.leap_seconds == 18);
  // The map sections are copied into the pipeline's configuration.
  CHECK(fw.pipeline.map.terrain.cells_x == r.config.terrain.cells_x);
  CHECK(fw.pipeline.global.terrain.pool_tiles == r.config.global_tiles.terrain.pool_tiles);
  CHECK(fw.pipeline.global.checkpoint_period_ns == 10'000'000'000);
}

TEST_CASE("firmware config: values are read", "[config][firmware]") {
  const auto r = load_string(
      "[tasks.map]\nperiod_s = 0.02\nbudget_s = 0.01\ncpu = 1\n"
      "[lidar]\nmodel = \"HDL-32E\"\nmount_z_m = 2.1\nsectors_per_revolution = 4\n"
      "[ins]\nhistory_capacity = 8192\nmax_gap_s = 0.1\n"
      "[executive]\ntop_priority = 70\nallow_non_rt = true\n");
  REQUIRE(r.error.empty());
  const auto& fw = r.config.firmware;
  CHECK(fw.tasks[3].period_s == 0.02);
  CHECK(fw.tasks[3].budget_s == 0.01);
  CHECK(fw.tasks[3].cpu == 1);
  CHECK(fw.pipeline.map.mount.z == 2.1);
  CHECK(fw.pipeline.lidar.sectors_per_revolution == 4);
  CHECK(fw.pipeline.map.poses.capacity == 8192);
  CHECK(fw.pipeline.map.poses.max_gap_ns == 100'000'000);
  CHECK(fw.executive.top_priority == 70);
  CHECK(fw.executive.allow_non_rt);
}

TEST_CASE("firmware config: mistakes are refused with their place", "[config][firmware]") {
  CHECK(load_string("[tasks.mapp]\nperiod_s = 0.01\n").error == "unknown task [tasks.mapp]");
  CHECK(load_string("[tasks.map]\nperiod = 0.01\n").error.find("[tasks.map] unknown key") == 0);
  CHECK(load_string("[tasks.map]\nbudget_s = 0.5\n").error.find("tasks.*") == 0);
  CHECK(load_string("[lidar]\nmodel = \"VLP-99\"\n").error.find("[lidar] model") == 0);
  CHECK(load_string("[lidar]\nscan_slots = 64\n").error.find("lidar.scan_slots") == 0);
  CHECK(load_string("[ins]\nhistory_capacity = -1\n").error.find("[ins]") == 0);
  CHECK(load_string("[executive]\ntop_priority = 3\n").error.find("executive.top_priority") == 0);
  CHECK(load_string("[tasks]\nmap = 1\n").error.find("[tasks.map] is not a table") == 0);
}
