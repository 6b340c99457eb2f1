#pragma once
// Weighted moments of the elevations in one cell (paper §3.2, Table 1; docs/paper-departures.md).
//
// The paper's computing form (S_w, S_wz, S_wz²) cancels catastrophically once elevations
// are hundreds of metres and spreads are millimetres. We keep the same three sums taken
// about a per-cell reference height z_ref (the first return's elevation): d = z - z_ref.
// Then the variance S_wd²/S_w - (S_wd/S_w)² only cancels as badly as the spread relative to
// the distance from z_ref, which is one of the cell's own returns. Adding a return is three
// multiply-adds and no division (the ingest hot path), the paper's sums are recoverable
// exactly (raw()), and two cells pool exactly by shifting one to the other's reference.
#include <cstdint>
#include <type_traits>

namespace terrastat {

// The paper's Table 1 sums, for export and comparison.
struct RawMoments {
  double sw = 0.0;    // S_w   = Σ w
  double swz = 0.0;   // S_wz  = Σ w z
  double swz2 = 0.0;  // S_wz² = Σ w z²
};

struct CellStats {
  double sw = 0.0;      // Σ w
  double swd = 0.0;     // Σ w d,  d = z - zref
  double swd2 = 0.0;    // Σ w d²
  float zref = 0.0F;    // any value works as a reference; a float keeps the cell at 32 bytes
  std::uint32_t n = 0;  // returns gathered (saturates, never wraps)

  [[nodiscard]] bool empty() const noexcept { return n == 0; }

  void add(double z, double w) noexcept {
    if (n == 0) {
      zref = static_cast<float>(z);
    }
    const double d = z - static_cast<double>(zref);
    const double wd = w * d;
    sw += w;
    swd += wd;
    swd2 += wd * d;
    // Saturate rather than wrap (a compare and an add with carry, no branch).
    n += n != UINT32_MAX ? 1U : 0U;
  }

  // Weighted mean elevation, metres. Precondition: !empty().
  [[nodiscard]] double mean() const noexcept { return static_cast<double>(zref) + swd / sw; }

  // Weighted population variance (the paper's σ² = (S_w S_wz² − S_wz²)/S_w²), metres².
  [[nodiscard]] double variance() const noexcept {
    const double m = swd / sw;
    const double v = swd2 / sw - m * m;
    return v > 0.0 ? v : 0.0;
  }

  // Pool another cell's moments into this one (exact pooling, docs/paper-departures.md eq. 11). The
  // heavier cell's reference is kept so the shifted terms stay small.
  void merge(const CellStats& o) noexcept;

  // The paper's sums, recovered from the reference form.
  [[nodiscard]] RawMoments raw() const noexcept;

  void clear() noexcept { *this = CellStats{}; }
};
static_assert(sizeof(CellStats) == 32, "one cell per half cache line");
static_assert(std::is_trivially_copyable_v<CellStats>);

}  // namespace terrastat
