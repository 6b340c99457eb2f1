#pragma once
// Small pieces shared by the libFuzzer targets: an in-memory ByteSource, and require(),
// which traps (a crash libFuzzer records) when an invariant of the code under test fails.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "core/common/byte_io.hpp"

namespace terrastat::fuzz {

inline void require(bool ok) {
  if (!ok) {
    __builtin_trap();
  }
}

// Serves the fuzzer's bytes; each read() hands out at most `chunk` bytes so readers that
// assume one read fills the buffer are caught.
class SpanSource final : public ByteSource {
 public:
  explicit SpanSource(std::span<const std::uint8_t> data, std::size_t chunk = SIZE_MAX)
      : data_(data), chunk_(chunk == 0 ? 1 : chunk) {}
  std::size_t read(std::span<std::byte> out) noexcept override {
    std::size_t done = 0;
    while (done < out.size() && at_ < data_.size()) {
      const std::size_t n = std::min({out.size() - done, data_.size() - at_, chunk_});
      std::memcpy(out.data() + done, data_.data() + at_, n);
      at_ += n;
      done += n;
    }
    return done;
  }

 private:
  std::span<const std::uint8_t> data_;
  std::size_t chunk_;
  std::size_t at_ = 0;
};

}  // namespace terrastat::fuzz
