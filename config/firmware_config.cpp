// Reading the firmware sections ([executive], [tasks.*], [lidar], [ins], [map], [clock],
// [replay], [gpio]) into FirmwareConfig; the checks are in firmware_config_check.cpp, the
// --print-config text in firmware_config_describe.cpp.
#include "config/firmware_config.hpp"

#include <cmath>
#include <filesystem>

#include "config/config.hpp"
#include "config/section_reader.hpp"
#include "hal/velodyne/model.hpp"

namespace terrastat::config {
namespace {

TimeNs ns_of(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

void fill_executive(SectionFields& f, void* ctx) {
  auto& e = *static_cast<ExecutiveConfig*>(ctx);
  f.get("top_priority", e.top_priority);
  f.get("allow_non_rt", e.allow_non_rt);
  f.get("audit_log", e.audit_log);
  f.get("global_worker_cpu", e.global_worker_cpu);
  f.get("watermark_lag_s", e.watermark_lag_s);
  f.get("watchdog_max_misses", e.watchdog_max_misses);
  f.get("stop_timeout_s", e.stop_timeout_s);
}

void fill_task(SectionFields& f, void* ctx) {
  auto& t = *static_cast<TaskConfig*>(ctx);
  f.get("period_s", t.period_s);
  f.get("deadline_s", t.deadline_s);
  f.get("budget_s", t.budget_s);
  f.get("cpu", t.cpu);
  f.get("modelled_cost_s", t.modelled_cost_s);
}

struct LidarFields {
  FirmwareConfig* c;
  std::string model;
  const std::string* base_dir;  // the configuration file's folder ("" = working directory)
};

// [lidar] calibration and return_mode (after the model is known): the file resolved against
// the configuration's folder, loaded, validated and checked against the model; each failure
// at its key's line.
void fill_lidar_table(SectionFields& f, LidarFields& l) {
  FirmwareConfig& c = *l.c;
  pipeline::PipelineConfig& p = c.pipeline;
  f.get("calibration", c.lidar_calibration);
  f.get("return_mode", c.lidar_return_mode);
  if (const auto mode = parse_return_mode(c.lidar_return_mode)) {
    p.lidar.hdl64e_return_mode = *mode;
  } else {
    f.fail_key("return_mode", "return_mode '" + c.lidar_return_mode +
                                  "' must be \"strongest\", \"last\" or \"dual\"");
  }
  const hal::velodyne::ModelInfo& info = hal::velodyne::model_info(p.lidar.model);
  if (c.lidar_calibration.empty()) {
    if (p.lidar.model == hal::velodyne::Model::kHdl64e) {
      f.fail_key("model", "model \"" + std::string(info.name) +
                              "\" has no built-in calibration: set calibration to the unit's "
                              "db.xml or YAML file");
    }
    return;
  }
  std::filesystem::path path(c.lidar_calibration);
  if (path.is_relative() && !l.base_dir->empty()) {
    path = std::filesystem::path(*l.base_dir) / path;
  }
  c.lidar_calibration_path = path.lexically_normal().string();
  std::string why;
  auto table = hal::velodyne::load_calibration_file(c.lidar_calibration_path, &why);
  if (!table) {
    f.fail_key("calibration", "calibration '" + c.lidar_calibration_path + "': " + why);
    return;
  }
  if (table->num_lasers != info.num_lasers) {
    f.fail_key("calibration", "calibration '" + c.lidar_calibration_path + "' describes " +
                                  std::to_string(table->num_lasers) + " lasers, model \"" +
                                  std::string(info.name) + "\" has " +
                                  std::to_string(info.num_lasers));
    return;
  }
  c.lidar_calibration_table = *table;
}

void fill_lidar(SectionFields& f, void* ctx) {
  auto& l = *static_cast<LidarFields*>(ctx);
  pipeline::PipelineConfig& p = l.c->pipeline;
  f.get("model", l.model);
  f.get("sectors_per_revolution", p.lidar.sectors_per_revolution);
  f.get("spin_hz", p.lidar.spin_hz);
  f.get("scan_slots", p.lidar.scan_slots);
  std::uint64_t cap = p.lidar.scan_capacity_points;
  f.get("scan_capacity_points", cap);
  p.lidar.scan_capacity_points = static_cast<std::size_t>(cap);
  f.get("min_range_m", p.lidar.min_range_m);
  f.get("max_range_m", p.lidar.max_range_m);
  double timeout = to_seconds(p.lidar_timeout_ns);
  f.get("timeout_s", timeout);
  p.lidar_timeout_ns = ns_of(timeout);
  Extrinsic& m = p.map.mount;
  f.get("mount_x_m", m.x);
  f.get("mount_y_m", m.y);
  f.get("mount_z_m", m.z);
  f.get("mount_roll_rad", m.roll);
  f.get("mount_pitch_rad", m.pitch);
  f.get("mount_yaw_rad", m.yaw);
  LiveInputConfig& live = l.c->live;
  f.get("address", live.lidar_address);
  f.get("interface", live.lidar_interface);
  f.get("sensor_address", live.lidar_sensor_address);
  f.get("data_port", live.lidar_data_port);
  f.get("position_port", live.lidar_position_port);
  f.get("sensor_data_source_port", live.lidar_sensor_data_source_port);
  f.get("sensor_position_source_port", live.lidar_sensor_position_source_port);
  // The value in the message: an address typo is the usual mistake (check_config says why
  // for every key, without the value).
  std::uint32_t ip = 0;
  for (const auto& [key, text] :
       {std::pair<const char*, const std::string&>{"address", live.lidar_address},
        {"sensor_address", live.lidar_sensor_address}}) {
    if (!parse_ipv4(text, ip)) {
      f.fail(std::string(key) + " '" + text + "' is not an IPv4 address (a.b.c.d)");
    }
  }
  const auto model = hal::velodyne::model_from_name(l.model);
  if (!model) {
    f.fail("model '" + l.model + "' is not a known Velodyne model");
  } else {
    p.lidar.model = *model;
    fill_lidar_table(f, l);
  }
}

void fill_ins(SectionFields& f, void* ctx) {
  auto& c = *static_cast<FirmwareConfig*>(ctx);
  hal::ins::InsGateConfig& g = c.pipeline.gate;
  f.get("good_status_mask", g.good_status_mask);
  f.get("max_speed_mps", g.max_speed_mps);
  f.get("max_position_sigma_m", g.max_position_sigma_m);
  f.get("max_attitude_sigma_deg", g.max_attitude_sigma_deg);
  std::uint64_t cap = c.pipeline.map.poses.capacity;
  f.get("history_capacity", cap);
  c.pipeline.map.poses.capacity = static_cast<std::size_t>(cap);
  double gap = to_seconds(c.pipeline.map.poses.max_gap_ns);
  f.get("max_gap_s", gap);
  c.pipeline.map.poses.max_gap_ns = ns_of(gap);
  f.get("device", c.live.ins_device);
  f.get("baud", c.live.ins_baud);
  f.get("source", c.live.ins_source);
  f.get("can_interface", c.live.ins_can_interface);
}

void fill_map(SectionFields& f, void* ctx) {
  auto& m = *static_cast<pipeline::MapStageConfig*>(ctx);
  std::uint64_t chunk = m.chunk_points;
  f.get("chunk_points", chunk);
  m.chunk_points = static_cast<std::size_t>(chunk);
  double wait = to_seconds(m.pose_wait_ns);
  f.get("pose_wait_s", wait);
  m.pose_wait_ns = ns_of(wait);
}

void fill_clock(SectionFields& f, void* ctx) {
  auto& c = *static_cast<FirmwareConfig*>(ctx);
  std::int32_t leap = c.pipeline.lidar.leap_seconds;
  f.get("leap_seconds", leap);
  c.pipeline.lidar.leap_seconds = leap;
}

void fill_replay(SectionFields& f, void* ctx) {
  f.get("max_bytes", *static_cast<std::uint64_t*>(ctx));
}

void fill_gpio(SectionFields& f, void* ctx) {
  auto& g = *static_cast<GpioRolesConfig*>(ctx);
  f.get("heartbeat_chip", g.heartbeat.chip);
  f.get("heartbeat_line", g.heartbeat.line);
  f.get("heartbeat_toggle_s", g.heartbeat_toggle_s);
  f.get("map_valid_chip", g.map_valid.chip);
  f.get("map_valid_line", g.map_valid.line);
  f.get("inhibit_chip", g.inhibit.chip);
  f.get("inhibit_line", g.inhibit.line);
  f.get("inhibit_active_low", g.inhibit_active_low);
  f.get("pps_chip", g.pps.chip);
  f.get("pps_line", g.pps.line);
}

}  // namespace

FirmwareConfig default_firmware_config() {
  FirmwareConfig c;
  c.pipeline.map.mount.z = 1.8;  // lidar 1.8 m above the vehicle origin (the simulator's)
  return c;
}

void read_firmware(const toml::table& root, FirmwareConfig& c, std::string& err,
                   const std::string& base_dir) {
  read_section(root, "executive", "executive", err, fill_executive, &c.executive);
  LidarFields lf{&c, std::string(hal::velodyne::model_info(c.pipeline.lidar.model).name),
                 &base_dir};
  read_section(root, "lidar", "lidar", err, fill_lidar, &lf);
  read_section(root, "ins", "ins", err, fill_ins, &c);
  read_section(root, "map", "map", err, fill_map, &c.pipeline.map);
  read_section(root, "clock", "clock", err, fill_clock, &c);
  read_section(root, "replay", "replay", err, fill_replay, &c.replay_max_bytes);
  read_section(root, "gpio", "gpio", err, fill_gpio, &c.gpio);
  const toml::node* tasks = root.get("tasks");
  if (tasks == nullptr || !err.empty()) {
    return;
  }
  const toml::table* t = tasks->as_table();
  if (t == nullptr) {
    err = "[tasks] is not a table";
    return;
  }
  for (const auto& [k, v] : *t) {
    bool known = false;
    for (TaskConfig& task : c.tasks) {
      if (task.name == k.str()) {
        known = true;
        const std::string label = "tasks." + std::string(task.name);
        read_section(*t, task.name, label, err, fill_task, &task);
      }
    }
    if (!known && err.empty()) {
      err = "unknown task [tasks." + std::string(k.str()) + "]";
    }
  }
}

void complete_firmware(Config& c) {
  c.firmware.pipeline.map.terrain = c.terrain;
  c.firmware.pipeline.map.trav = c.trav;
  c.firmware.pipeline.global.terrain = c.global_tiles.terrain;
  c.firmware.pipeline.global.trav = c.global_tiles.trav;
  c.firmware.pipeline.global.checkpoint_period_ns = ns_of(c.global_tiles.checkpoint_period_s);
}

}  // namespace terrastat::config
