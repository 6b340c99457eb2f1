#pragma once
// A serial port (UART, USB-serial, pseudo-terminal) in raw mode for sensor streams such as
// the NovAtel INS logs.
//
//   terrastat::hal::serial::SerialPort port;
//   if (auto e = port.open({.device = "/dev/ttyS1", .baud = 460800}); e != SerialError::kNone)
//     ... report describe(e), port.last_errno() ...
//   std::array<std::byte, 4096> buf;         // size with read_size_for(baud, period)
//   auto r = port.read(buf);                 // never blocks; r.bytes may be 0
//   if (!r.ok()) ... r.error (kHangup: device gone, kReadFailed: errno in r.sys_errno)
//
// Configuration: raw (cfmakeraw: no echo, no line editing, no CR/LF translation, no signals),
// 8 data bits, no parity, 1 stop bit, no hardware or software flow control, receiver on,
// modem lines ignored (CLOCAL), VMIN = VTIME = 0, descriptor O_NONBLOCK | O_NOCTTY.
// open() and close() are initialisation calls; read(), write() and wait_readable() never
// allocate or throw and report every failure as a value. Not thread-safe: one owner.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/common/time.hpp"

namespace terrastat::hal::serial {

enum class SerialError : std::uint8_t {
  kNone = 0,
  kUnsupportedBaud,  // no termios constant for the requested rate
  kOpenFailed,       // open(2) failed (errno in last_errno())
  kNotATerminal,     // the device is not a tty
  kConfigFailed,     // tcgetattr/tcsetattr failed, or the settings did not stick
  kNotOpen,
  kReadFailed,  // read(2) error other than EAGAIN/EINTR
  kWriteFailed,
  kHangup,  // the other end went away (EIO, or POLLHUP without data)
};

std::string_view describe(SerialError e) noexcept;

struct SerialConfig {
  std::string device;
  std::uint32_t baud = 115200;
};

struct IoResult {
  std::size_t bytes = 0;
  SerialError error = SerialError::kNone;
  int sys_errno = 0;
  [[nodiscard]] bool ok() const noexcept { return error == SerialError::kNone; }
};

struct SerialStats {
  std::uint64_t bytes_read = 0;
  std::uint64_t reads = 0;
  std::uint64_t empty_reads = 0;  // nothing was waiting (EAGAIN)
  std::uint64_t full_reads = 0;   // the buffer filled up: read more often or with more room
  std::uint64_t read_errors = 0;
  std::uint64_t bytes_written = 0;
  std::uint64_t write_errors = 0;
};

// True if `baud` is one of the rates termios supports on this platform.
bool baud_supported(std::uint32_t baud) noexcept;

// Bytes a read every `period_ns` must accept so that a full-rate stream at `baud` (8N1:
// 10 bits per byte) never fills the buffer: twice one period's worth, at least 64.
std::size_t read_size_for(std::uint32_t baud, TimeNs period_ns) noexcept;

class SerialPort {
 public:
  SerialPort() noexcept = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;

  SerialError open(const SerialConfig& config) noexcept;
  void close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }

  // Whatever is waiting, up to buf.size() bytes; 0 bytes and kNone when nothing is.
  IoResult read(std::span<std::byte> buf) noexcept;
  // Writes what the driver accepts now (may be fewer bytes than given).
  IoResult write(std::span<const std::byte> data) noexcept;
  // Waits up to timeout_ms for data (for a dedicated reader thread, not a periodic task).
  // Returns kNone with bytes = 1 when readable, bytes = 0 on timeout.
  IoResult wait_readable(int timeout_ms) noexcept;
  // Discards bytes received but not read (e.g. after a configuration change).
  SerialError flush_input() noexcept;

  [[nodiscard]] int fd() const noexcept { return fd_; }
  [[nodiscard]] int last_errno() const noexcept { return last_errno_; }
  [[nodiscard]] std::uint32_t baud() const noexcept { return baud_; }
  [[nodiscard]] const SerialStats& stats() const noexcept { return stats_; }

 private:
  SerialError configure(std::uint32_t baud) noexcept;

  int fd_ = -1;
  int last_errno_ = 0;
  std::uint32_t baud_ = 0;
  SerialStats stats_;
};

}  // namespace terrastat::hal::serial
