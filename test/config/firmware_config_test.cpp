// The firmware's sections of terrastat.toml: defaults as documented, values read with their
// units, every kind of mistake refused with the section's name.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "config/config.hpp"
#include "config/firmware_config.hpp"
#include "hal/velodyne/encoder.hpp"
#include "pipeline/scan_buffers.hpp"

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
      "scan_capacity_points = 40000\n"
      "[ins]\nhistory_capacity = 8192\nmax_gap_s = 0.1\n"
      "[executive]\ntop_priority = 70\nallow_non_rt = true\nwatchdog_max_misses = 3\n");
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
  CHECK(fw.executive.watchdog_max_misses == 3);
  CHECK(load_string("[terrain_map]\n").config.firmware.executive.watchdog_max_misses == 0);
  CHECK(load_string("[executive]\nwatchdog_max_misses = -1\n").error.find("watchdog_max_misses") !=
        std::string::npos);
}

// The scan buffers against the sensor (pipeline/scan_buffers.hpp), figures worked by hand.
// Slots: 10 Hz x 10 sectors = 100 scans/s; a scan waits up to pose_wait 0.2 + lag 0.002 +
// map period 0.010 = 0.212 s: ceil(21.2) + 2 = 24. Points: a VLP-16 in dual (its packets
// may say so) sends 2 x 754 packets/s x 384 returns; at one sector of 10 Hz that is
// 57 907.2 a scan, + 384 for the packet that crosses the boundary: 58 292.
TEST_CASE("firmware config: scan buffers sized from the sensor's rate", "[config][firmware]") {
  const auto d = load_string("[terrain_map]\n");
  REQUIRE(d.error.empty());
  CHECK(d.config.firmware.pipeline.lidar.spin_hz == 10.0);
  const terrastat::pipeline::ScanBufferNeed n = terrastat::pipeline::scan_buffer_need(
      d.config.firmware.pipeline.lidar, 212 * terrastat::kNsPerMs);
  CHECK(n.scans_per_s == 100.0);
  CHECK(n.slots == 24);
  CHECK(load_string("[lidar]\nscan_slots = 24\n").error.empty());
  const std::string few = load_string("[lidar]\nscan_slots = 23\n").error;
  CHECK(few.find("lidar.scan_slots = 23 is too few") == 0);
  CHECK(few.find("24 buffers") != std::string::npos);
  // The waits count: a 50 ms map period makes it ceil(25.2) + 2 = 28.
  CHECK(load_string("[lidar]\nscan_slots = 27\n[tasks.map]\nperiod_s = 0.05\n")
            .error.find("28 buffers") != std::string::npos);
  // A faster motor: 20 Hz x 10 = 200 scans/s, ceil(42.4) + 2 = 45 > the default 32.
  CHECK(load_string("[lidar]\nspin_hz = 20.0\n").error.find("45 buffers") != std::string::npos);
  CHECK(load_string("[lidar]\nspin_hz = 20.0\nscan_slots = 45\n").error.empty());
  for (const char* bad : {"4.9", "20.5", "0.0"}) {
    CHECK(
        load_string(std::string("[lidar]\nspin_hz = ") + bad + "\n").error.find("lidar.spin_hz") ==
        0);
  }
  // Whole revolutions of a VLP-16: 58 292 returns a scan (above), 6 slots (ceil(2.12) + 2 = 5).
  const std::string small =
      load_string("[lidar]\nsectors_per_revolution = 1\nscan_capacity_points = 58291\n").error;
  CHECK(small.find("lidar.scan_capacity_points = 58291 is too small") == 0);
  CHECK(small.find("58292 returns") != std::string::npos);
  CHECK(load_string("[lidar]\nsectors_per_revolution = 1\nscan_capacity_points = 58292\n")
            .error.empty());
  // The HDL-64E's dual is 5/3 of its single rate (3472.17 packets/s): 5786.95 x 384 / 100
  // = 22 221.9 a scan + 384 = 22 606; strongest: 13 333.1 + 384 = 13 718.
  terrastat::pipeline::LidarStageConfig h;
  h.model = terrastat::hal::velodyne::Model::kHdl64e;
  h.hdl64e_return_mode = terrastat::hal::velodyne::ReturnMode::kDual;
  CHECK(terrastat::pipeline::scan_buffer_need(h, 0).points == 22606);
  CHECK(terrastat::pipeline::scan_buffer_need(h, 0).slots == 2);
  h.hdl64e_return_mode = terrastat::hal::velodyne::ReturnMode::kStrongest;
  CHECK(terrastat::pipeline::scan_buffer_need(h, 0).points == 13718);
}

