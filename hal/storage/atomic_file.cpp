#include "hal/storage/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace terrastat::hal {
namespace {

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) {
    return ".";
  }
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

AtomicFileSink::AtomicFileSink(std::string path)
    : path_(std::move(path)),
      tmp_path_(path_ + ".tmp." + std::to_string(::getpid())),
      fd_(::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)) {
  if (fd_ < 0) {
    fail("cannot create temporary file");
  }
}

AtomicFileSink::~AtomicFileSink() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_path_.c_str());
  }
}

bool AtomicFileSink::fail(const char* what) noexcept {
  if (error_.empty()) {
    error_ = std::string(what) + " (" + tmp_path_ + "): " + std::strerror(errno);
  }
  return false;
}

bool AtomicFileSink::write(std::span<const std::byte> data) noexcept {
  if (fd_ < 0) {
    return false;
  }
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n <= 0) {
      return fail("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool AtomicFileSink::commit() noexcept {
  if (fd_ < 0 || !error_.empty()) {
    return false;
  }
  const bool synced = ::fsync(fd_) == 0;
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  if (!synced || !closed || std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    fail("cannot commit file");
    ::unlink(tmp_path_.c_str());
    return false;
  }
  // The rename is durable only once the folder's entry is on disk too.
  const int dir = ::open(folder_of(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return true;
}

}  // namespace terrastat::hal
