#pragma once
// A file written atomically: bytes go to a temporary file in the destination's folder;
// commit() fsyncs it, renames it over the destination and fsyncs the folder, so that after
// a crash or power loss the destination holds either the old file or the whole new one.
// Without commit() the temporary file is removed.
#include <string>

#include "core/common/byte_io.hpp"

namespace terrastat::hal {

class AtomicFileSink final : public ByteSink {
 public:
  explicit AtomicFileSink(std::string path);
  ~AtomicFileSink() override;
  // Owns the temporary file: neither copied nor moved.
  AtomicFileSink(const AtomicFileSink&) = delete;
  AtomicFileSink& operator=(const AtomicFileSink&) = delete;
  AtomicFileSink(AtomicFileSink&&) = delete;
  AtomicFileSink& operator=(AtomicFileSink&&) = delete;

  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  bool write(std::span<const std::byte> data) noexcept override;
  // True when the destination now holds everything written.
  bool commit() noexcept;
  // errno-style description of the first failure.
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  bool fail(const char* what) noexcept;
  std::string path_;
  std::string tmp_path_;
  int fd_ = -1;
  std::string error_;
};

}  // namespace terrastat::hal