TEST_CASE("firmware config: executive.stop_timeout_s (the HIL bench's slower guest)",
          "[config][firmware]") {
  CHECK(load_string("[terrain_map]\n").config.firmware.executive.stop_timeout_s == 0.2);
  CHECK(load_string("[executive]\nstop_timeout_s = 10.0\n")
            .config.firmware.executive.stop_timeout_s == 10.0);
  // Outside 0.01 .. 60 s: refused by name (0 would abandon every task at once).
  for (const char* bad : {"0.0", "0.005", "61.0", "-1.0"}) {
    CHECK(load_string(std::string("[executive]\nstop_timeout_s = ") + bad + "\n")
              .error.find("stop_timeout_s") != std::string::npos);
  }
}

TEST_CASE("firmware config: mistakes are refused with their place", "[config][firmware]") {
  CHECK(load_string("[tasks.mapp]\nperiod_s = 0.01\n").error == "unknown task [tasks.mapp]");
  CHECK(load_string("[tasks.map]\nperiod = 0.01\n").error.find("line 2: [tasks.map] unknown key") ==
        0);
  CHECK(load_string("[tasks.map]\nbudget_s = 0.5\n").error.find("tasks.*") == 0);
  CHECK(load_string("[lidar]\nmodel = \"VLP-99\"\n").error.find("line 1: [lidar] model") == 0);
  CHECK(load_string("[lidar]\nscan_slots = 64\n").error.find("lidar.scan_slots") == 0);
  CHECK(load_string("[ins]\nhistory_capacity = -1\n").error.find("line 1: [ins]") == 0);
  CHECK(load_string("[executive]\ntop_priority = 3\n").error.find("executive.top_priority") == 0);
  CHECK(load_string("[tasks]\nmap = 1\n").error.find("[tasks.map] is not a table") == 0);
  // A boolean must be one: toml++ would read 1 as true.
  CHECK(load_string("[executive]\nallow_non_rt = 1\n").error ==
        "line 2: [executive] allow_non_rt has the wrong type or range: expected true or false");
  CHECK(load_string("[lidar]\nmodel = 64\n").error.find("model has the wrong type") !=
        std::string::npos);
}

