#pragma once
// Waiting for a spawned live command (decode --live, ins --serial) to be ready before the
// test sends it anything, by what the kernel shows rather than a fixed sleep: a fixed sleep
// loses the first packets or bytes when the machine is loaded (the exact-count checks then
// fail; seen with 300–400 ms sleeps at load 8 on 2 cores).
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace terrastat::test {

// True once a UDP socket is bound to `port` on this host (/proc/net/udp and udp6 list every
// bound UDP socket, connected or not, with its local port in hex). Datagrams sent after
// that are queued in the socket's buffer, so none is lost however late the reader starts.
inline bool udp_port_bound(std::uint16_t port) {
  char want[8];
  std::snprintf(want, sizeof want, ":%04X ", port);
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot;
      std::string local;
      fields >> slot >> local;
      if ((local + " ").find(want) != std::string::npos) {
        return true;
      }
    }
  }
  return false;
}

inline bool wait_udp_bound(std::uint16_t port, std::chrono::seconds timeout) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (!udp_port_bound(port)) {
    if (std::chrono::steady_clock::now() > give_up) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// True once another process has put the pty slave `path` in raw mode at `speed`, i.e.
// SerialPort::open has configured it. Its next step, in the same call, flushes the input
// queue (bytes from before the open are stale on a real UART), so the caller still waits
// `settle` after this: the flush is a few system calls later on the same thread, and the
// settle only has to cover that thread being preempted in between.
inline bool wait_tty_configured(const std::string& path, speed_t speed,
                                std::chrono::seconds timeout,
                                std::chrono::milliseconds settle = std::chrono::milliseconds(100)) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    return false;
  }
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  bool ready = false;
  while (!ready && std::chrono::steady_clock::now() < give_up) {
    termios t{};
    ready = ::tcgetattr(fd, &t) == 0 && (t.c_lflag & static_cast<tcflag_t>(ICANON)) == 0 &&
            ::cfgetispeed(&t) == speed;
    if (!ready) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  ::close(fd);
  if (ready) {
    std::this_thread::sleep_for(settle);
  }
  return ready;
}

}  // namespace terrastat::test
