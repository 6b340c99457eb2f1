#pragma once
// Groups decoded returns into revolutions (or azimuth sectors) in a fixed pool of scan
// buffers sized at initialisation. The decoder writes straight into the buffer being
// filled; only the returns of the one packet that straddles a boundary are copied, once,
// into the next buffer. Finished scans are handed over by slot index through a ScanSink
// (the firmware binds it to the executive's SPSC ring); the consumer hands the slot back
// with release(). Slot ownership moves through atomics: lock-free, no allocation after init.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/common/point.hpp"
#include "core/common/time.hpp"
#include "hal/velodyne/decoder.hpp"

namespace terrastat::hal::velodyne {

struct Scan {
  std::span<const LidarPoint> points;
  TimeNs t_first_ns = 0;
  TimeNs t_last_ns = 0;
  std::uint64_t sequence = 0;
  bool complete = false;          // started at a boundary (the first scan of a stream is not)
  std::uint64_t points_lost = 0;  // returns that did not fit into this buffer
};

// Where finished scans go. try_publish must not block; false = the consumer is behind.
class ScanSink {
 public:
  ScanSink() = default;
  ScanSink(const ScanSink&) = default;
  ScanSink& operator=(const ScanSink&) = default;
  ScanSink(ScanSink&&) = default;
  ScanSink& operator=(ScanSink&&) = default;
  virtual ~ScanSink() = default;
  virtual bool try_publish(std::uint32_t slot) noexcept = 0;
};

struct AssemblerCounters {
  std::uint64_t scans_published = 0;
  std::uint64_t scans_rejected = 0;  // sink full: scan dropped, slot reused
  std::uint64_t no_free_slot = 0;    // packets decoded into the scratch buffer and dropped
  std::uint64_t points_lost = 0;     // buffer capacity exceeded
  std::uint64_t points_copied = 0;   // straddling returns moved to the next buffer
};

// Thread safety: one producer thread calls init(), push() and flush(); one consumer thread
// calls scan(slot) and release(slot) for slots it received through the sink (the slot state's
// release/acquire pair hands the buffer over); counters() belongs to the producer.
class ScanAssembler {
 public:
  // slots >= 2, capacity >= one packet's returns; false on bad sizes or decoder not ready.
  bool init(PacketDecoder* decoder, ScanSink* sink, std::uint32_t slots, std::size_t capacity);

  // Real-time path: decode one data packet and publish the scan it completes, if any.
  void push(std::span<const std::uint8_t> packet, TimeNs packet_time_ns) noexcept;
  // Publishes the scan being filled (end of a capture).
  void flush() noexcept;

  // Consumer side: the scan in a published slot, valid until release(slot).
  [[nodiscard]] const Scan& scan(std::uint32_t slot) const noexcept { return slots_[slot].scan; }
  void release(std::uint32_t slot) noexcept;

  [[nodiscard]] const AssemblerCounters& counters() const noexcept { return counters_; }

 private:
  enum : std::uint8_t { kFree = 0, kFilling = 1, kPublished = 2 };
  struct Slot {
    std::unique_ptr<LidarPoint[]> storage;
    Scan scan;
    std::size_t size = 0;
    std::atomic<std::uint8_t> state{kFree};
  };

  bool acquire(bool complete) noexcept;
  void publish_current() noexcept;
  void note_times(Slot& s, std::size_t from, std::size_t to) noexcept;

  PacketDecoder* decoder_ = nullptr;
  ScanSink* sink_ = nullptr;
  std::vector<Slot> slots_;  // sized once in init(); Slot is not movable (atomic)
  std::uint32_t slot_count_ = 0;
  std::size_t capacity_ = 0;
  std::int64_t current_ = -1;
  std::uint64_t sequence_ = 0;
  std::array<LidarPoint, kMaxPointsPerPacket> scratch_{};
  AssemblerCounters counters_{};
};

}  // namespace terrastat::hal::velodyne