TEST_CASE("firmware config: the lidar receive keys are read and checked", "[config][firmware]") {
  const auto ok = load_string(
      "[lidar]\naddress = \"192.168.1.77\"\ninterface = \"eth1\"\n"
      "sensor_address = \"192.168.1.201\"\ndata_port = 2370\nposition_port = 8310\n"
      "sensor_data_source_port = 2368\nsensor_position_source_port = 8308\n");
  REQUIRE(ok.error.empty());
  const auto& l = ok.config.firmware.live;
  CHECK(l.lidar_address == "192.168.1.77");
  CHECK(l.lidar_interface == "eth1");
  CHECK(l.lidar_sensor_address == "192.168.1.201");
  CHECK(l.lidar_data_port == 2370);
  CHECK(l.lidar_position_port == 8310);
  CHECK(l.lidar_sensor_data_source_port == 2368);
  CHECK(l.lidar_sensor_position_source_port == 8308);
  std::uint32_t ip = 0;
  REQUIRE(terrastat::config::parse_ipv4(l.lidar_sensor_address, ip));
  CHECK(ip == 0xC0A801C9U);  // 192.168.1.201 by hand: C0.A8.01.C9
  struct Bad {
    const char* toml;
    const char* expect;  // the start of the message (or a part naming the key and value)
  };
  const Bad cases[] = {
      {"[lidar]\naddress = \"127.0.0.300\"\n", "'127.0.0.300' is not an IPv4 address"},
      {"[lidar]\naddress = \"localhost\"\n", "'localhost' is not an IPv4 address"},
      {"[lidar]\naddress = \"\"\n", "address '' is not an IPv4 address"},
      {"[lidar]\nsensor_address = \"192.168.1\"\n", "sensor_address '192.168.1' is not"},
      {"[lidar]\nsensor_address = \"::1\"\n", "sensor_address '::1' is not an IPv4"},
      {"[lidar]\ndata_port = 0\n", "lidar.data_port must be in 1..65535"},
      {"[lidar]\ndata_port = 65536\n", "lidar.data_port must be in 1..65535"},
      {"[lidar]\nposition_port = 70000\n", "lidar.position_port must be in 1..65535"},
      {"[lidar]\ndata_port = -1\n", "data_port has the wrong type or range"},
      {"[lidar]\ndata_port = 8308\n", "lidar.data_port and lidar.position_port must differ"},
      {"[lidar]\ninterface = \"eth0/1\"\n", "lidar.interface must be"},
      {"[lidar]\ninterface = \"eth 1\"\n", "lidar.interface must be"},
      {"[lidar]\ninterface = \"..\"\n", "lidar.interface must be"},
      {"[lidar]\ninterface = \"abcdefghijklmnop\"\n", "lidar.interface must be"},  // 16 bytes
      {"[lidar]\nsensor_port = 2368\n", "unknown key 'sensor_port'"},
      {"[lidar]\nsensor_data_source_port = 65536\n", "lidar.sensor_data_source_port"},
      {"[lidar]\nsensor_position_source_port = 70000\n", "sensor_position_source_port must"},
  };
  for (const Bad& b : cases) {
    const auto r = load_string(b.toml);
    INFO(b.toml);
    INFO(r.error);
    CHECK(r.error.find(b.expect) != std::string::npos);
  }
  // Boundaries accepted (controls for the range checks): 1, 65535, a 15-byte name.
  CHECK(load_string("[lidar]\ndata_port = 1\nposition_port = 65535\n").error.empty());
  CHECK(load_string("[lidar]\ninterface = \"abcdefghijklmno\"\n").error.empty());
  CHECK(load_string("[lidar]\nsensor_data_source_port = 65535\n").error.empty());
  // Configurations built in code go through the same check.
  terrastat::config::LiveInputConfig code;
  CHECK(terrastat::config::check_live_lidar(code) == nullptr);
  code.lidar_sensor_address = "300.1.1.1";
  CHECK(std::string(terrastat::config::check_live_lidar(code)).find("lidar.sensor_address") == 0);
}

