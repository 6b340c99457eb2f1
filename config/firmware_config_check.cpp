// check_config and its per-section parts: what a loaded firmware configuration must
// satisfy before terrastatd starts anything (config/firmware_config.hpp).
#include "config/firmware_config.hpp"

#include <arpa/inet.h>
#include <net/if.h>

#include <array>
#include <cmath>
#include <sstream>

#include "hal/velodyne/model.hpp"
#include "pipeline/scan_buffers.hpp"

namespace terrastat::config {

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
  // The monitor toggles the heartbeat from its jobs and re-phases when it falls behind
  // (firmware/gpio_roles.cpp): a shorter half period would silently come out at the
  // monitor's period instead.
  if (c.gpio.heartbeat_toggle_s < c.tasks[kMonitorTaskIndex].period_s) {
    return "gpio.heartbeat_toggle_s must be at least tasks.monitor.period_s (the monitor "
           "toggles it from its jobs)";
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

std::string check_scan_buffers(const FirmwareConfig& c) {
  const pipeline::LidarStageConfig& l = c.pipeline.lidar;
  const double map_period_s = c.tasks[kMapTaskIndex].period_s;
  const TimeNs hold_ns =
      c.pipeline.map.pose_wait_ns +
      static_cast<TimeNs>(std::llround((c.executive.watermark_lag_s + map_period_s) * 1e9));
  const pipeline::ScanBufferNeed need = pipeline::scan_buffer_need(l, hold_ns);
  std::ostringstream o;
  if (l.scan_slots < need.slots) {
    o << "lidar.scan_slots = " << l.scan_slots << " is too few: at " << need.scans_per_s
      << " scans/s (spin_hz " << l.spin_hz << " x " << l.sectors_per_revolution
      << " sectors) a scan can wait " << need.hold_s
      << " s (map.pose_wait_s + executive.watermark_lag_s + tasks.map.period_s), so " << need.slots
      << " buffers are needed (the waiting scans, the one filling, the one held)";
  } else if (l.scan_capacity_points < need.points) {
    o << "lidar.scan_capacity_points = " << l.scan_capacity_points
      << " is too small: one scan of the " << hal::velodyne::model_info(l.model).name
      << " at its peak packet rate ("
      << (l.model == hal::velodyne::Model::kHdl64e ? "return_mode as configured"
                                                   : "dual return, which its packets may switch to")
      << ") and " << need.scans_per_s << " scans/s holds up to " << need.points << " returns";
  }
  return o.str();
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

}  // namespace terrastat::config
