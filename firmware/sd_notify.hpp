#pragma once
// systemd's readiness and watchdog protocol without libsystemd (sd_notify(3) is a small
// wire protocol: newline-separated "KEY=value" assignments in one datagram to the AF_UNIX
// socket named by $NOTIFY_SOCKET; a leading '@' names a socket in the abstract namespace).
// terrastatd sends READY=1 after "init complete", WATCHDOG=1 from the monitor task while
// every task is healthy (watchdog_gate.hpp), STOPPING=1 when shutdown begins, and STATUS=
// with a short health line alongside.
//
// open_from_environment() is start-up: it reads $NOTIFY_SOCKET, $WATCHDOG_USEC and
// $WATCHDOG_PID, creates the socket (non-blocking, close-on-exec) and prepares the
// destination address, so send() is one sendto(MSG_DONTWAIT | MSG_NOSIGNAL): no
// allocation, never blocks, no lock; a failure is counted by cause and never fatal (a
// service without a listener, or a full socket queue, must not stop the executive). Without
// $NOTIFY_SOCKET the notifier is off and send() does nothing.
//
// Thread role: open_from_environment() on the main thread before the tasks start; send()
// from any thread (the main thread for READY/STOPPING, the monitor for WATCHDOG), counters
// relaxed atomics (each exact, together not one instant).
#include <sys/socket.h>
#include <sys/un.h>

#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/time.hpp"

namespace terrastat::firmware {

struct NotifyCounts {
  std::uint64_t sent = 0;
  std::uint64_t queue_full = 0;   // EAGAIN: the listener's queue is full (message dropped)
  std::uint64_t no_listener = 0;  // ECONNREFUSED / ENOENT: nobody bound at the address
  std::uint64_t other_errors = 0;
};

class SdNotifier {
 public:
  SdNotifier() = default;
  ~SdNotifier();
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;
  SdNotifier(SdNotifier&&) = delete;
  SdNotifier& operator=(SdNotifier&&) = delete;

  // Reads the environment. Returns a warning (empty when none): a malformed variable is
  // reported and that part left off (the run goes on without it), never an error.
  std::string open_from_environment();
  // The same from explicit values (tests): socket_name as in $NOTIFY_SOCKET, watchdog_usec
  // as in $WATCHDOG_USEC (empty: none), watchdog_pid as in $WATCHDOG_PID (empty: any).
  std::string open(std::string_view socket_name, std::string_view watchdog_usec,
                   std::string_view watchdog_pid);

  [[nodiscard]] bool enabled() const noexcept { return fd_ >= 0; }
  // Watchdog pings are wanted every interval (half of $WATCHDOG_USEC); 0: no watchdog.
  [[nodiscard]] TimeNs watchdog_interval_ns() const noexcept { return watchdog_interval_ns_; }
  // One datagram; false when off or the send failed (counted).
  bool send(std::string_view message) noexcept;
  [[nodiscard]] NotifyCounts counts() const noexcept;

 private:
  int fd_ = -1;
  sockaddr_un addr_{};
  socklen_t addr_len_ = 0;
  TimeNs watchdog_interval_ns_ = 0;
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> queue_full_{0};
  std::atomic<std::uint64_t> no_listener_{0};
  std::atomic<std::uint64_t> other_errors_{0};
};

}  // namespace terrastat::firmware
