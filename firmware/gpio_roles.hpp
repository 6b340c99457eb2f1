#pragma once
// terrastatd's GPIO roles ([gpio], config/firmware_config.hpp), each a chip and a line name
// through hal/gpio (libgpiod 1.6); every role is optional (unset: not used).
//
//   heartbeat  output  toggled by the monitor every heartbeat_toggle_s, but only while no
//                      task is late (sched TaskWatch) and no deadline was missed since the
//                      previous toggle: an external watchdog sees the whole executive alive.
//   map_valid  output  active while the cost output's status says `valid` (cost task).
//   inhibit    input   both edges with kernel stamps, read by the monitor every period; the
//                      level is one atomic word the cost task reads, so the next status frame
//                      says `inhibited` and no cells go out (within one CAN cycle plus one
//                      monitor period of the edge).
//   pps        input   rising edges; the INS task reads them into the GPS <-> host time base
//                      (hal/ins GpsHostClock::observe_pps, via LiveInsSource).
//
// open() is start-up: the chips opened, the lines requested, outputs in their safe state
// (inactive: heartbeat low, map not valid), the inhibit line's present level read. After
// that every call is one or a few non-blocking ioctl/read system calls, bounded
// (kMaxEventsPerPoll), allocation-free; failures are counted per cause, never thrown.
// Thread roles: monitor_tick() and inhibit edges on the monitor; set_map_valid() on the
// cost task; pps() is the INS task's. inhibited() may be read from any thread (acquire).
#include <atomic>
#include <cstdint>
#include <string>

#include "config/firmware_config.hpp"
#include "core/common/time.hpp"
#include "hal/gpio/gpio_chip.hpp"
#include "hal/gpio/gpio_line.hpp"

namespace terrastat::firmware {

struct GpioRoleCounters {
  std::uint64_t heartbeat_toggles = 0;
  std::uint64_t heartbeat_withheld = 0;  // toggles due while a task was late or missed
  std::uint64_t inhibit_edges = 0;
  std::uint64_t inhibit_asserted = 0;  // inactive -> active transitions seen
  std::uint64_t map_valid_changes = 0;
  std::uint64_t write_errors = 0;  // a set() the kernel refused
  std::uint64_t read_errors = 0;   // an event read the kernel refused
};

class GpioRoles {
 public:
  static constexpr int kMaxEventsPerPoll = 16;

  // False with the reason (naming the gpio.* key, the chip and the line) in *error.
  bool open(const config::GpioRolesConfig& c, std::string* error);

  // Monitor, every period: inhibit edges read; the heartbeat toggled when due and healthy
  // (no task late now, deadline misses unchanged since the last toggle).
  void monitor_tick(TimeNs now_mono_ns, std::uint32_t late_tasks,
                    std::uint64_t total_misses) noexcept;
  // Cost task: the map-valid line follows the output state (a system call on change only).
  void set_map_valid(bool valid) noexcept;
  // Shutdown: outputs back to their safe state.
  void safe_state() noexcept;

  [[nodiscard]] bool inhibited() const noexcept { return inhibit_.load(std::memory_order_acquire); }
  // Kernel stamp (CLOCK_MONOTONIC) of the last inhibit edge, 0 if none.
  [[nodiscard]] TimeNs last_inhibit_edge_ns() const noexcept {
    return inhibit_edge_ns_.load(std::memory_order_relaxed);
  }
  // The PPS line (requested for rising edges) or null when not used: the INS task's.
  hal::GpioInput* pps() noexcept { return pps_.is_requested() ? &pps_ : nullptr; }
  [[nodiscard]] bool any() const noexcept {
    return heartbeat_.is_requested() || map_valid_.is_requested() || inhibit_line_.is_requested() ||
           pps_.is_requested();
  }
  [[nodiscard]] const GpioRoleCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::string describe() const;

 private:
  hal::GpioChip* chip_for(const std::string& id, std::string* error);

  static constexpr int kMaxChips = 4;  // one per role at most
  hal::GpioChip chips_[kMaxChips];
  std::string chip_ids_[kMaxChips];
  int chip_count_ = 0;
  hal::GpioOutput heartbeat_;
  hal::GpioOutput map_valid_;
  hal::GpioInput inhibit_line_;
  hal::GpioInput pps_;
  TimeNs toggle_ns_ = 0;
  TimeNs next_toggle_ns_ = 0;
  std::uint64_t misses_at_toggle_ = 0;
  bool beat_level_ = false;
  bool map_valid_level_ = false;
  std::atomic<bool> inhibit_{false};
  std::atomic<TimeNs> inhibit_edge_ns_{0};
  GpioRoleCounters counters_;
};

}  // namespace terrastat::firmware
