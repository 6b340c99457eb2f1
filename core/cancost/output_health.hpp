#pragma once
// What the firmware's health model tells the status frame. The firmware fills one of these
// each cycle (plain values, no ownership); the encoder turns it into OutputState and reason
// bits (core/cancost/wire/layout.hpp) and the status frame's counters.
#include <cstdint>

namespace terrastat::cancost {

enum class InsHealth : std::uint8_t { ok, stale, bad };

struct OutputHealth {
  InsHealth ins = InsHealth::bad;
  bool lidar_ok = false;              // false: no lidar data within its staleness limit
  bool time_synced = false;           // the GPS <-> host clock mapping holds
  bool map_valid = false;             // the map pipeline runs and its output may be used
  bool inhibit = true;                // the firmware asserts inhibit (start-up, shutdown, fault)
  std::uint32_t deadline_misses = 0;  // cumulative since start, over all tasks
  std::uint32_t overruns = 0;         // cumulative job budget overruns
};

// What the transmitter saw of the bus, cumulative since start (CostTransmitter fills it).
struct LinkReport {
  std::uint32_t bus_off_events = 0;
  std::uint32_t link_down_events = 0;
  std::uint32_t tx_refused = 0;  // frames refused with ENOBUFS (paced to a later job)
};

}  // namespace terrastat::cancost
