#pragma once
// UDP ports free on loopback now, for the tests that run terrastatd on loopback UDP: bound to
// port 0, read back, released (another process may take one before the caller binds it; on a
// test machine that does not happen). Several at once stay bound until every one is read, so
// they are distinct: two single calls could return the same port, which the config refuses
// (the data and position ports must differ), so there is no single-port form. Test code:
// REQUIREs on failure.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstddef>
#include <cstdint>

namespace terrastat::test {

template <std::size_t N>
std::array<std::uint16_t, N> free_udp_ports() {
  std::array<int, N> fds{};
  std::array<std::uint16_t, N> ports{};
  for (std::size_t i = 0; i < N; ++i) {
    fds[i] = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    REQUIRE(fds[i] >= 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(bind(fds[i], reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    socklen_t len = sizeof a;
    REQUIRE(getsockname(fds[i], reinterpret_cast<sockaddr*>(&a), &len) == 0);
    ports[i] = ntohs(a.sin_port);
  }
  for (const int fd : fds) {
    close(fd);
  }
  return ports;
}

}  // namespace terrastat::test