TEST_CASE("firmware config: the GPIO roles are read by chip and line name and checked",
          "[config][firmware][gpio]") {
  const auto ok = load_string(
      "[gpio]\nheartbeat_chip = \"terrastat-sim\"\nheartbeat_line = \"heartbeat_out\"\n"
      "heartbeat_toggle_s = 0.1\ninhibit_chip = \"gpiochip3\"\ninhibit_line = \"estop_in\"\n"
      "inhibit_active_low = true\n");
  REQUIRE(ok.error.empty());
  const auto& g = ok.config.firmware.gpio;
  CHECK(g.heartbeat.chip == "terrastat-sim");
  CHECK(g.heartbeat.line == "heartbeat_out");
  CHECK(g.heartbeat.used());
  CHECK(g.heartbeat_toggle_s == 0.1);
  CHECK(g.inhibit.line == "estop_in");
  CHECK(g.inhibit_active_low);
  CHECK_FALSE(g.map_valid.used());  // unset: not used
  CHECK_FALSE(g.pps.used());
  struct Bad {
    const char* toml;
    const char* expect;
  };
  const Bad cases[] = {
      {"[gpio]\nheartbeat_chip = \"c\"\n", "gpio.heartbeat_chip and gpio.heartbeat_line"},
      {"[gpio]\npps_line = \"pps_in\"\n", "gpio.pps_chip and gpio.pps_line"},
      {"[gpio]\nmap_valid_chip = \"c\"\nmap_valid_line = \"abcdefghijklmnopqrstuvwxyz0123456\"\n",
       "gpio.map_valid_chip"},
      {"[gpio]\ninhibit_chip = \"c\"\ninhibit_line = \"x\"\npps_chip = \"c\"\npps_line = \"x\"\n",
       "one line cannot serve two roles"},
      {"[gpio]\nheartbeat_toggle_s = 0.0\n", "gpio.heartbeat_toggle_s"},
      {"[gpio]\nheartbeat_toggle_s = 11.0\n", "gpio.heartbeat_toggle_s"},
      // Faster than the monitor that toggles it (5 ms by default): it would come out at 5 ms.
      {"[gpio]\nheartbeat_toggle_s = 0.004\n", "at least tasks.monitor.period_s"},
      // The face-edge rule's ground band as tall as the step it must not hide (0.35 m).
      {"[terrain_map]\nedge_ground_m = 0.35\n", "edge_ground_m must be below"},
      {"[gpio]\nheartbeat_line = 3\n", "heartbeat_line has the wrong type"},
      {"[gpio]\nwatchdog_line = \"x\"\n", "unknown key 'watchdog_line'"},
      {"[ins]\nsource = \"can\"\n[gpio]\npps_chip = \"c\"\npps_line = \"pps\"\n",
       "PPS is taken by the serial INS source only"},
  };
  for (const Bad& b : cases) {
    const auto r = load_string(b.toml);
    INFO(b.toml);
    INFO(r.error);
    CHECK(r.error.find(b.expect) != std::string::npos);
  }
  // Controls: the same line on two chips is two lines; the toggle's bounds are accepted.
  CHECK(load_string("[gpio]\ninhibit_chip = \"a\"\ninhibit_line = \"x\"\npps_chip = \"b\"\n"
                    "pps_line = \"x\"\nheartbeat_toggle_s = 0.005\n")
            .error.empty());
  CHECK(load_string("[tasks.monitor]\nperiod_s = 0.001\n[gpio]\nheartbeat_toggle_s = 0.001\n")
            .error.empty());  // a faster monitor allows a faster toggle
  CHECK(load_string("[gpio]\nheartbeat_toggle_s = 10.0\n").error.empty());
  CHECK(load_string("[ins]\nsource = \"serial\"\n[gpio]\npps_chip = \"c\"\npps_line = \"pps\"\n")
            .error.empty());  // control: PPS with the serial source
}

