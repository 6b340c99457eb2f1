#pragma once
// A replay's inputs, loaded whole at start-up (load() reads and allocates; nothing after
// it does): the UDP datagrams of a Velodyne capture with their capture times (the pcap
// record time: CLOCK_REALTIME of the capturing host, UTC) and a NovAtel binary/ASCII stream
// cut into frames with each frame's GPS time (the header's week and milliseconds). The
// lidar and INS tasks then take "everything up to time t" through cursors, as if it had
// just arrived from the sensor. One reader per cursor; the cursors are independent.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/common/time.hpp"

namespace terrastat::hal::replay {

struct Datagram {
  TimeNs capture_realtime_ns = 0;
  std::uint32_t offset = 0;  // into the payload bytes
  std::uint16_t size = 0;
  std::uint16_t dst_port = 0;
};

struct InsFrameRef {
  TimeNs t_gps_ns = 0;  // the frame's header time (arrival is modelled as this time)
  std::uint32_t begin = 0;
  std::uint32_t end = 0;
};

struct FeedCounters {
  std::uint64_t datagrams = 0;
  std::uint64_t ins_frames = 0;
  std::uint64_t ins_untimed = 0;  // frames without a usable header time: attached to the next
  std::uint64_t bytes = 0;
};

class ReplayFeed {
 public:
  // Reads both files; false with the reason in *error (unreadable, empty, above max_bytes).
  bool load(const std::string& pcap_path, const std::string& ins_path, std::size_t max_bytes,
            std::string* error);

  [[nodiscard]] std::span<const Datagram> datagrams() const noexcept { return datagrams_; }
  [[nodiscard]] std::span<const std::uint8_t> payload(const Datagram& d) const noexcept {
    return {payload_.data() + d.offset, d.size};
  }
  [[nodiscard]] std::span<const InsFrameRef> ins_frames() const noexcept { return ins_; }
  [[nodiscard]] std::span<const std::byte> ins_bytes(const InsFrameRef& f) const noexcept {
    return {ins_bytes_.data() + f.begin, f.end - f.begin};
  }
  [[nodiscard]] const FeedCounters& counters() const noexcept { return counters_; }
  // Earliest INS time and the first capture time (the replay's clock starts at their min).
  [[nodiscard]] TimeNs first_ins_gps_ns() const noexcept {
    return ins_.empty() ? 0 : ins_.front().t_gps_ns;
  }
  [[nodiscard]] TimeNs last_ins_gps_ns() const noexcept {
    return ins_.empty() ? 0 : ins_.back().t_gps_ns;
  }

 private:
  bool load_capture(const std::string& pcap_path, std::size_t max_bytes, std::string* error);
  bool load_ins(const std::string& ins_path, std::size_t max_bytes, std::string* error);

  std::vector<Datagram> datagrams_;
  std::vector<std::uint8_t> payload_;
  std::vector<InsFrameRef> ins_;
  std::vector<std::byte> ins_bytes_;
  FeedCounters counters_;
};

// "Everything up to t" over a time-sorted sequence: next index not yet handed out.
class Cursor {
 public:
  template <class Seq, class Time, class F>
  std::size_t take_until(const Seq& seq, TimeNs t, Time&& time_of, F&& f) noexcept {
    std::size_t n = 0;
    while (next_ < seq.size() && time_of(seq[next_]) <= t) {  // bounded by seq.size()
      f(seq[next_]);
      ++next_;
      ++n;
    }
    return n;
  }
  [[nodiscard]] std::size_t position() const noexcept { return next_; }

 private:
  std::size_t next_ = 0;
};

}  // namespace terrastat::hal::replay
