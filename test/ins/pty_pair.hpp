#pragma once
// Test helper: a pseudo-terminal pair. The slave is opened by hal::serial::SerialPort as if
// it were a UART; the test writes the "device" bytes into the master.
#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <span>
#include <string>

namespace terrastat::test {

class PtyPair {
 public:
  PtyPair() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master_ >= 0 && ::grantpt(master_) == 0 && ::unlockpt(master_) == 0) {
      const char* name = ::ptsname(master_);
      slave_path_ = name != nullptr ? name : "";
    }
  }
  ~PtyPair() { close_master(); }
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  [[nodiscard]] bool ok() const { return master_ >= 0 && !slave_path_.empty(); }
  [[nodiscard]] const std::string& slave_path() const { return slave_path_; }

  // Non-blocking: returns the bytes the pty accepted (its buffer is a few KiB).
  std::size_t write_master(std::span<const std::byte> data) {
    const ssize_t n = ::write(master_, data.data(), data.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  std::size_t read_master(std::span<std::byte> buf) {
    const ssize_t n = ::read(master_, buf.data(), buf.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  void close_master() {
    if (master_ >= 0) {
      ::close(master_);
      master_ = -1;
    }
  }

 private:
  int master_ = -1;
  std::string slave_path_;
};

}  // namespace terrastat::test
