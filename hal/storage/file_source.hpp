#pragma once
// A whole file read as a byte stream (for the map file readers). A regular file's size is
// taken at open, so remaining() can tell a reader how much is left; a FIFO or device has
// none (a stream).
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "core/common/byte_io.hpp"

namespace terrastat::hal {

class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::string& path);
  ~FileSource() override;
  // Owns the open file: neither copied nor moved.
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  FileSource(FileSource&&) = delete;
  FileSource& operator=(FileSource&&) = delete;
  [[nodiscard]] bool is_open() const noexcept { return file_ != nullptr; }
  std::size_t read(std::span<std::byte> out) noexcept override;
  [[nodiscard]] std::optional<std::uint64_t> remaining() const noexcept override;

 private:
  std::FILE* file_ = nullptr;
  std::optional<std::uint64_t> size_;  // a regular file's size at open
  std::uint64_t read_ = 0;
};

}  // namespace terrastat::hal
