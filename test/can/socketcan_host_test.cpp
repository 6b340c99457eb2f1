// What the host can check of the socket itself: it reports a kernel without AF_CAN, a
// missing interface and misuse as values. The real traffic tests run in the bench VM.
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>

#include "hal/can/socketcan.hpp"

using terrastat::hal::CanFrame;
using terrastat::hal::CanIo;
using terrastat::hal::CanOpenStatus;
using terrastat::hal::CanSocket;

namespace {

// Independent probe of the running kernel: does socket(PF_CAN, SOCK_RAW, CAN_RAW) work?
int can_socket_errno() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    return errno;
  }
  ::close(fd);
  return 0;
}

}  // namespace

TEST_CASE("opening reports a kernel without SocketCAN or a missing interface", "[can]") {
  CanSocket s;
  const CanOpenStatus st = s.open("nosuchcan9");
  const int probe = can_socket_errno();
  if (probe == EAFNOSUPPORT || probe == EPROTONOSUPPORT) {
    CHECK(st == CanOpenStatus::not_supported);
  } else {
    REQUIRE(probe == 0);
    CHECK(st == CanOpenStatus::no_such_interface);
  }
  CHECK_FALSE(s.is_open());
  CHECK(s.last_errno() != 0);
}

TEST_CASE("bad interface names and too many filters are refused before any syscall", "[can]") {
  CanSocket s;
  CHECK(s.open("") == CanOpenStatus::name_too_long);
  CHECK(s.open("a_name_longer_than_ifnamsiz") == CanOpenStatus::name_too_long);
  terrastat::hal::CanFilterRule rules[CanSocket::max_filters + 1]{};
  terrastat::hal::CanSocketOptions o;
  o.filters = rules;
  CHECK(s.open("vcan0", o) == CanOpenStatus::too_many_filters);
}

TEST_CASE("a closed socket refuses send and receive", "[can]") {
  CanSocket s;
  CanFrame f;
  CHECK(s.send(f) == CanIo::not_open);
  CHECK(s.receive(f) == CanIo::not_open);
  terrastat::TimeNs stamp = -1;
  CHECK(s.receive(f, stamp) == CanIo::not_open);
  CHECK(stamp == 0);
  CHECK(s.counters().sent == 0);
}

TEST_CASE("every status has a message", "[can]") {
  CHECK(std::string(to_string(CanOpenStatus::not_supported)).find("AF_CAN") != std::string::npos);
  CHECK(std::string(to_string(CanIo::no_buffer)).find("ENOBUFS") != std::string::npos);
  CHECK(std::string(to_string(CanIo::bus_off)) == "bus-off");
}
