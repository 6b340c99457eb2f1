// Bytes through a real 8250 UART in the bench VM. QEMU connects the guest's second UART to
// a UDP socket on the host that sends to itself, so everything written comes back on the
// receive side after a round trip through the host (tools/benchvm/run.sh).
#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cerrno>
#include <cstdlib>
#include <string>
#include <vector>

#include "test/vm/vm_support.hpp"

using terrastat::test::vm::read_text;
using terrastat::test::vm::wait_readable;

namespace {

std::string uart_path() {
  const char* env = std::getenv("TERRASTAT_BENCHVM_UART_DEV");
  return env != nullptr ? env : "/dev/ttyS1";
}

int open_raw(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  INFO("open " << path << ": errno " << errno);
  REQUIRE(fd >= 0);
  termios t{};
  REQUIRE(::tcgetattr(fd, &t) == 0);
  ::cfmakeraw(&t);
  REQUIRE(::cfsetspeed(&t, B115200) == 0);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
  REQUIRE(::tcsetattr(fd, TCSANOW, &t) == 0);
  REQUIRE(::tcflush(fd, TCIOFLUSH) == 0);
  return fd;
}

// Reads until `want` bytes arrived or nothing came for a second.
std::vector<unsigned char> read_n(int fd, std::size_t want) {
  std::vector<unsigned char> got;
  std::array<unsigned char, 256> buf{};
  while (got.size() < want && wait_readable(fd, 1000)) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n > 0) {
      got.insert(got.end(), buf.begin(), buf.begin() + n);
    } else if (n < 0 && errno != EAGAIN) {
      break;
    }
  }
  return got;
}

}  // namespace

TEST_CASE("the second UART is a real 8250 port", "[vm][uart]") {
  const std::string info = read_text("/proc/tty/driver/serial");
  INFO(info);
  CHECK(info.find("1: uart:16550A") != std::string::npos);
}

TEST_CASE("every byte value goes out and comes back unchanged in raw mode", "[vm][uart]") {
  const int fd = open_raw(uart_path());
  std::vector<unsigned char> sent;
  for (int round = 0; round < 4; ++round) {
    for (int b = 0; b < 256; ++b) {
      sent.push_back(static_cast<unsigned char>(b));
    }
  }
  // Chunks of 64 bytes, each read back before the next: the UDP loop carries one datagram
  // per byte and would drop bytes past its socket buffer (a few hundred datagrams).
  std::vector<unsigned char> got;
  for (std::size_t off = 0; off < sent.size(); off += 64) {
    std::size_t done = 0;
    int stalls = 0;
    while (done < 64 && stalls < 1000) {
      const ssize_t n = ::write(fd, sent.data() + off + done, 64 - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else {
        REQUIRE(errno == EAGAIN);
        ++stalls;
        ::usleep(1000);
      }
    }
    REQUIRE(done == 64);
    const auto back = read_n(fd, 64);
    got.insert(got.end(), back.begin(), back.end());
    if (back.size() != 64) {
      break;
    }
  }
  const auto diff = std::mismatch(got.begin(), got.end(), sent.begin(), sent.end());
  INFO("received " << got.size() << " of " << sent.size() << " bytes; first difference at "
                   << (diff.first - got.begin()));
  CHECK(got.size() == sent.size());
  CHECK((diff.first == got.end() && diff.second == sent.end()));
  ::close(fd);
}
