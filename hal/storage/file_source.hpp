#pragma once
// A whole file read as a byte stream (for the map file readers).
#include <cstdio>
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

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace terrastat::hal
