#pragma once
// The firmware's sections of terrastat.toml: [executive], [tasks.<name>], [lidar], [ins],
// [map], [clock], [replay]. Units in the key names (seconds _s, metres _m, radians _rad);
// absent keys keep the defaults below, which are docs/architecture.md's design intent.
// Parsed by the loader (config.cpp) through config/section_reader.hpp.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "pipeline/stages.hpp"

namespace terrastat::config {

struct TaskConfig {
  std::string_view name;
  double period_s = 0.0;
  double deadline_s = 0.0;       // 0: = period
  double budget_s = 0.0;         // 0: = deadline
  std::int32_t cpu = -1;         // -1: any
  double modelled_cost_s = 0.0;  // virtual clock: the job's modelled execution time
};

// The fixed task set, in this order (firmware/task_set.hpp binds entries to it). The
// monitor is sched's TaskClass::kMonitor, above every data task whatever the periods
// (firmware/task_entries.cpp), so its period is what the stuck-task check needs, not the
// shortest: a late task is reported within 5 ms, twenty times inside the cost output's
// 100 ms cycle that acts on it, and the heartbeat's 50 ms half period is 10 jobs. At 1 ms its
// wake-ups alone cost 3.4 % of a core on the build VM (docs/firmware.md, "On the executive").
inline constexpr std::size_t kTaskCount = 5;
using TaskSetConfig = std::array<TaskConfig, kTaskCount>;
inline constexpr TaskSetConfig kDefaultTaskSet = {{
    {"monitor", 0.005, 0.0, 0.0001, -1, 2e-6},
    {"lidar_rx", 0.001, 0.0, 0.0005, -1, 20e-6},
    {"ins_rx", 0.005, 0.0, 0.001, -1, 10e-6},
    {"map", 0.010, 0.0, 0.008, -1, 300e-6},
    {"cost_tx", 0.100, 0.0, 0.005, -1, 50e-6},
}};
// The map task's slot in a TaskSetConfig: the start-up checks size what waits for it (scan
// buffers) from its period. firmware/task_set.hpp's TaskId asserts the same order.
inline constexpr std::size_t kMapTaskIndex = 3;
static_assert(kDefaultTaskSet[kMapTaskIndex].name == "map");
// The monitor's: it toggles the heartbeat, so no toggle can come faster than its period.
inline constexpr std::size_t kMonitorTaskIndex = 0;
static_assert(kDefaultTaskSet[kMonitorTaskIndex].name == "monitor");

struct ExecutiveConfig {
  std::int32_t top_priority = 80;  // SCHED_FIFO priority of the highest task
  bool allow_non_rt = false;       // run (loudly) without SCHED_FIFO / mlockall
  bool audit_log = true;  // threaded runs: one timing audit log per boot in the output folder
  std::int32_t global_worker_cpu = -1;  // non-real-time global-map worker; -1: any
  double watermark_lag_s = 0.002;       // map job watermark = release − lag (data time)
  // systemd watchdog (firmware/watchdog_gate.hpp): deadline misses over all tasks allowed
  // in one ping interval (half of WatchdogSec) before the monitor withholds WATCHDOG=1.
  std::uint32_t watchdog_max_misses = 0;
  // [executive] stop_timeout_s (issue 12, the HIL bench): how long a stop waits for a task's
  // job to end before its thread is left behind and the run fails (exit 1, maps not saved);
  // the global-map worker gets the longer of this and 1 s.
  // 0.2 s on the ECU, where a longer job is stuck; an emulated guest ~50x slower runs a
  // healthy map job for seconds, so the bench VM raises it.
  double stop_timeout_s = 0.2;
};

// [lidar] address, interface, sensor_address, data_port, position_port: where the Velodyne
// sockets listen and whom they hear (hal/velodyne ReceiverConfig; docs/hardening.md). On
// the ECU: the ECU's address on the sensor's link, that link's interface, the sensor's
// address (factory 192.168.1.201) and its source ports (a Velodyne sends from 2368 and 8308,
// the ports it sends to). A datagram from any other source is dropped and counted.
struct LiveInputConfig {
  std::string lidar_address = "0.0.0.0";            // IPv4 receive (bind) address; 0.0.0.0 = any
  std::string lidar_interface;                      // SO_BINDTODEVICE; "" = any interface
  std::string lidar_sensor_address = "0.0.0.0";     // accepted IPv4 source; 0.0.0.0 = any
  std::uint32_t lidar_data_port = 2368;             // 1..65535
  std::uint32_t lidar_position_port = 8308;         // 1..65535, not the data port
  std::uint32_t lidar_sensor_data_source_port = 0;  // accepted source port; 0 = any
  std::uint32_t lidar_sensor_position_source_port = 0;  // accepted source port; 0 = any
  std::string ins_device = "/dev/ttyS1";                // NovAtel serial port
  std::uint32_t ins_baud = 460800;
  // [ins] transport: "serial" (ins_device at ins_baud) or "can" (NovAtel INSPVACMP +
  // INSPVASDCMP or NMEA 2000 127257 + 129025/129029 on a SocketCAN interface, hal/ins
  // ins_can.hpp), and that interface.
  std::string ins_source = "serial";
  std::string ins_can_interface = "can0";
};

// [gpio]: the GPIO roles (firmware/gpio_roles.hpp), each a chip (name, path, label or
// number, as hal::GpioChip::open takes it) and a line *name* on it; a role whose chip and
// line are both "" is not used (the default for every role).
struct GpioRoleRef {
  std::string chip;
  std::string line;
  [[nodiscard]] bool used() const noexcept { return !chip.empty() || !line.empty(); }
};

struct GpioRolesConfig {
  GpioRoleRef heartbeat;  // output: toggled by the monitor while every task meets its deadlines
  GpioRoleRef map_valid;  // output: active while the cost output's state is valid
  GpioRoleRef inhibit;    // input, edge events: active = operator stop (output inhibited)
  GpioRoleRef pps;        // input, rising edges: PPS into the GPS <-> host time base
  double heartbeat_toggle_s = 0.05;  // the heartbeat's half period (10 Hz square wave)
  bool inhibit_active_low = false;   // true: the inhibit line is active low
};

struct FirmwareConfig {
  ExecutiveConfig executive;
  TaskSetConfig tasks = kDefaultTaskSet;
  pipeline::PipelineConfig pipeline;  // lidar, ins gate, map stage; maps from the map sections
  LiveInputConfig live;
  std::uint64_t replay_max_bytes = std::uint64_t{1} << 31U;  // inputs held in memory

