#include "hal/storage/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "hal/storage/destination.hpp"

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

AtomicFileSink::AtomicFileSink(std::string path, FileOps& ops, std::size_t buffer_bytes)
    : path_(std::move(path)),
      tmp_path_(path_ + ".tmp." + std::to_string(::getpid())),
      ops_(ops),
      buffer_(std::make_unique<std::byte[]>(std::max<std::size_t>(buffer_bytes, 1))),
      capacity_(std::max<std::size_t>(buffer_bytes, 1)) {
  // Refused before the temporary exists: nothing is written, nothing is left.
  if (refuse_non_regular()) {
    return;
  }
  // Exclusive create (file_ops.hpp): nothing planted at the temporary's name (a link, a
  // FIFO) is written through or blocks the open.
  fd_ = open_temporary(ops_, tmp_path_.c_str());
  if (fd_ < 0) {
    fail("cannot create temporary file", errno);
  }
}

AtomicFileSink::~AtomicFileSink() {
  if (fd_ >= 0) {
    ops_.close(fd_);
    ops_.unlink(tmp_path_.c_str());
  }
}

bool AtomicFileSink::fail(const char* what, int err) noexcept {
  if (error_.empty()) {
    error_ = std::string(what) + " (" + tmp_path_ + "): " + std::strerror(err);
  }
  return false;
}

bool AtomicFileSink::refuse_non_regular() noexcept {
  const char* kind = non_regular_destination(path_.c_str());
  if (kind == nullptr) {
    return false;
  }
  if (error_.empty()) {
    error_ = path_ + " exists and is " + kind + ", not a regular file: refused to replace it";
  }
  return true;
}

bool AtomicFileSink::flush() noexcept {
  if (used_ == 0) {
    return true;
  }
  ++write_calls_;  // write_all retries short writes; one call is the usual case
  const int err = write_all(ops_, fd_, buffer_.get(), used_);
  used_ = 0;
  return err == 0 || fail("write failed", err);
}

bool AtomicFileSink::write(std::span<const std::byte> data) noexcept {
  if (fd_ < 0 || !error_.empty()) {
    return false;
  }
  while (!data.empty()) {
    const std::size_t n = std::min(data.size(), capacity_ - used_);
    std::memcpy(buffer_.get() + used_, data.data(), n);
    used_ += n;
    data = data.subspan(n);
    if (used_ == capacity_ && !flush()) {
      return false;
    }
  }
  return true;
}

bool AtomicFileSink::commit() noexcept {
  if (fd_ < 0 || !error_.empty()) {
    return false;
  }
  bool ok = flush();
  const bool synced = ok && ops_.fsync(fd_) == 0;
  if (ok && !synced) {
    ok = fail("cannot fsync", errno);
  }
  const bool closed = ops_.close(fd_) == 0;
  fd_ = -1;
  if (ok && !closed) {
    ok = fail("cannot close", errno);
  }
  // Checked again: something may have appeared at the destination since the constructor.
  if (ok && refuse_non_regular()) {
    ok = false;
  }
  if (ok && ops_.rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    ok = fail("cannot commit file", errno);
  }
  if (!ok) {
    ops_.unlink(tmp_path_.c_str());
    return false;
  }
  // The rename is durable only once the folder's entry is on disk too.
  const int dir = ::open(folder_of(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  const bool dir_synced = dir >= 0 && ops_.fsync(dir) == 0;
  const int dir_err = errno;
  if (dir >= 0) {
    ::close(dir);
  }
  return dir_synced || fail("cannot sync the folder", dir_err);
}

}  // namespace terrastat::hal
