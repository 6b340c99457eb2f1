#pragma once
// The replay's sources: a capture and an INS stream held in memory (hal/replay), handed
// to the pipeline up to the job's data time through cursors, as if it had just arrived.
// Bounded by the inputs' size; no allocation, no I/O.
#include "firmware/input_source.hpp"
#include "hal/replay/replay_feed.hpp"

namespace terrastat::firmware {

// A datagram's capture time (pcap record, CLOCK_REALTIME of the capturing host) as GPS.
inline TimeNs capture_gps(const hal::replay::Datagram& d, int leap) noexcept {
  return pipeline::gps_from_realtime(pipeline::RealtimeNs{d.capture_realtime_ns}, leap).ns;
}

class ReplayLidarSource final : public LidarSource {
 public:
  ReplayLidarSource(const hal::replay::ReplayFeed& feed, int leap_seconds) noexcept
      : feed_(feed), leap_(leap_seconds) {}
  std::size_t poll(pipeline::GpsNs now, pipeline::Pipeline& p) noexcept override {
    const int leap = leap_;
    return cursor_.take_until(
        feed_.datagrams(), now.ns,
        [leap](const hal::replay::Datagram& d) { return capture_gps(d, leap); },
        [this, &p](const hal::replay::Datagram& d) {
          p.lidar_datagram(feed_.payload(d), pipeline::RealtimeNs{d.capture_realtime_ns});
        });
  }

 private:
  const hal::replay::ReplayFeed& feed_;
  int leap_;
  hal::replay::Cursor cursor_;
};

class ReplayInsSource final : public InsSource {
 public:
  explicit ReplayInsSource(const hal::replay::ReplayFeed& feed) noexcept : feed_(feed) {}
  std::size_t poll(pipeline::GpsNs now, pipeline::Pipeline& p) noexcept override {
    return cursor_.take_until(
        feed_.ins_frames(), now.ns, [](const hal::replay::InsFrameRef& f) { return f.t_gps_ns; },
        [this, &p](const hal::replay::InsFrameRef& f) { p.ins_bytes(feed_.ins_bytes(f)); });
  }

 private:
  const hal::replay::ReplayFeed& feed_;
  hal::replay::Cursor cursor_;
};

}  // namespace terrastat::firmware
