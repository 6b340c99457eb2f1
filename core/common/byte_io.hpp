#pragma once
// Byte streams for the file formats, so that core defines formats without touching the OS:
// hal/storage provides the file-backed sink (atomic) and source.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace terrastat {

class ByteSink {
 public:
  ByteSink() = default;
  ByteSink(const ByteSink&) = delete;
  ByteSink& operator=(const ByteSink&) = delete;
  ByteSink(ByteSink&&) = delete;
  ByteSink& operator=(ByteSink&&) = delete;
  virtual ~ByteSink() = default;
  // Writes all of `data` or returns false.
  virtual bool write(std::span<const std::byte> data) noexcept = 0;
};

class ByteSource {
 public:
  ByteSource() = default;
  ByteSource(const ByteSource&) = delete;
  ByteSource& operator=(const ByteSource&) = delete;
  ByteSource(ByteSource&&) = delete;
  ByteSource& operator=(ByteSource&&) = delete;
  virtual ~ByteSource() = default;
  // Fills as much of `out` as it can; fewer bytes than asked means end of data or error.
  virtual std::size_t read(std::span<std::byte> out) noexcept = 0;
  // The bytes still to be read, where the source knows it (memory, a regular file); none
  // for a stream. Readers check a size a header claims against it before allocating for it.
  [[nodiscard]] virtual std::optional<std::uint64_t> remaining() const noexcept {
    return std::nullopt;
  }
};

}  // namespace terrastat
