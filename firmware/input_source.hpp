#pragma once
// The seam between the sensors and the pipeline's receiving tasks: the lidar task and the
// INS task each hand "everything that has arrived by now" to the pipeline through one of
// these, once per job. A replay (replay_source.hpp: a capture and an INS stream held in
// memory, taken up to the job's data time) and a live run (live_source.hpp: the Velodyne
// UDP receiver and the INS serial port) implement them, so the pipeline and the task
// bodies are the same in both.
//
// Thread role: poll() is called by one task only (the lidar task for a LidarSource, the
// INS task for an InsSource). poll() never allocates, never blocks and is bounded per job;
// whatever it leaves waits for the next job. Opening (allocation, devices) is start-up.
#include <cstddef>
#include <optional>

#include "core/common/time.hpp"
#include "pipeline/clock_domains.hpp"
#include "pipeline/stages.hpp"

namespace terrastat::firmware {

class LidarSource {
 public:
  LidarSource() = default;
  LidarSource(const LidarSource&) = delete;
  LidarSource& operator=(const LidarSource&) = delete;
  LidarSource(LidarSource&&) = delete;
  LidarSource& operator=(LidarSource&&) = delete;
  virtual ~LidarSource() = default;
  // Datagrams that arrived by `now` (data time of the job's release) into the pipeline;
  // returns how many.
  virtual std::size_t poll(pipeline::GpsNs now, pipeline::Pipeline& p) noexcept = 0;
};

class InsSource {
 public:
  InsSource() = default;
  InsSource(const InsSource&) = delete;
  InsSource& operator=(const InsSource&) = delete;
  InsSource(InsSource&&) = delete;
  InsSource& operator=(InsSource&&) = delete;
  virtual ~InsSource() = default;
  // INS bytes that arrived by `now` into the pipeline; returns how many frames or reads.
  virtual std::size_t poll(pipeline::GpsNs now, pipeline::Pipeline& p) noexcept = 0;
  // The monotonic ↔ GPS mapping (gps − mono, ns) this source's clock evidence gives at
  // monotonic time `now`, if it has one. A replay has none: its mapping is fixed at start.
  [[nodiscard]] virtual std::optional<TimeNs> gps_minus_mono(pipeline::MonoNs now) const noexcept {
    (void)now;
    return std::nullopt;
  }
};

}  // namespace terrastat::firmware
