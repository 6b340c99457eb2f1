#pragma once
// A bus recorder: every frame a CAN_RAW socket sees on one interface, written as candump -L
// lines (hal/can/candump_log.hpp, the format can-decode and the HIL rig read) into a file
// descriptor. It stands in for can-utils' `candump -L` where there is none (the arm64 bench
// guest, an ECU image).
//
// Clock: each line's stamp is the kernel's receive time of the frame (SO_TIMESTAMPNS),
// CLOCK_REALTIME, printed to the microsecond as candump does. A frame the kernel attached no
// stamp to gets the time it was read (CLOCK_REALTIME too) and is counted as unstamped. The
// stamps follow a step of the realtime clock (the log is on the wall clock, like candump's).
//
// Output: whole lines only, one write(2) per batch of at most kRecordBatch frames (whatever
// was queued when the socket woke us), so a reader tailing the file sees each batch as soon
// as the kernel delivered it and never a torn line from us. A failed write ends the run;
// on a regular file the file is cut back to its last whole line first (ftruncate).
//
// Not real-time: one thread, blocks in poll(2) until a frame or the stop descriptor (a
// signalfd) is readable. No allocation after open(). Errors are values and counted.
#include <cstddef>
#include <cstdint>

#include "hal/can/candump_log.hpp"
#include "hal/can/socketcan.hpp"

namespace terrastat::cli {

inline constexpr std::size_t kRecordBatch = 64;

// Per cause, everything the recorder saw.
struct CanRecordCounters {
  std::uint64_t frames = 0;        // written as lines
  std::uint64_t bytes = 0;         // of lines written
  std::uint64_t unstamped = 0;     // no kernel stamp: stamped with the read time
  std::uint64_t error_frames = 0;  // CAN error frames: counted, not written (no -L id for them)
  std::uint64_t link_down = 0;     // reads that said ENETDOWN; recording goes on after it
  std::uint64_t malformed = 0;     // reads of a size that is no CAN frame
  std::uint64_t read_errors = 0;   // any other failed read
  std::uint64_t write_errors = 0;  // failed writes of the output (the run ends at the first)
  // SO_RXQ_OVFL: frames the kernel dropped, queue full. It attaches the socket's running
  // total to each frame queued after a drop (nothing while none was dropped): this is the
  // total as of the newest frame read, so a drop after the last frame goes unseen.
  std::uint32_t dropped = 0;
};

enum class RecordEnd : std::uint8_t {
  stopped,         // the stop descriptor became readable; what was queued is written
  frame_limit,     // max_frames written
  write_failed,    // the output refused a write (errno in last_errno())
  interface_gone,  // the interface was removed (ENODEV): the socket is unbound
  read_failed,     // poll(2) itself failed
};

const char* to_string(RecordEnd e) noexcept;

class CanRecorder {
 public:
  // Opens ifname for every frame (FD frames too where the interface's MTU allows, else
  // classic), timestamps and the drop count on, error frames on (counted), the receive
  // queue raised to receive_buffer_bytes (0: the kernel's default). Initialisation only.
  hal::CanOpenStatus open(const char* ifname, int receive_buffer_bytes) noexcept;

  // Records into out_fd until stop_fd is readable, max_frames are written (0: no limit), or
  // an error ends it. Blocks. On `stopped`, the frames queued at that moment are written
  // first (at most the receive queue's worth).
  RecordEnd run(int out_fd, int stop_fd, std::uint64_t max_frames) noexcept;

  [[nodiscard]] const CanRecordCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const hal::CanSocket& socket() const noexcept { return socket_; }
  [[nodiscard]] int last_errno() const noexcept { return last_errno_; }

 private:
  struct Batch {
    std::size_t lines = 0;  // formatted into buffer_
    std::size_t bytes = 0;
    bool drained = false;  // the socket said would-block: nothing more queued
  };
  // Reads at most kRecordBatch frames, at most `limit` of them lines (false: the interface
  // is gone).
  bool read_batch(std::size_t limit, Batch& b) noexcept;
  bool write_out(int out_fd, std::size_t bytes) noexcept;

  hal::CanSocket socket_;
  char ifname_[16] = {};
  CanRecordCounters counters_{};
  int last_errno_ = 0;
  std::int64_t out_committed_ = -1;  // offset after the last whole line (regular files)
  char buffer_[kRecordBatch * hal::kCandumpLineMax] = {};
};

}  // namespace terrastat::cli
