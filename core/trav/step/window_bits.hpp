#pragma once
// One bit per cell of a window, in local coordinates (x, y from the window's origin), rows
// of 64-bit words: the fine-step grid's changed blocks and the cells to recompute. Marking
// a block and its eight neighbours one by one cost ~200 instructions a changed block (the
// bounds and ring arithmetic of nine cells; an HDL-64E scan changes ~1 200 blocks); the
// 3 × 3 dilation of a whole row of bits is a few word operations, and the cells then come
// out row by row, each once. Storage is allocated in the constructor; nothing else
// allocates, throws or blocks; every loop is bounded by the window's words.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace terrastat {

class WindowBits {
 public:
  WindowBits(std::int32_t nx, std::int32_t ny)
      : nx_(nx),
        ny_(ny),
        words_(static_cast<std::size_t>((nx + 63) / 64)),
        bits_(words_ * static_cast<std::size_t>(ny), 0) {}

  // Bytes the constructor allocates for an nx × ny window (the memory report).
  [[nodiscard]] static constexpr std::size_t bytes_for(std::int32_t nx, std::int32_t ny) noexcept {
    return static_cast<std::size_t>((nx + 63) / 64) * static_cast<std::size_t>(ny) *
           sizeof(std::uint64_t);
  }

  // Precondition: 0 <= x < nx, 0 <= y < ny.
  void set(std::int32_t x, std::int32_t y) noexcept {
    bits_[row(y) + static_cast<std::size_t>(x >> 6)] |= std::uint64_t{1} << (x & 63);
  }

  // Sets every bit within one cell (the 3 × 3 around each) of a bit of `from` (same size),
  // inside the window, and clears `from`.
  void add_dilated(WindowBits& from) noexcept {
    const std::size_t nw = words_;
    const std::uint64_t last_mask =
        (nx_ & 63) == 0 ? ~std::uint64_t{0} : (std::uint64_t{1} << (nx_ & 63)) - 1;
    for (std::int32_t y = 0; y < ny_; ++y) {
      const std::uint64_t* src = &from.bits_[row(y)];
      std::uint64_t any = 0;
      for (std::size_t k = 0; k < nw; ++k) {
        any |= src[k];
      }
      if (any == 0) {
        continue;
      }
      const std::int32_t y0 = y > 0 ? y - 1 : 0;
      const std::int32_t y1 = y + 1 < ny_ ? y + 1 : y;
      for (std::size_t k = 0; k < nw; ++k) {
        // The word with its neighbours along x: bit i from bits i − 1, i, i + 1, carried
        // across words.
        const std::uint64_t below = k > 0 ? src[k - 1] >> 63U : 0;
        const std::uint64_t above = k + 1 < nw ? src[k + 1] << 63U : 0;
        std::uint64_t h = src[k] | (src[k] << 1U) | below | (src[k] >> 1U) | above;
        h &= k + 1 == nw ? last_mask : ~std::uint64_t{0};
        for (std::int32_t yy = y0; yy <= y1; ++yy) {
          bits_[row(yy) + k] |= h;
        }
      }
    }
    from.clear();
  }

  // f(x, y) for every set bit, row by row, x rising; clears them. Returns how many.
  template <class F>
  std::size_t drain(F&& f) noexcept {
    std::size_t n = 0;
    for (std::int32_t y = 0; y < ny_; ++y) {
      std::uint64_t* r = &bits_[row(y)];
      for (std::size_t k = 0; k < words_; ++k) {
        std::uint64_t w = r[k];
        r[k] = 0;
        while (w != 0) {  // at most 64 times
          const auto b = static_cast<std::int32_t>(std::countr_zero(w));
          w &= w - 1;
          f(static_cast<std::int32_t>(k * 64) + b, y);
          ++n;
        }
      }
    }
    return n;
  }

  void clear() noexcept {
    for (std::uint64_t& w : bits_) {
      w = 0;
    }
  }

 private:
  [[nodiscard]] std::size_t row(std::int32_t y) const noexcept {
    return static_cast<std::size_t>(y) * words_;
  }

  std::int32_t nx_;
  std::int32_t ny_;
  std::size_t words_;  // per row
  std::vector<std::uint64_t> bits_;
};

}  // namespace terrastat