  GpioRolesConfig gpio;  // [gpio]

  // [lidar] calibration, return_mode (issue 10): the sensor's own table and, for the HDL-64E,
  // which echoes it sends. `calibration` is a VeloView db.xml or a ros-style YAML file
  // (hal/velodyne/calibration.hpp), relative to the configuration file's folder, loaded and
  // checked against `model` (laser count, validate()) when the configuration is; "" = the
  // model's built-in table (the HDL-64E has none: its file is required). `return_mode`:
  // "strongest" | "last" | "dual"; the HDL-64E's packets do not say it, the other models'
  // do (their byte wins, and the key is ignored for them).
  std::string lidar_calibration;       // as written in the file ("" = built-in)
  std::string lidar_calibration_path;  // resolved ("" = built-in)
  std::optional<hal::velodyne::Calibration> lidar_calibration_table;  // loaded and checked
  std::string lidar_return_mode = "strongest";
};

// The return-mode names of [lidar] return_mode; nullopt for anything else.
std::optional<hal::velodyne::ReturnMode> parse_return_mode(std::string_view name) noexcept;
std::string_view return_mode_name(hal::velodyne::ReturnMode mode) noexcept;

// The defaults above with the lidar mounted 1.8 m above the vehicle origin (the simulator's).
FirmwareConfig default_firmware_config();

// nullptr when usable, else what is wrong (after the map sections were copied in).
const char* check_config(const FirmwareConfig& c) noexcept;

// [lidar] scan_slots and scan_capacity_points against what the sensor can send
// (pipeline/scan_buffers.hpp): at spin_hz x sectors_per_revolution scans a second, the slots
// must hold map.pose_wait_s + executive.watermark_lag_s + tasks.map.period_s of scans plus
// two, and a buffer one scan at the model's peak packet rate. "" when they do, else the
// message with the figures (after check_config passed).
std::string check_scan_buffers(const FirmwareConfig& c);

// The [lidar] receive keys alone (part of check_config): both addresses dotted-quad IPv4,
// the ports in 1..65535 and distinct, the interface a valid Linux interface name (at most
// 15 bytes, no '/', ':' or white space; whether it exists is checked when the socket
// opens, on the machine that runs it). nullptr when usable, else "lidar.<key> ...".
const char* check_live_lidar(const LiveInputConfig& l) noexcept;
// The [ins] transport keys (part of check_config): source "serial" or "can", can_interface
// a valid Linux interface name (not empty; whether it exists is checked when the socket
// opens). nullptr when usable, else "ins.<key> ...".
const char* check_live_ins(const LiveInputConfig& l) noexcept;

// The [gpio] keys alone (part of check_config): each role's chip and line both set or both
// "", line names at most 31 bytes, no line used by two roles, the heartbeat's toggle in
// 1 ms .. 10 s. nullptr when usable, else "gpio.<key> ...".
const char* check_gpio(const GpioRolesConfig& g) noexcept;

// The IPv4 address in `text` (dotted quad, inet_pton's rules) in host byte order, or false.
bool parse_ipv4(const std::string& text, std::uint32_t& host_order) noexcept;

// Every resolved value with its unit, one `section.key = value unit` per line.
std::string describe(const FirmwareConfig& c);

}  // namespace terrastat::config
