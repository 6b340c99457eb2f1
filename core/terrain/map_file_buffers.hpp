#pragma once
// Byte streams over caller-owned memory, so that a map file (a tile, a manifest) can be
// encoded into or decoded from a buffer allocated once at start-up and handed to storage in
// one piece: no allocation, no per-record system call.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>

#include "core/common/byte_io.hpp"

namespace terrastat {

// Appends into a fixed span; a write that does not fit fails (and every later one).
class SpanSink final : public ByteSink {
 public:
  explicit SpanSink(std::span<std::byte> buffer) noexcept : buffer_(buffer) {}
  bool write(std::span<const std::byte> data) noexcept override {
    if (!ok_ || data.size() > buffer_.size() - used_) {
      ok_ = false;
      return false;
    }
    std::memcpy(buffer_.data() + used_, data.data(), data.size());
    used_ += data.size();
    return true;
  }
  [[nodiscard]] std::span<const std::byte> written() const noexcept { return buffer_.first(used_); }
  [[nodiscard]] bool ok() const noexcept { return ok_; }

 private:
  std::span<std::byte> buffer_;
  std::size_t used_ = 0;
  bool ok_ = true;
};

// Reads a fixed span from its start.
class SpanSource final : public ByteSource {
 public:
  explicit SpanSource(std::span<const std::byte> bytes) noexcept : bytes_(bytes) {}
  std::size_t read(std::span<std::byte> out) noexcept override {
    const std::size_t n = std::min(out.size(), bytes_.size() - pos_);
    std::memcpy(out.data(), bytes_.data() + pos_, n);
    pos_ += n;
    return n;
  }
  [[nodiscard]] std::optional<std::uint64_t> remaining() const noexcept override {
    return bytes_.size() - pos_;
  }

 private:
  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
};

}  // namespace terrastat
