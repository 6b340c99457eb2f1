#include "hal/storage/file_ops.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

#include "hal/storage/destination.hpp"

namespace terrastat::hal {
namespace {

class PosixFileOps final : public FileOps {
 public:
  int open(const char* path, int flags, mode_t mode) noexcept override {
    return ::open(path, flags | O_CLOEXEC, mode);
  }
  ssize_t write(int fd, const void* data, std::size_t n) noexcept override {
    return ::write(fd, data, n);
  }
  ssize_t read(int fd, void* data, std::size_t n) noexcept override { return ::read(fd, data, n); }
  int fsync(int fd) noexcept override { return ::fsync(fd); }
  int close(int fd) noexcept override { return ::close(fd); }
  int rename(const char* from, const char* to) noexcept override { return std::rename(from, to); }
  int unlink(const char* path) noexcept override { return ::unlink(path); }
};

}  // namespace

FileOps& posix_file_ops() noexcept {
  static PosixFileOps ops;
  return ops;
}

int write_all(FileOps& ops, int fd, const void* data, std::size_t n) noexcept {
  const auto* p = static_cast<const unsigned char*>(data);
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ops.write(fd, p + done, n - done);
    if (w < 0 && errno == EINTR) {
      continue;
    }
    if (w <= 0) {
      return w < 0 ? errno : EIO;
    }
    done += static_cast<std::size_t>(w);
  }
  return 0;
}

int open_temporary(FileOps& ops, const char* tmp) noexcept {
  constexpr int kFlags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW;
  int fd = ops.open(tmp, kFlags, 0644);
  if (fd < 0 && errno == EEXIST && ops.unlink(tmp) == 0) {
    fd = ops.open(tmp, kFlags, 0644);
  }
  return fd;
}

int atomic_write(FileOps& ops, const char* path, const void* data, std::size_t n, int dir_fd,
                 const char*& failed_call) noexcept {
  char tmp[4096];
  const int len = std::snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, static_cast<long>(::getpid()));
  if (len < 0 || static_cast<std::size_t>(len) >= sizeof tmp) {
    failed_call = "path";
    return ENAMETOOLONG;
  }
  // Never rename over a device node, a FIFO, a socket or a folder (destination.hpp):
  // refused before the temporary exists, and checked again before the rename.
  if (non_regular_destination(path) != nullptr) {
    failed_call = kRefusedNonRegular;
    return EEXIST;
  }
  const int fd = open_temporary(ops, tmp);
  if (fd < 0) {
    failed_call = "open";
    return errno;
  }
  int err = write_all(ops, fd, data, n);
  failed_call = err != 0 ? "write" : nullptr;
  if (err == 0 && ops.fsync(fd) != 0) {
    err = errno;
    failed_call = "fsync";
  }
  if (ops.close(fd) != 0 && err == 0) {
    err = errno;
    failed_call = "close";
  }
  if (err == 0 && non_regular_destination(path) != nullptr) {
    err = EEXIST;
    failed_call = kRefusedNonRegular;
  }
  if (err == 0 && ops.rename(tmp, path) != 0) {
    err = errno;
    failed_call = "rename";
  }
  if (err != 0) {
    ops.unlink(tmp);
    return err;
  }
  // The rename is durable only once the folder's entry is on disk too.
  if (dir_fd >= 0 && ops.fsync(dir_fd) != 0) {
    failed_call = "fsync (folder)";
    return errno;
  }
  return 0;
}

}  // namespace terrastat::hal