// [lidar] calibration and return_mode (issue 10): the unit's table from a file beside the
// configuration, checked against the model when the configuration loads, each mistake
// refused at its key's line; the return mode read into the HDL-64E decoder's setting.
TEST_CASE("firmware config: the lidar's calibration file and return mode", "[config][firmware]") {
  namespace fs = std::filesystem;
  namespace hv = terrastat::hal::velodyne;
  using terrastat::config::load_file;
  const fs::path dir = fs::temp_directory_path() / ("cfg-cal-" + std::to_string(::getpid()));
  fs::create_directories(dir / "etc");
  fs::create_directories(dir / "cal");
  const hv::Calibration sim = hv::simulated_hdl64e_calibration();
  std::ofstream(dir / "cal" / "unit.yaml") << hv::calibration_yaml_text(sim);
  // The same file cut to 16 lasers (num_lasers below the entries is accepted by the parser).
  std::string cut = hv::calibration_yaml_text(sim);
  cut.replace(cut.find("num_lasers: 64"), 14, "num_lasers: 16");
  std::ofstream(dir / "cal" / "sixteen.yaml") << cut;
  const fs::path cfg = dir / "etc" / "terrastat.toml";
  const auto write = [&](const std::string& lidar) {
    std::ofstream(cfg) << "# unit\n[lidar]\n" << lidar;
  };

  // The dual HDL-64E's scans need 22 606 returns (the scan-buffer case above): the default
  // 16 384 is refused.
  write("model = \"HDL-64E\"\ncalibration = \"../cal/unit.yaml\"\nreturn_mode = \"dual\"\n");
  CHECK(load_file(cfg.string()).error.find("lidar.scan_capacity_points = 16384 is too small") !=
        std::string::npos);
  // Relative to the configuration's folder, not the working directory.
  write(
      "model = \"HDL-64E\"\ncalibration = \"../cal/unit.yaml\"\nreturn_mode = \"dual\"\n"
      "scan_capacity_points = 32768\n");
  const auto ok = load_file(cfg.string());
  REQUIRE(ok.error.empty());
  const auto& fw = ok.config.firmware;
  CHECK(fs::equivalent(fw.lidar_calibration_path, dir / "cal" / "unit.yaml"));
  REQUIRE(fw.lidar_calibration_table.has_value());
  // Read back bit for bit: the YAML carries 17 significant digits.
  CHECK(fw.lidar_calibration_table->num_lasers == 64);
  for (std::size_t i = 0; i < 64; ++i) {
    CHECK(fw.lidar_calibration_table->lasers[i].vert_rad == sim.lasers[i].vert_rad);
    CHECK(fw.lidar_calibration_table->ring[i] == sim.ring[i]);
  }
  CHECK(fw.pipeline.lidar.hdl64e_return_mode == hv::ReturnMode::kDual);
  CHECK(terrastat::config::describe(fw).find("lidar.return_mode = \"dual\"") != std::string::npos);
  CHECK(terrastat::config::describe(fw).find("(64 lasers, from the file)") != std::string::npos);
  write("return_mode = \"last\"\n");
  CHECK(load_file(cfg.string()).config.firmware.pipeline.lidar.hdl64e_return_mode ==
        hv::ReturnMode::kLast);

  struct Bad {
    const char* lidar;
    const char* expect;  // after "<file>: "
  };
  const Bad bad[] = {
      // unreadable: a missing file, named as resolved, at the key's line
      {"model = \"HDL-64E\"\n\ncalibration = \"../cal/none.yaml\"\n",
       "line 5: [lidar] calibration '"},
      // not this model's: 16 lasers for a 64-laser sensor
      {"model = \"HDL-64E\"\ncalibration = \"../cal/sixteen.yaml\"\n",
       "line 4: [lidar] calibration '"},
      // the HDL-64E has no built-in table
      {"model = \"HDL-64E\"\n", "line 3: [lidar] model \"HDL-64E\" has no built-in calibration"},
      {"return_mode = \"triple\"\n", "line 3: [lidar] return_mode 'triple' must be"},
      // a 64-laser file for a VLP-16
      {"calibration = \"../cal/unit.yaml\"\n", "line 3: [lidar] calibration '"},
  };
  for (const Bad& b : bad) {
    write(b.lidar);
    const std::string e = load_file(cfg.string()).error;
    INFO(b.lidar << " -> " << e);
    CHECK(e.find(cfg.string() + ": " + b.expect) == 0);
  }
  write("model = \"HDL-64E\"\ncalibration = \"../cal/sixteen.yaml\"\n");
  CHECK(load_file(cfg.string()).error.find("describes 16 lasers, model \"HDL-64E\" has 64") !=
        std::string::npos);
  write("calibration = \"../cal/none.yaml\"\n");
  CHECK(load_file(cfg.string()).error.find((dir / "cal" / "none.yaml").string()) !=
        std::string::npos);
  fs::remove_all(dir);
}
