#pragma once
// The notification tests' stand-in for systemd: a bound unix datagram socket (a path, or
// "@name" in the abstract namespace, as NOTIFY_SOCKET names them), and helpers on what
// arrived.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

namespace terrastat::test {

// A bound unix datagram socket standing in for systemd; "@name" binds in the abstract
// namespace, as NOTIFY_SOCKET would name it.
class Listener {
 public:
  explicit Listener(const std::string& name)
      : name_(name), fd_(::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0)) {
    REQUIRE(fd_ >= 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    REQUIRE(name.size() < sizeof a.sun_path);
    std::memcpy(a.sun_path, name.data(), name.size());
    const bool abstract = name[0] == '@';
    if (abstract) {
      a.sun_path[0] = '\0';
    } else {
      ::unlink(name.c_str());
    }
    const auto len =
        static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name.size() + (abstract ? 0 : 1));
    REQUIRE(::bind(fd_, reinterpret_cast<const sockaddr*>(&a), len) == 0);
  }
  ~Listener() {
    ::close(fd_);
    if (name_[0] != '@') {
      ::unlink(name_.c_str());
    }
  }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  Listener(Listener&&) = delete;
  Listener& operator=(Listener&&) = delete;
  [[nodiscard]] int fd() const { return fd_; }
  // Every datagram waiting now.
  std::vector<std::string> drain() const {
    std::vector<std::string> out;
    char buf[4096];
    ssize_t n = 0;
    while ((n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT)) >= 0) {
      out.emplace_back(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

 private:
  std::string name_;
  int fd_ = -1;
};

// A socket path of this test process.
inline std::string scratch_socket(const char* tag) {
  return "/tmp/terrastat-notify-" + std::to_string(::getpid()) + "-" + tag + ".sock";
}

inline bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

// How many messages start with `p`.
inline std::size_t count_prefix(const std::vector<std::string>& v, const char* p) {
  std::size_t n = 0;
  for (const std::string& m : v) {
    n += starts_with(m, p) ? 1U : 0U;
  }
  return n;
}

}  // namespace terrastat::test
