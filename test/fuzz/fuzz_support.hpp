#pragma once
// Small pieces shared by the libFuzzer targets: an in-memory ByteSource, and require(),
// which traps (a crash libFuzzer records) when an invariant of the code under test fails.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>

#include "core/common/byte_io.hpp"

namespace terrastat::fuzz {

inline void require(bool ok) {
  if (!ok) {
    __builtin_trap();
  }
}

// Serves the fuzzer's bytes under ByteSource's contract: each read() fills as much of `out`
// as the data allows (fewer bytes only at the end). A source that returned short reads
// before the end would break that contract, and what it found would be false positives;
// the file-backed source (hal/storage/file_source.cpp) gets whole reads from fread(3).
class SpanSource final : public ByteSource {
 public:
  explicit SpanSource(std::span<const std::uint8_t> data) : data_(data) {}
  std::size_t read(std::span<std::byte> out) noexcept override {
    const std::size_t n = std::min(out.size(), data_.size() - at_);
    if (n > 0) {
      std::memcpy(out.data(), data_.data() + at_, n);
    }
    at_ += n;
    return n;
  }
  [[nodiscard]] std::optional<std::uint64_t> remaining() const noexcept override {
    return data_.size() - at_;
  }

 private:
  std::span<const std::uint8_t> data_;
  std::size_t at_ = 0;
};

}  // namespace terrastat::fuzz
