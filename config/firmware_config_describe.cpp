// describe(): every resolved firmware value with its unit, for --print-config.
#include "config/firmware_config.hpp"

#include <sstream>

#include "hal/velodyne/model.hpp"

namespace terrastat::config {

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
    << "lidar.spin_hz = " << p.lidar.spin_hz << " Hz\n"
    << "lidar.scan_slots = " << p.lidar.scan_slots << "\n"
    << "lidar.scan_capacity_points = " << p.lidar.scan_capacity_points << " returns\n"
    << "lidar.min_range_m = " << p.lidar.min_range_m << " m\n"
    << "lidar.max_range_m = " << p.lidar.max_range_m << " m\n"
    << "lidar.timeout_s = " << to_seconds(p.lidar_timeout_ns) << " s\n"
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
    << "ins.max_gap_s = " << to_seconds(p.map.poses.max_gap_ns) << " s\n"
    << "ins.device = \"" << c.live.ins_device << "\"\n"
    << "ins.baud = " << c.live.ins_baud << " bit/s\n"
    << "ins.source = \"" << c.live.ins_source << "\"\n"
    << "ins.can_interface = \"" << c.live.ins_can_interface << "\"\n"
    << "map.chunk_points = " << p.map.chunk_points << " returns\n"
    << "map.pose_wait_s = " << to_seconds(p.map.pose_wait_ns) << " s\n"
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
    << "terrain_map.edge_zone_m = " << t.edge_zone_m << " m\n"
    << "terrain_map.edge_ground_m = " << t.edge_ground_m << " m\n"
    << "global_tiles.terrain_tile_cells = " << p.global.terrain.tile_cells << " cells\n"
    << "global_tiles.terrain_pool_tiles = " << p.global.terrain.pool_tiles << " tiles\n"
    << "global_tiles.terrain_max_tiles = " << p.global.terrain.max_tiles << " tiles\n"
    << "global_tiles.terrain_memory_budget_mib = " << p.global.terrain.memory_budget_mib << " MiB\n"
    << "global_tiles.trav_tile_cells = " << p.global.trav.tile_cells << " cells\n"
    << "global_tiles.trav_pool_tiles = " << p.global.trav.pool_tiles << " tiles\n"
    << "global_tiles.trav_max_tiles = " << p.global.trav.max_tiles << " tiles\n"
    << "global_tiles.trav_memory_budget_mib = " << p.global.trav.memory_budget_mib << " MiB\n"
    << "global_tiles.checkpoint_period_s = " << to_seconds(p.global.checkpoint_period_ns) << " s\n"
    << "traversability.dz_max_m = " << p.map.trav.dz_max_m << " m\n"
    << "traversability.confidence = " << p.map.trav.confidence << "\n"
    << "traversability.p_max = " << p.map.trav.p_max << "\n"
    << "traversability.claim_edge_faces = " << (p.map.trav.claim_edge_faces ? "true" : "false")
    << "\n";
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
