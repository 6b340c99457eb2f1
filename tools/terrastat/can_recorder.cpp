#include "tools/terrastat/can_recorder.hpp"

#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>

namespace terrastat::cli {

const char* to_string(RecordEnd e) noexcept {
  switch (e) {
    case RecordEnd::stopped:
      return "stopped";
    case RecordEnd::frame_limit:
      return "frame limit reached";
    case RecordEnd::write_failed:
      return "write failed";
    case RecordEnd::interface_gone:
      return "interface removed";
    case RecordEnd::read_failed:
      return "poll failed";
  }
  return "?";
}

hal::CanOpenStatus CanRecorder::open(const char* ifname, int receive_buffer_bytes) noexcept {
  hal::CanSocketOptions o;
  o.fd = true;
  o.loopback = true;
  o.error_frames = true;
  o.timestamps = true;
  o.count_drops = true;
  o.receive_buffer_bytes = receive_buffer_bytes;
  hal::CanOpenStatus s = socket_.open(ifname, o);
  if (s == hal::CanOpenStatus::fd_not_supported) {  // a classic interface (MTU 16)
    o.fd = false;
    s = socket_.open(ifname, o);
  }
  if (s == hal::CanOpenStatus::ok) {
    std::strncpy(ifname_, ifname, sizeof ifname_ - 1);
  }
  return s;
}

bool CanRecorder::read_batch(std::size_t limit, Batch& b) noexcept {
  b = Batch{};
  for (std::size_t i = 0; i < kRecordBatch && b.lines < limit; ++i) {
    hal::CanFrame f;
    hal::CanRxMeta meta;
    const hal::CanIo r = socket_.receive(f, meta);
    if (meta.has_drops) {
      counters_.dropped = meta.drops_total;
    }
    if (r == hal::CanIo::would_block) {
      b.drained = true;
      break;
    }
    switch (r) {
      case hal::CanIo::ok:
        break;
      case hal::CanIo::error_frame:
        ++counters_.error_frames;
        continue;
      case hal::CanIo::malformed:
      case hal::CanIo::invalid_frame:
        ++counters_.malformed;
        continue;
      case hal::CanIo::link_down:
        ++counters_.link_down;  // the socket stays bound: frames come again once it is up
        continue;
      default:
        last_errno_ = socket_.last_errno();
        if (last_errno_ == ENODEV) {
          return false;
        }
        ++counters_.read_errors;
        continue;
    }
    TimeNs stamp = meta.kernel_rx_realtime_ns;
    if (stamp == 0) {
      timespec ts{};
      clock_gettime(CLOCK_REALTIME, &ts);
      stamp = static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
      ++counters_.unstamped;
    }
    b.bytes += hal::format_candump_line(stamp, ifname_, f, buffer_ + b.bytes);
    ++b.lines;
  }
  return true;
}

bool CanRecorder::write_out(int out_fd, std::size_t bytes) noexcept {
  std::size_t done = 0;
  while (done < bytes) {
    const ssize_t n = ::write(out_fd, buffer_ + done, bytes - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      last_errno_ = n < 0 ? errno : EIO;
      ++counters_.write_errors;
      if (out_committed_ >= 0) {
        (void)::ftruncate(out_fd, out_committed_);  // no partial line left behind
      }
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  if (out_committed_ >= 0) {
    out_committed_ += static_cast<std::int64_t>(bytes);
  }
  counters_.bytes += bytes;
  return true;
}

RecordEnd CanRecorder::run(int out_fd, int stop_fd, std::uint64_t max_frames) noexcept {
  struct stat st {};
  out_committed_ = -1;
  if (::fstat(out_fd, &st) == 0 && S_ISREG(st.st_mode)) {
    out_committed_ = ::lseek(out_fd, 0, SEEK_CUR);
  }
  // After the stop, what was queued is written; a bus that keeps the queue full is cut off
  // after this many batches (64 Mi frames at most), so the stop always ends the run.
  constexpr std::uint64_t kDrainBatches = 1U << 20U;
  std::uint64_t drain_left = 0;
  bool stopping = false;
  for (;;) {
    const std::uint64_t left = max_frames == 0 ? kRecordBatch : max_frames - counters_.frames;
    Batch b;
    const bool alive =
        read_batch(static_cast<std::size_t>(std::min<std::uint64_t>(left, kRecordBatch)), b);
    if (b.bytes > 0 && !write_out(out_fd, b.bytes)) {
      return RecordEnd::write_failed;
    }
    counters_.frames += b.lines;
    if (!alive) {
      return RecordEnd::interface_gone;
    }
    if (max_frames != 0 && counters_.frames >= max_frames) {
      return RecordEnd::frame_limit;
    }
    if (stopping && (b.drained || --drain_left == 0)) {
      return RecordEnd::stopped;
    }
    if (!b.drained) {
      continue;  // more is queued: read on before sleeping
    }
    pollfd p[2] = {{socket_.native_handle(), POLLIN, 0}, {stop_fd, POLLIN, 0}};
    const int n = ::poll(p, 2, -1);
    if (n < 0 && errno != EINTR) {
      last_errno_ = errno;
      return RecordEnd::read_failed;
    }
    if (n > 0 && (p[1].revents & POLLIN) != 0) {
      stopping = true;  // one more drain of the socket takes what was queued before it
      drain_left = kDrainBatches;
    }
  }
}

}  // namespace terrastat::cli
