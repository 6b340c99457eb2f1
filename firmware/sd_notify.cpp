#include "firmware/sd_notify.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace terrastat::firmware {
namespace {

// A decimal number of at most 18 digits (no sign, no spaces), as systemd writes them.
bool parse_decimal(std::string_view s, std::uint64_t& out) {
  if (s.empty() || s.size() > 18) {
    return false;
  }
  out = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') {
      return false;
    }
    out = out * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return true;
}

std::string_view env(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? std::string_view{} : std::string_view(v);
}

// One hour: beyond any sensible WatchdogSec= (and far from overflowing nanoseconds).
constexpr std::uint64_t kMaxWatchdogUsec = 3'600'000'000ULL;

}  // namespace

SdNotifier::~SdNotifier() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

std::string SdNotifier::open_from_environment() {
  return open(env("NOTIFY_SOCKET"), env("WATCHDOG_USEC"), env("WATCHDOG_PID"));
}

std::string SdNotifier::open(std::string_view socket_name, std::string_view watchdog_usec,
                             std::string_view watchdog_pid) {
  if (socket_name.empty()) {
    return {};  // not started by systemd (or NotifyAccess=none): off, nothing to say
  }
  // '@': the abstract namespace, whose names start with a NUL byte and are not terminated
  // (the address length says where they end); '/': a path. Anything else (vsock:) is not
  // supported here.
  const bool abstract = socket_name.front() == '@';
  if (!abstract && socket_name.front() != '/') {
    return "NOTIFY_SOCKET '" + std::string(socket_name) +
           "' is neither a path nor '@abstract': sd_notify off";
  }
  if (socket_name.size() >= sizeof addr_.sun_path || socket_name.size() < 2) {
    return "NOTIFY_SOCKET is too long or empty for a unix socket address: sd_notify off";
  }
  addr_ = sockaddr_un{};
  addr_.sun_family = AF_UNIX;
  std::memcpy(addr_.sun_path, socket_name.data(), socket_name.size());
  if (abstract) {
    addr_.sun_path[0] = '\0';
  }
  addr_len_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + socket_name.size() +
                                     (abstract ? 0 : 1));
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) {
    return std::string("sd_notify socket: ") + std::strerror(errno) + ": sd_notify off";
  }
  if (watchdog_usec.empty()) {
    return {};
  }
  std::uint64_t pid = 0;
  if (!watchdog_pid.empty() &&
      (!parse_decimal(watchdog_pid, pid) || pid != static_cast<std::uint64_t>(::getpid()))) {
    return {};  // the watchdog is another process's (systemd's rule): no pings from here
  }
  std::uint64_t usec = 0;
  if (!parse_decimal(watchdog_usec, usec) || usec == 0 || usec > kMaxWatchdogUsec) {
    return "WATCHDOG_USEC '" + std::string(watchdog_usec) +
           "' is not a number of microseconds in 1..3600000000: no watchdog pings";
  }
  // Half the timeout, as sd_watchdog_enabled(3) advises: one late ping is not yet a restart.
  watchdog_interval_ns_ = static_cast<TimeNs>(usec) * 1000 / 2;
  return {};
}

bool SdNotifier::send(std::string_view message) noexcept {
  if (fd_ < 0) {
    return false;
  }
  const ssize_t n = ::sendto(fd_, message.data(), message.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&addr_), addr_len_);
  if (n == static_cast<ssize_t>(message.size())) {
    sent_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  const int e = n < 0 ? errno : EMSGSIZE;
  auto& counter = (e == EAGAIN || e == EWOULDBLOCK)    ? queue_full_
                  : (e == ECONNREFUSED || e == ENOENT) ? no_listener_
                                                       : other_errors_;
  counter.fetch_add(1, std::memory_order_relaxed);
  return false;
}

NotifyCounts SdNotifier::counts() const noexcept {
  NotifyCounts c;
  c.sent = sent_.load(std::memory_order_relaxed);
  c.queue_full = queue_full_.load(std::memory_order_relaxed);
  c.no_listener = no_listener_.load(std::memory_order_relaxed);
  c.other_errors = other_errors_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace terrastat::firmware
