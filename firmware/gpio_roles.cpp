#include "firmware/gpio_roles.hpp"

#include <cmath>
#include <sstream>

namespace terrastat::firmware {
namespace {

constexpr const char* kConsumer = "terrastatd";

std::string what(const char* role, const config::GpioRoleRef& r) {
  return std::string("gpio.") + role + " (chip '" + r.chip + "', line '" + r.line + "')";
}

std::string line_error(const char* role, const config::GpioRoleRef& r, hal::GpioStatus st,
                       const hal::GpioLine& line) {
  std::string s = what(role, r) + ": " + hal::to_string(st);
  if (st == hal::GpioStatus::busy) {
    s += std::string(" (held by '") + line.holder() + "')";
  }
  return s;
}

}  // namespace

hal::GpioChip* GpioRoles::chip_for(const std::string& id, std::string* error) {
  for (int i = 0; i < chip_count_; ++i) {
    if (chip_ids_[i] == id) {
      return &chips_[i];
    }
  }
  if (chip_count_ == kMaxChips) {
    *error = "gpio: more chips than roles";
    return nullptr;
  }
  const hal::GpioStatus st = chips_[chip_count_].open(id.c_str());
  if (st != hal::GpioStatus::ok) {
    *error = "gpio: chip '" + id + "': " + hal::to_string(st);
    return nullptr;
  }
  chip_ids_[chip_count_] = id;
  return &chips_[chip_count_++];
}

bool GpioRoles::open(const config::GpioRolesConfig& c, std::string* error) {
  const hal::GpioLineConfig out_cfg{.consumer = kConsumer};
  struct Output {
    const char* role;
    const config::GpioRoleRef& ref;
    hal::GpioOutput& line;
  };
  for (const Output& o : {Output{"heartbeat", c.heartbeat, heartbeat_},
                          Output{"map_valid", c.map_valid, map_valid_}}) {
    if (!o.ref.used()) {
      continue;
    }
    hal::GpioChip* chip = chip_for(o.ref.chip, error);
    if (chip == nullptr) {
      error->insert(0, what(o.role, o.ref) + ": ");
      return false;
    }
    // Safe state from the first instant: inactive (heartbeat low, map not valid).
    const hal::GpioStatus st = o.line.request(*chip, o.ref.line.c_str(), false, out_cfg);
    if (st != hal::GpioStatus::ok) {
      *error = line_error(o.role, o.ref, st, o.line);
      return false;
    }
  }
  if (c.inhibit.used()) {
    hal::GpioChip* chip = chip_for(c.inhibit.chip, error);
    if (chip == nullptr) {
      error->insert(0, what("inhibit", c.inhibit) + ": ");
      return false;
    }
    const hal::GpioLineConfig in_cfg{.consumer = kConsumer, .active_low = c.inhibit_active_low};
    const hal::GpioStatus st =
        inhibit_line_.request(*chip, c.inhibit.line.c_str(), hal::GpioEdge::both, in_cfg);
    bool level = false;
    if (st != hal::GpioStatus::ok || inhibit_line_.get(level) != hal::GpioStatus::ok) {
      *error = line_error("inhibit", c.inhibit, st, inhibit_line_);
      return false;
    }
    inhibit_.store(level, std::memory_order_release);  // asserted at start: inhibited at once
  }
  if (c.pps.used()) {
    hal::GpioChip* chip = chip_for(c.pps.chip, error);
    if (chip == nullptr) {
      error->insert(0, what("pps", c.pps) + ": ");
      return false;
    }
    const hal::GpioLineConfig in_cfg{.consumer = kConsumer};
    const hal::GpioStatus st =
        pps_.request(*chip, c.pps.line.c_str(), hal::GpioEdge::rising, in_cfg);
    if (st != hal::GpioStatus::ok) {
      *error = line_error("pps", c.pps, st, pps_);
      return false;
    }
  }
  toggle_ns_ = static_cast<TimeNs>(std::llround(c.heartbeat_toggle_s * 1e9));
  return true;
}

void GpioRoles::monitor_tick(TimeNs now_mono_ns, std::uint32_t late_tasks,
                             std::uint64_t total_misses) noexcept {
  if (inhibit_line_.is_requested()) {
    hal::GpioEdgeEvent ev;
    bool edge = false;
    for (int i = 0; i < kMaxEventsPerPoll; ++i) {  // bounded per period
      const hal::GpioStatus st = inhibit_line_.read_event(ev);
      if (st == hal::GpioStatus::no_event) {
        break;
      }
      if (st != hal::GpioStatus::ok) {
        ++counters_.read_errors;
        break;
      }
      ++counters_.inhibit_edges;
      inhibit_edge_ns_.store(ev.monotonic_ns, std::memory_order_relaxed);
      edge = true;
    }
    // The level after the edges decides (active-low applied by the kernel): an edge
    // whose pulse already ended leaves the line as it is now.
    bool level = false;
    if (edge && inhibit_line_.get(level) == hal::GpioStatus::ok) {
      if (level && !inhibit_.load(std::memory_order_relaxed)) {
        ++counters_.inhibit_asserted;
      }
      inhibit_.store(level, std::memory_order_release);
    } else if (edge) {
      ++counters_.read_errors;
    }
  }
  if (!heartbeat_.is_requested()) {
    return;
  }
  if (next_toggle_ns_ == 0) {
    next_toggle_ns_ = now_mono_ns + toggle_ns_;
    misses_at_toggle_ = total_misses;
    return;
  }
  if (now_mono_ns < next_toggle_ns_) {
    return;
  }
  next_toggle_ns_ += toggle_ns_;
  if (next_toggle_ns_ <= now_mono_ns) {  // the monitor itself fell behind: re-phase
    next_toggle_ns_ = now_mono_ns + toggle_ns_;
  }
  if (late_tasks != 0 || total_misses != misses_at_toggle_) {
    ++counters_.heartbeat_withheld;
    misses_at_toggle_ = total_misses;
    return;
  }
  beat_level_ = !beat_level_;
  if (heartbeat_.set(beat_level_) == hal::GpioStatus::ok) {
    ++counters_.heartbeat_toggles;
  } else {
    ++counters_.write_errors;
  }
}

void GpioRoles::set_map_valid(bool valid) noexcept {
  if (!map_valid_.is_requested() || valid == map_valid_level_) {
    return;
  }
  if (map_valid_.set(valid) == hal::GpioStatus::ok) {
    map_valid_level_ = valid;
    ++counters_.map_valid_changes;
  } else {
    ++counters_.write_errors;
  }
}

void GpioRoles::safe_state() noexcept {
  set_map_valid(false);
  if (heartbeat_.is_requested() && heartbeat_.set(false) != hal::GpioStatus::ok) {
    ++counters_.write_errors;
  }
}

std::string GpioRoles::describe() const {
  std::ostringstream o;
  o << "  gpio:   heartbeat " << counters_.heartbeat_toggles << " toggles, "
    << counters_.heartbeat_withheld << " withheld; inhibit " << counters_.inhibit_edges
    << " edges, " << counters_.inhibit_asserted << " asserted; map-valid "
    << counters_.map_valid_changes << " changes; " << counters_.write_errors << " write and "
    << counters_.read_errors << " read errors\n";
  return o.str();
}

}  // namespace terrastat::firmware
