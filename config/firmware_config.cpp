#include "config/firmware_config.hpp"

#include <arpa/inet.h>
#include <net/if.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "config/config.hpp"
#include "config/section_reader.hpp"
#include "hal/velodyne/model.hpp"

namespace terrastat::config {
namespace {

TimeNs ns_of(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }
double s_of(TimeNs ns) { return static_cast<double>(ns) * 1e-9; }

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
  f.get("scan_slots", p.lidar.scan_slots);
  std::uint64_t cap = p.lidar.scan_capacity_points;
  f.get("scan_capacity_points", cap);
  p.lidar.scan_capacity_points = static_cast<std::size_t>(cap);
  f.get("min_range_m", p.lidar.min_range_m);
  f.get("max_range_m", p.lidar.max_range_m);
  double timeout = s_of(p.lidar_timeout_ns);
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
  double gap = s_of(c.pipeline.map.poses.max_gap_ns);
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
  double wait = s_of(m.pose_wait_ns);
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

const char* check_config(const FirmwareConfig& c) noexcept {
  if (c.executive.top_priority < static_cast<std::int32_t>(kTaskCount) ||
      c.executive.top_priority > 99) {
    return "executive.top_priority must be in 5..99 (one SCHED_FIFO level per task)";
  }
  if (!(c.executive.watermark_lag_s >= 0.0 && c.executive.watermark_lag_s <= 1.0)) {
    return "executive.watermark_lag_s must be in 0..1";
  }
  if (!(c.executive.stop_timeout_s >= 0.01 && c.executive.stop_timeout_s <= 60.0)) {
    return "executive.stop_timeout_s must be in 0.01..60";
  }
  for (const TaskConfig& t : c.tasks) {
    const double d = t.deadline_s > 0.0 ? t.deadline_s : t.period_s;
    const double b = t.budget_s > 0.0 ? t.budget_s : d;
    if (!(t.period_s >= 1e-4 && t.period_s <= 10.0) || !(d <= t.period_s) || !(b <= d) ||
        t.deadline_s < 0.0 || t.budget_s < 0.0 || t.cpu < -1 || t.cpu > 1023 ||
        !(t.modelled_cost_s >= 0.0 && t.modelled_cost_s <= b)) {
      return "tasks.*: need 0.1 ms <= period <= 10 s, 0 < budget <= deadline <= period, "
             "0 <= modelled_cost <= budget, cpu -1..1023";
    }
  }
  if (const char* why = check_live_lidar(c.live)) {
    return why;
  }
  if (const char* why = check_live_ins(c.live)) {
    return why;
  }
  if (c.replay_max_bytes < 1024) {
    return "replay.max_bytes must be at least 1 KiB";
  }
  if (const char* why = check_gpio(c.gpio)) {
    return why;
  }
  // The PPS edges feed the serial source's clock (firmware/live_source.hpp); the CAN
  // source keeps its own mapping without a PPS input, so a PPS line there would be opened
  // and silently unused: refused instead.
  if (c.gpio.pps.used() && c.live.ins_source == "can") {
    return "gpio.pps_chip/pps_line: PPS is taken by the serial INS source only; with "
           "ins.source = \"can\" leave both \"\"";
  }
  return pipeline::check_config(c.pipeline);
}

const char* check_gpio(const GpioRolesConfig& g) noexcept {
  struct Role {
    const GpioRoleRef& ref;
    const char* why;
  };
  const std::array<Role, 4> roles{{
      {g.heartbeat,
       "gpio.heartbeat_chip and gpio.heartbeat_line: both set or both \"\", the "
       "line name at most 31 bytes"},
      {g.map_valid,
       "gpio.map_valid_chip and gpio.map_valid_line: both set or both \"\", the "
       "line name at most 31 bytes"},
      {g.inhibit,
       "gpio.inhibit_chip and gpio.inhibit_line: both set or both \"\", the line "
       "name at most 31 bytes"},
      {g.pps,
       "gpio.pps_chip and gpio.pps_line: both set or both \"\", the line name at most "
       "31 bytes"},
  }};
  for (const Role& r : roles) {
    if (r.ref.chip.empty() != r.ref.line.empty() || r.ref.line.size() > 31) {
      return r.why;
    }
  }
  for (std::size_t i = 0; i < roles.size(); ++i) {
    for (std::size_t j = i + 1; j < roles.size(); ++j) {
      if (roles[i].ref.used() && roles[i].ref.chip == roles[j].ref.chip &&
          roles[i].ref.line == roles[j].ref.line) {
        return "gpio.*_line: one line cannot serve two roles";
      }
    }
  }
  if (!(g.heartbeat_toggle_s >= 0.001 && g.heartbeat_toggle_s <= 10.0)) {
    return "gpio.heartbeat_toggle_s must be in 0.001..10 s";
  }
  return nullptr;
}

std::optional<hal::velodyne::ReturnMode> parse_return_mode(std::string_view name) noexcept {
  using hal::velodyne::ReturnMode;
  for (const ReturnMode m : {ReturnMode::kStrongest, ReturnMode::kLast, ReturnMode::kDual}) {
    if (name == return_mode_name(m)) {
      return m;
    }
  }
  return std::nullopt;
}

std::string_view return_mode_name(hal::velodyne::ReturnMode mode) noexcept {
  switch (mode) {
    case hal::velodyne::ReturnMode::kStrongest:
      return "strongest";
    case hal::velodyne::ReturnMode::kLast:
      return "last";
    case hal::velodyne::ReturnMode::kDual:
      return "dual";
    default:
      return "unknown";
  }
}

bool parse_ipv4(const std::string& text, std::uint32_t& host_order) noexcept {
  in_addr a{};
  if (::inet_pton(AF_INET, text.c_str(), &a) != 1) {
    return false;
  }
  host_order = ntohl(a.s_addr);
  return true;
}

namespace {

// The kernel's rule (dev_valid_name): below IFNAMSIZ, not "." or "..", no '/', ':' or
// white space; control characters (a NUL would cut the name short) refused as well.
bool interface_name_ok(const std::string& n) noexcept {
  bool bad_char = false;
  for (const char ch : n) {
    const auto u = static_cast<unsigned char>(ch);
    bad_char = bad_char || u <= 0x20 || u == 0x7F || ch == '/' || ch == ':';
  }
  return n.size() < IFNAMSIZ && n != "." && n != ".." && !bad_char;
}

}  // namespace

const char* check_live_ins(const LiveInputConfig& l) noexcept {
  if (l.ins_source != "serial" && l.ins_source != "can") {
    return "ins.source must be \"serial\" or \"can\"";
  }
  if (l.ins_can_interface.empty() || !interface_name_ok(l.ins_can_interface)) {
    return "ins.can_interface must be a network interface name (1 to 15 bytes, no '/', ':', "
           "white space or control characters), e.g. \"can0\"";
  }
  return nullptr;
}

const char* check_live_lidar(const LiveInputConfig& l) noexcept {
  std::uint32_t ip = 0;
  if (!parse_ipv4(l.lidar_address, ip)) {
    return "lidar.address must be an IPv4 address (a.b.c.d; 0.0.0.0 = any)";
  }
  if (!parse_ipv4(l.lidar_sensor_address, ip)) {
    return "lidar.sensor_address must be an IPv4 address (a.b.c.d; 0.0.0.0 = any)";
  }
  const auto port_ok = [](std::uint32_t p) { return p >= 1 && p <= 65535; };
  if (!port_ok(l.lidar_data_port)) {
    return "lidar.data_port must be in 1..65535";
  }
  if (!port_ok(l.lidar_position_port)) {
    return "lidar.position_port must be in 1..65535";
  }
  if (l.lidar_sensor_data_source_port > 65535 || l.lidar_sensor_position_source_port > 65535) {
    return "lidar.sensor_data_source_port / sensor_position_source_port must be in 0..65535 "
           "(0 = any)";
  }
  if (l.lidar_data_port == l.lidar_position_port) {
    return "lidar.data_port and lidar.position_port must differ (one socket each)";
  }
  if (!interface_name_ok(l.lidar_interface)) {
    return "lidar.interface must be a network interface name (at most 15 bytes, no '/', ':', "
           "white space or control characters; \"\" = any)";
  }
  return nullptr;
}

namespace {

void describe_tasks(const FirmwareConfig& c, std::ostringstream& o) {
  const auto& e = c.executive;
  o << "executive.top_priority = " << e.top_priority << " (SCHED_FIFO)\n"
    << "executive.allow_non_rt = " << (e.allow_non_rt ? "true" : "false") << "\n"
    << "executive.audit_log = " << (e.audit_log ? "true" : "false") << "\n"
    << "executive.global_worker_cpu = " << e.global_worker_cpu << "\n"
    << "executive.watermark_lag_s = " << e.watermark_lag_s << " s\n"
    << "executive.watchdog_max_misses = " << e.watchdog_max_misses
    << " deadline misses per watchdog interval\n"
    << "executive.stop_timeout_s = " << e.stop_timeout_s << " s\n";
  for (const TaskConfig& t : c.tasks) {
    o << "tasks." << t.name << ".period_s = " << t.period_s << " s\n"
      << "tasks." << t.name << ".deadline_s = " << (t.deadline_s > 0 ? t.deadline_s : t.period_s)
      << " s\n"
      << "tasks." << t.name << ".budget_s = "
      << (t.budget_s > 0 ? t.budget_s : (t.deadline_s > 0 ? t.deadline_s : t.period_s)) << " s\n"
      << "tasks." << t.name << ".cpu = " << t.cpu << "\n"
      << "tasks." << t.name << ".modelled_cost_s = " << t.modelled_cost_s << " s\n";
  }
}

void describe_inputs(const FirmwareConfig& c, std::ostringstream& o) {
  const auto& p = c.pipeline;
  o << "lidar.model = \"" << hal::velodyne::model_info(p.lidar.model).name << "\"\n"
    << "lidar.sectors_per_revolution = " << p.lidar.sectors_per_revolution << "\n"
    << "lidar.scan_slots = " << p.lidar.scan_slots << "\n"
    << "lidar.scan_capacity_points = " << p.lidar.scan_capacity_points << " returns\n"
    << "lidar.min_range_m = " << p.lidar.min_range_m << " m\n"
    << "lidar.max_range_m = " << p.lidar.max_range_m << " m\n"
    << "lidar.timeout_s = " << s_of(p.lidar_timeout_ns) << " s\n"
    << "lidar.mount_x_m = " << p.map.mount.x << " m\n"
    << "lidar.mount_y_m = " << p.map.mount.y << " m\n"
    << "lidar.mount_z_m = " << p.map.mount.z << " m\n"
    << "lidar.mount_roll_rad = " << p.map.mount.roll << " rad\n"
    << "lidar.mount_pitch_rad = " << p.map.mount.pitch << " rad\n"
    << "lidar.mount_yaw_rad = " << p.map.mount.yaw << " rad\n"
    << "lidar.address = \"" << c.live.lidar_address << "\"\n"
    << "lidar.interface = \"" << c.live.lidar_interface << "\"\n"
    << "lidar.sensor_address = \"" << c.live.lidar_sensor_address << "\"\n"
    << "lidar.data_port = " << c.live.lidar_data_port << "\n"
    << "lidar.position_port = " << c.live.lidar_position_port << "\n"
    << "lidar.sensor_data_source_port = " << c.live.lidar_sensor_data_source_port << "\n"
    << "lidar.sensor_position_source_port = " << c.live.lidar_sensor_position_source_port << "\n"
    << "lidar.calibration = \"" << c.lidar_calibration_path << "\" ("
    << (c.lidar_calibration_table
            ? std::to_string(c.lidar_calibration_table->num_lasers) + " lasers, from the file"
            : std::string("the model's built-in table"))
    << ")\n"
    << "lidar.return_mode = \"" << return_mode_name(p.lidar.hdl64e_return_mode)
    << "\" (HDL-64E; the other models' packets say theirs)\n"
    << "ins.good_status_mask = " << p.gate.good_status_mask << " (bit n: INS status n)\n"
    << "ins.max_speed_mps = " << p.gate.max_speed_mps << " m/s\n"
    << "ins.max_position_sigma_m = " << p.gate.max_position_sigma_m << " m\n"
    << "ins.max_attitude_sigma_deg = " << p.gate.max_attitude_sigma_deg << " deg\n"
    << "ins.history_capacity = " << p.map.poses.capacity << " poses\n"
    << "ins.max_gap_s = " << s_of(p.map.poses.max_gap_ns) << " s\n"
    << "ins.device = \"" << c.live.ins_device << "\"\n"
    << "ins.baud = " << c.live.ins_baud << " bit/s\n"
    << "ins.source = \"" << c.live.ins_source << "\"\n"
    << "ins.can_interface = \"" << c.live.ins_can_interface << "\"\n"
    << "map.chunk_points = " << p.map.chunk_points << " returns\n"
    << "map.pose_wait_s = " << s_of(p.map.pose_wait_ns) << " s\n"
    << "clock.leap_seconds = " << p.lidar.leap_seconds << " s\n"
    << "replay.max_bytes = " << c.replay_max_bytes << " B\n";
  const auto role = [&o](const char* name, const GpioRoleRef& r) {
    o << "gpio." << name << "_chip = \"" << r.chip << "\"\n"
      << "gpio." << name << "_line = \"" << r.line << "\"" << (r.used() ? "" : " (not used)")
      << "\n";
  };
  role("heartbeat", c.gpio.heartbeat);
  o << "gpio.heartbeat_toggle_s = " << c.gpio.heartbeat_toggle_s << " s\n";
  role("map_valid", c.gpio.map_valid);
  role("inhibit", c.gpio.inhibit);
  o << "gpio.inhibit_active_low = " << (c.gpio.inhibit_active_low ? "true" : "false") << "\n";
  role("pps", c.gpio.pps);
}

void describe_maps(const FirmwareConfig& c, std::ostringstream& o) {
  const auto& p = c.pipeline;
  const auto& t = p.map.terrain;
  o << "terrain_map.cells_x = " << t.cells_x << " cells\n"
    << "terrain_map.cells_y = " << t.cells_y << " cells\n"
    << "terrain_map.resolution_m = " << t.resolution_m << " m\n"
    << "terrain_map.block_cells = " << t.block_cells << " cells\n"
    << "terrain_map.min_height_m = " << t.min_height_m << " m\n"
    << "terrain_map.max_height_m = " << t.max_height_m << " m\n"
    << "terrain_map.min_range_m = " << t.min_range_m << " m\n"
    << "terrain_map.max_range_m = " << t.max_range_m << " m\n"
    << "global_tiles.terrain_tile_cells = " << p.global.terrain.tile_cells << " cells\n"
    << "global_tiles.terrain_pool_tiles = " << p.global.terrain.pool_tiles << " tiles\n"
    << "global_tiles.terrain_max_tiles = " << p.global.terrain.max_tiles << " tiles\n"
    << "global_tiles.terrain_memory_budget_mib = " << p.global.terrain.memory_budget_mib << " MiB\n"
    << "global_tiles.trav_tile_cells = " << p.global.trav.tile_cells << " cells\n"
    << "global_tiles.trav_pool_tiles = " << p.global.trav.pool_tiles << " tiles\n"
    << "global_tiles.trav_max_tiles = " << p.global.trav.max_tiles << " tiles\n"
    << "global_tiles.trav_memory_budget_mib = " << p.global.trav.memory_budget_mib << " MiB\n"
    << "global_tiles.checkpoint_period_s = " << s_of(p.global.checkpoint_period_ns) << " s\n"
    << "traversability.dz_max_m = " << p.map.trav.dz_max_m << " m\n"
    << "traversability.confidence = " << p.map.trav.confidence << "\n"
    << "traversability.p_max = " << p.map.trav.p_max << "\n";
}

}  // namespace

std::string describe(const FirmwareConfig& c) {
  std::ostringstream o;
  describe_tasks(c, o);
  describe_inputs(c, o);
  describe_maps(c, o);
  return o.str();
}

}  // namespace terrastat::config
