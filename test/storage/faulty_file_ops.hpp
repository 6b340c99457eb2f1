#pragma once
// FileOps with injected faults: a kill after the N-th call (every later call fails with EIO
// and has no effect: what the file system sees of a process killed there, since a kill
// loses nothing the kernel already has), and write errors (ENOSPC: a full disk).
#include <cerrno>
#include <cstdint>
#include <limits>

#include "hal/storage/file_ops.hpp"

namespace terrastat::test {

class FaultyFileOps final : public hal::FileOps {
 public:
  std::uint64_t calls = 0;
  std::uint64_t die_after = std::numeric_limits<std::uint64_t>::max();
  int write_errno = 0;  // when non-zero, every write fails with it

  [[nodiscard]] bool dead() const noexcept { return calls > die_after; }

  int open(const char* path, int flags, mode_t mode) noexcept override {
    return step() ? real_.open(path, flags, mode) : -1;
  }
  ssize_t write(int fd, const void* data, std::size_t n) noexcept override {
    if (!step()) {
      return -1;
    }
    if (write_errno != 0) {
      errno = write_errno;
      return -1;
    }
    return real_.write(fd, data, n);
  }
  ssize_t read(int fd, void* data, std::size_t n) noexcept override {
    return step() ? real_.read(fd, data, n) : -1;
  }
  int fsync(int fd) noexcept override { return step() ? real_.fsync(fd) : -1; }
  int close(int fd) noexcept override {
    // A dead process's descriptors are closed by the kernel; close them so the test does
    // not leak, but report failure like every other call after the kill.
    const bool alive = step();
    const int r = real_.close(fd);
    return alive ? r : -1;
  }
  int rename(const char* from, const char* to) noexcept override {
    return step() ? real_.rename(from, to) : -1;
  }
  int unlink(const char* path) noexcept override { return step() ? real_.unlink(path) : -1; }

 private:
  bool step() noexcept {
    ++calls;
    if (calls > die_after) {
      errno = EIO;
      return false;
    }
    return true;
  }
  hal::FileOps& real_ = hal::posix_file_ops();
};

}  // namespace terrastat::test
