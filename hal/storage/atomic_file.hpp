#pragma once
// A file written atomically: bytes go to a temporary file "<path>.tmp.<pid>" in the
// destination's folder; commit() fsyncs it, renames it over the destination and fsyncs the
// folder, so that after a crash or power loss the destination holds either the old file or
// the whole new one. Without commit() the temporary file is removed. A destination that
// exists and is not a regular file (a device node, a FIFO, a socket, a folder, or a link to
// one: hal/storage/destination.hpp) is refused with error() before anything is written, and
// checked again before the rename, so a save never replaces /dev/null or a pipe. A killed
// process leaves its temporary behind: FileTileStore::open removes those of the map folder; the
// readers ignore them (they never open a name they were not given).
//
// Buffered: writes are gathered in a fixed buffer (1 MiB by default, allocated by the
// constructor) and reach the file in buffer-sized write(2) calls, so a map file of 32-byte
// records costs one system call per MiB, not one per record. The file-system calls go
// through FileOps (tests inject full disks and kills). Thread role: one thread; blocking.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/common/byte_io.hpp"
#include "hal/storage/file_ops.hpp"

namespace terrastat::hal {

class AtomicFileSink final : public ByteSink {
 public:
  static constexpr std::size_t kDefaultBufferBytes = std::size_t{1} << 20;

  explicit AtomicFileSink(std::string path, FileOps& ops = posix_file_ops(),
                          std::size_t buffer_bytes = kDefaultBufferBytes);
  ~AtomicFileSink() override;
  // Owns the temporary file: neither copied nor moved.
  AtomicFileSink(const AtomicFileSink&) = delete;
  AtomicFileSink& operator=(const AtomicFileSink&) = delete;
  AtomicFileSink(AtomicFileSink&&) = delete;
  AtomicFileSink& operator=(AtomicFileSink&&) = delete;

  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  bool write(std::span<const std::byte> data) noexcept override;
  // True when the destination now holds everything written, durably. False with error()
  // on any failure; if only the final folder fsync failed, the new file is in place but its
  // survival of a power loss is not known, and that is reported rather than hidden.
  bool commit() noexcept;
  // errno-style description of the first failure.
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  // write(2) calls made so far (for the benchmark and the test that bounds them).
  [[nodiscard]] std::uint64_t write_calls() const noexcept { return write_calls_; }

 private:
  bool fail(const char* what, int err) noexcept;
  // True (with error()) when the destination exists and is not a regular file.
  bool refuse_non_regular() noexcept;
  bool flush() noexcept;
  std::string path_;
  std::string tmp_path_;
  FileOps& ops_;
  std::unique_ptr<std::byte[]> buffer_;
  std::size_t capacity_;
  std::size_t used_ = 0;
  int fd_ = -1;
  std::uint64_t write_calls_ = 0;
  std::string error_;
};

}  // namespace terrastat::hal
