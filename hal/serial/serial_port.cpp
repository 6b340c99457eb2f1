#include "hal/serial/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <utility>

namespace terrastat::hal::serial {
namespace {

struct BaudEntry {
  std::uint32_t rate;
  speed_t constant;
};

constexpr std::array<BaudEntry, 23> kBauds{{
    {50, B50},         {75, B75},           {110, B110},         {134, B134},
    {150, B150},       {200, B200},         {300, B300},         {600, B600},
    {1200, B1200},     {1800, B1800},       {2400, B2400},       {4800, B4800},
    {9600, B9600},     {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200}, {230400, B230400},   {460800, B460800},   {500000, B500000},
    {921600, B921600}, {1000000, B1000000}, {2000000, B2000000},
}};

bool baud_constant(std::uint32_t baud, speed_t& out) {
  for (const auto& e : kBauds) {
    if (e.rate == baud) {
      out = e.constant;
      return true;
    }
  }
  return false;
}

}  // namespace

std::string_view describe(SerialError e) noexcept {
  switch (e) {
    case SerialError::kNone:
      return "ok";
    case SerialError::kUnsupportedBaud:
      return "unsupported baud rate";
    case SerialError::kOpenFailed:
      return "cannot open device";
    case SerialError::kNotATerminal:
      return "device is not a terminal";
    case SerialError::kConfigFailed:
      return "cannot configure terminal";
    case SerialError::kNotOpen:
      return "port not open";
    case SerialError::kReadFailed:
      return "read failed";
    case SerialError::kWriteFailed:
      return "write failed";
    case SerialError::kHangup:
      return "device hung up";
  }
  return "?";
}

bool baud_supported(std::uint32_t baud) noexcept {
  speed_t s{};
  return baud_constant(baud, s);
}

std::size_t read_size_for(std::uint32_t baud, TimeNs period_ns) noexcept {
  const auto bytes_per_s = static_cast<std::uint64_t>(baud) / 10U;
  const auto ns = static_cast<std::uint64_t>(std::max<TimeNs>(period_ns, 0));
  const auto per_period = (bytes_per_s * ns + kNsPerS - 1) / kNsPerS;  // rounded up
  return std::max<std::size_t>(64, static_cast<std::size_t>(2 * per_period));
}

SerialPort::~SerialPort() { close(); }

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      last_errno_(other.last_errno_),
      baud_(other.baud_),
      stats_(other.stats_) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    last_errno_ = other.last_errno_;
    baud_ = other.baud_;
    stats_ = other.stats_;
  }
  return *this;
}

SerialError SerialPort::open(const SerialConfig& config) noexcept {
  close();
  if (!baud_supported(config.baud)) {
    return SerialError::kUnsupportedBaud;
  }
  fd_ = ::open(config.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    last_errno_ = errno;
    return SerialError::kOpenFailed;
  }
  if (::isatty(fd_) == 0) {
    last_errno_ = errno;
    close();
    return SerialError::kNotATerminal;
  }
  const SerialError e = configure(config.baud);
  if (e != SerialError::kNone) {
    close();
    return e;
  }
  baud_ = config.baud;
  return flush_input();
}

SerialError SerialPort::configure(std::uint32_t baud) noexcept {
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) {
    last_errno_ = errno;
    return SerialError::kConfigFailed;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CREAD | CLOCAL;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  speed_t speed{};
  baud_constant(baud, speed);
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
      ::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    last_errno_ = errno;
    return SerialError::kConfigFailed;
  }
  // tcsetattr succeeds if any one change took; read back to be sure all did.
  termios check{};
  if (::tcgetattr(fd_, &check) != 0 || ::cfgetispeed(&check) != speed ||
      (check.c_lflag & static_cast<tcflag_t>(ICANON | ECHO)) != 0 ||
      (check.c_cflag & CSIZE) != CS8) {
    last_errno_ = errno;
    return SerialError::kConfigFailed;
  }
  return SerialError::kNone;
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

SerialError SerialPort::flush_input() noexcept {
  if (fd_ < 0) {
    return SerialError::kNotOpen;
  }
  if (::tcflush(fd_, TCIFLUSH) != 0) {
    last_errno_ = errno;
    return SerialError::kConfigFailed;
  }
  return SerialError::kNone;
}

IoResult SerialPort::read(std::span<std::byte> buf) noexcept {
  if (fd_ < 0) {
    return {0, SerialError::kNotOpen, 0};
  }
  ++stats_.reads;
  // EINTR is retried a bounded number of times; a signal storm becomes an empty read.
  for (int attempt = 0; attempt < 4; ++attempt) {
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n > 0) {
      const auto got = static_cast<std::size_t>(n);
      stats_.bytes_read += got;
      stats_.full_reads += got == buf.size() ? 1U : 0U;
      return {got, SerialError::kNone, 0};
    }
    if (n == 0) {
      // With VMIN = VTIME = 0, 0 means "no data" or "hung up" (a pty whose master closed);
      // only poll can tell them apart.
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 0) == 1 && (p.revents & POLLHUP) != 0) {
        ++stats_.read_errors;
        last_errno_ = EIO;
        return {0, SerialError::kHangup, EIO};
      }
      ++stats_.empty_reads;
      return {0, SerialError::kNone, 0};
    }
    const int err = errno;
    if (err == EAGAIN || err == EWOULDBLOCK) {
      ++stats_.empty_reads;
      return {0, SerialError::kNone, 0};
    }
    if (err != EINTR) {
      ++stats_.read_errors;
      last_errno_ = err;
      return {0, err == EIO ? SerialError::kHangup : SerialError::kReadFailed, err};
    }
  }
  ++stats_.empty_reads;
  return {0, SerialError::kNone, 0};
}

IoResult SerialPort::write(std::span<const std::byte> data) noexcept {
  if (fd_ < 0) {
    return {0, SerialError::kNotOpen, 0};
  }
  const ssize_t n = ::write(fd_, data.data(), data.size());
  if (n >= 0) {
    stats_.bytes_written += static_cast<std::size_t>(n);
    return {static_cast<std::size_t>(n), SerialError::kNone, 0};
  }
  const int err = errno;
  if (err == EAGAIN || err == EWOULDBLOCK || err == EINTR) {
    return {0, SerialError::kNone, 0};
  }
  ++stats_.write_errors;
  last_errno_ = err;
  return {0, err == EIO ? SerialError::kHangup : SerialError::kWriteFailed, err};
}

IoResult SerialPort::wait_readable(int timeout_ms) noexcept {
  if (fd_ < 0) {
    return {0, SerialError::kNotOpen, 0};
  }
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) {
    const int err = errno;
    return {0, err == EINTR ? SerialError::kNone : SerialError::kReadFailed, err};
  }
  if (r == 0) {
    return {0, SerialError::kNone, 0};
  }
  if ((p.revents & POLLIN) != 0) {
    return {1, SerialError::kNone, 0};
  }
  return {0, SerialError::kHangup, 0};  // POLLHUP / POLLERR without data
}

}  // namespace terrastat::hal::serial
