#pragma once
// What the variance of a cell's mean needs beyond the paper's moments, when the returns of
// one pose share its error (docs/traversability.md, "Variance of a fine cell's mean";
// docs/paper-departures.md, detector section).
//
// A return i taken with pose p has elevation error e_i = s_i + u_i: s_i shared by every
// return of that pose (attitude error × range lever arm, vertical position error), variance
// a_i; u_i its own (range noise), variance b. Returns of different poses are independent
// (the INS error model of the simulator: one draw per batch). With weights w_i the cell's
// mean has error Σ w_i e_i / S_w, so
//   S_w² Var(mean) = Σ_p (Σ_{i∈p} w_i √a_i)² + b Σ_i w_i²,
// which 1/S_w (independent returns) understates by up to the number of returns a pose put
// in the cell. Per pose p and cell, with W_p = Σ_{i∈p} w_i, n_p returns and
// A_p = Σ_{i∈p} w_i a_i (for inverse-variance weights a_i = ρ(1/w_i − f) + σ_pos², so
// A_p = ρ n_p − (ρ f − σ_pos²) W_p: no per-return term beyond W_p and n_p):
//   C_p² = (Σ w_i √a_i)² ≤ W_p A_p              (Cauchy–Schwarz; equal when the a_i are,
//                                                 as they nearly are in one 0.2 m cell)
//   b Σ_{i∈p} w_i² ≈ b W_p² / n_p               (equal weights within the pose)
//   mean_var_num += W_p A_p + b W_p² / n_p       (S_w² Var(mean))
// Two cells that both saw pose p share its error: the covariance of their means is at least
// Σ over such poses of (C_p,f/S_w,f)(C_p,g/S_w,g) (every other common pose adds a positive
// term for neighbouring cells, whose lever arms point the same way). The cell keeps C_p of
// its kPoseSlots latest poses: neighbouring cells were last seen by the same poses (the same
// sector of the same revolutions), which the heaviest pose is not when weights are close.
//
// The terrain's own relief is read from the spread *within* each pose, where the shared
// error cancels: the pooled spread of several poses also holds their disagreement, an
// estimate with as many degrees of freedom as poses, which read as relief made phantom
// steps on accumulated maps. Per pose with n_p ≥ 2 returns in the cell:
//   within_p = Σ_{i∈p} w_i (z_i − z̄_p)², whose range-noise part is b W_p (1 − 1/n_p),
//   within_relief_num += within_p − b W_p (1 − 1/n_p),   within_w += W_p,
// and the relief variance is within_relief_num / within_w (clamped at 0).
//
// Kept per cell of the local terrain map only (TerrainMap::pass_slots, a companion of the
// cells, same slot): the global maps and map files hold the paper's moments.
//
// Per return the map adds W_p += w, A_p += ρ − (ρf − σ_pos²)·w (the pose's constants),
// n_p += 1 and the within-pose sums; per pose and cell, fold_open applies the formulas above.
//
// The far edges of the cell that its returns lie near (note_edges): within the map's
// edge_zone_m of an edge the return's ray leaves the cell by; for every return, and for every
// return standing more than the map's edge_ground_m above the cell's lowest, with the height
// of the highest return that is near no far edge. The moments keep no position, so a cell
// whose returns are a face standing on its edge (range noise puts about half of a face's
// returns on each side of the line it stands on) looks like a cell with a face inside it; a
// cell whose returns all lie along its far edge, or whose only returns away from it are flat
// ground, can be told apart (core/trav/step/face_edge.hpp). The cache line's last six bytes
// (two of them the pending returns', note_edges; room made by a 16-bit open_n).
#include <array>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace terrastat {

inline constexpr std::size_t kPoseSlots = 3;

// One cache line per cell: the statistics of the poses folded so far and the open pose's
// sums (the latest pose that put a return in the cell; folded lazily when the next pose
// does, so ingest needs no pass over the touched cells). Readers call settled(). Valid only
// while the cell has returns: the map resets it on a cell's first return instead of clearing
// it on every scroll.
struct alignas(64) PassStats {
  float mean_var_num = 0.0F;       // S_w² Var(mean), 1/m² (= S_w for independent returns)
  float within_relief_num = 0.0F;  // Σ_p (within_p − range-noise part), dimensionless
  float within_w = 0.0F;           // Σ W_p over poses with two or more returns, 1/m²
  // The latest folded poses, newest first: C_p = √(W_p A_p), 1/m, and the pose's id (1, 2,
  // ...; 0: none, never common).
  std::array<float, kPoseSlots> shared{};
  std::array<std::uint32_t, kPoseSlots> pose{};
  // The open pose: its id, and per cell W_p, A_p, n_p and Σ w d, Σ w d² (d = z − the cell's
  // CellStats::zref).
  std::uint32_t open_pose = 0;
  // Saturating: past 65 535 returns of one pose in one cell, b W_p² / n_p and (1 − 1/n_p)
  // move by less than 2e-5 of themselves (and the first only up: the variance over-stated).
  std::uint16_t open_n = 0;
  // note_edges' pending returns: those near a far edge that stood within edge_ground_m of the
  // lowest when they came (cand_edges: the AND of their edge bits, kNoHigh: none), and how
  // high the highest of them stands above the lowest now (cm, rounded up, saturating). When
  // a new lowest lifts that past edge_ground_m, their bits go into the high nibble.
  std::uint8_t cand_edges = kNoHigh;
  std::uint8_t cand_top_cm = 0;
  float open_w = 0.0F;
  float open_a = 0.0F;
  float open_swd = 0.0F;
  float open_swd2 = 0.0F;
  // note_edges: bits 0–3 the far edges every return lies near, bits 4–7 those every return
  // above the lowest by more than edge_ground_m lies near (kNoHigh: none yet); the highest
  // return near no far edge, cm above the lowest (rounded up, saturating; kNoInner: none); the
  // lowest return, mm above zref (kNoLow: none).
  std::uint8_t far_edges = kNoHigh << 4U;
  std::uint8_t inner_above_cm = kNoInner;
  std::int16_t low_mm = kNoLow;

  static constexpr std::uint8_t kNoHigh = 0x0F;  // no two far edges face each other: never bits
  static constexpr std::uint8_t kNoInner = 0xFF;
  static constexpr std::int16_t kNoLow = INT16_MIN;

  // The far edges every return lies near (0: none, or some return near none).
  [[nodiscard]] std::uint32_t all_far_edges() const noexcept { return far_edges & 0x0FU; }

  [[nodiscard]] bool has_poses() const noexcept { return mean_var_num > 0.0F || open_n > 0; }
};
static_assert(sizeof(PassStats) == 64);
static_assert(std::is_trivially_copyable_v<PassStats>);

// A return of pose `pose` (weight w, d = z − zref) into a cell's statistics; rho and k are
// the pose's constants, A_p += ρ − k·w with k = ρ·floor_var − σ_pos² (w·a_i for
// inverse-variance weights). range_var (b) is the map's, the same for every pose.
inline void fold_open(PassStats& s, double range_var) noexcept {
  if (s.open_n == 0) {
    return;
  }
  const double w = s.open_w;
  const double n = s.open_n;
  const double a = s.open_a;
  const double shared = a > 0.0 ? a : 0.0;
  const double c2 = w * shared;
  s.mean_var_num += static_cast<float>(c2 + range_var * w * w / n);
  if (s.open_n >= 2) {
    const double m = static_cast<double>(s.open_swd) / w;
    const double within = static_cast<double>(s.open_swd2) - m * static_cast<double>(s.open_swd);
    s.within_relief_num += static_cast<float>(within - range_var * w * (1.0 - 1.0 / n));
    s.within_w += static_cast<float>(w);
  }
  for (std::size_t k = kPoseSlots - 1; k > 0; --k) {
    s.shared[k] = s.shared[k - 1];
    s.pose[k] = s.pose[k - 1];
  }
  s.shared[0] = static_cast<float>(std::sqrt(c2));
  s.pose[0] = s.open_pose;
  s.open_n = 0;
  s.open_w = 0.0F;
  s.open_a = 0.0F;
  s.open_swd = 0.0F;
  s.open_swd2 = 0.0F;
}

inline void add_return(PassStats& s, std::uint32_t pose, float w, float d, float rho, float k,
                       double range_var) noexcept {
  if (s.open_pose != pose) {
    fold_open(s, range_var);
    s.open_pose = pose;
  }
  const float wd = w * d;
  s.open_w += w;
  s.open_a += rho - k * w;
  s.open_swd += wd;
  s.open_swd2 += wd * d;
  s.open_n = static_cast<std::uint16_t>(s.open_n + (s.open_n < UINT16_MAX ? 1U : 0U));
}

// Edge bits of a return's position in its cell (locate_simd.hpp): within the edge zone of
// that edge, which its ray leaves the cell by. 0: neither.
inline constexpr std::uint32_t kEdgeWest = 1;   // −x
inline constexpr std::uint32_t kEdgeEast = 2;   // +x
inline constexpr std::uint32_t kEdgeSouth = 4;  // −y
inline constexpr std::uint32_t kEdgeNorth = 8;  // +y

// A return's edge bits and height d (m above zref) into the cell's (above); `first`: the cell's
// first return. Heights in whole mm (rounded, clamped to ±32.767 m), the inner and pending
// heights in cm rounded up; integer arithmetic after that one rounding: the same on every
// target, no libm.
//
// Order: a return is judged against the lowest return so far, and a lower one may come
// later. A return near no far edge that ends up above the ground band is covered by the inner
// height, grown by each drop. One near a far edge that stood within the band when it came is
// pending (cand_*): when a new lowest lifts the highest pending return out of the band, the
// AND of every pending return's bits goes into the high nibble and the pending set starts
// again. That ANDs in some returns still inside the band (fewer edges, never more), and once
// a return's bits are in the high nibble a later drop cannot add anything it would: the
// edges found are always a subset of those the whole set of returns gives in any order
// (far_edges_test checks this against that definition, in every order).
inline void note_edges(PassStats& s, std::uint32_t edges, float d, bool first,
                       std::int32_t ground_mm) noexcept {
  const auto e = static_cast<std::uint32_t>(edges & 0x0FU);
  float f = d * 1000.0F;
  if (!(f == f)) {
    f = 0.0F;  // never accepted by the map; kept harmless all the same
  }
  f = f > 32767.0F ? 32767.0F : (f < -32767.0F ? -32767.0F : f);
  const auto mm = static_cast<std::int32_t>(f >= 0.0F ? f + 0.5F : f - 0.5F);
  std::uint32_t all = first ? e : (s.far_edges & 0x0FU) & e;
  std::uint32_t high = first ? PassStats::kNoHigh : static_cast<std::uint32_t>(s.far_edges >> 4U);
  std::uint32_t inner = first ? PassStats::kNoInner : s.inner_above_cm;
  std::uint32_t cand = first ? PassStats::kNoHigh : s.cand_edges;
  std::uint32_t cand_top = first ? 0U : s.cand_top_cm;
  std::int32_t low = first || s.low_mm == PassStats::kNoLow ? mm : s.low_mm;
  if (mm < low) {  // a new lowest: the heights above it grow by the drop
    const auto drop_cm = static_cast<std::uint32_t>((low - mm + 9) / 10);
    if (inner != PassStats::kNoInner) {
      const std::uint32_t grown = inner + drop_cm;
      inner = grown > 254U ? 254U : grown;
    }
    if (cand != PassStats::kNoHigh) {
      const std::uint32_t grown = cand_top + drop_cm;
      cand_top = grown > 254U ? 254U : grown;
      if (static_cast<std::int32_t>(cand_top) * 10 > ground_mm) {  // out of the band
        high = high == PassStats::kNoHigh ? cand : (high & cand);
        cand = PassStats::kNoHigh;
        cand_top = 0;
      }
    }
    low = mm;
  }
  const std::int32_t above = mm - low;
  if (e == 0) {
    const auto cm = static_cast<std::uint32_t>((above + 9) / 10);
    const std::uint32_t c = cm > 254U ? 254U : cm;
    inner = inner == PassStats::kNoInner || c > inner ? c : inner;
  }
  if (above > ground_mm) {
    high = high == PassStats::kNoHigh ? e : (high & e);
  } else if (e != 0) {
    cand = cand == PassStats::kNoHigh ? e : (cand & e);
    const auto cm = static_cast<std::uint32_t>((above + 9) / 10);
    cand_top = cm > cand_top ? cm : cand_top;
  }
  s.far_edges = static_cast<std::uint8_t>(all | (high << 4U));
  s.inner_above_cm = static_cast<std::uint8_t>(inner);
  s.cand_edges = static_cast<std::uint8_t>(cand);
  s.cand_top_cm = static_cast<std::uint8_t>(cand_top);
  s.low_mm = static_cast<std::int16_t>(low);
}

// The far edges the cell's returns make it a sliver along (face_edge.hpp): those every return
// lies near; else those every return standing more than ground_mm above the lowest lies near,
// when the cell has returns near no far edge and they are flat ground, within ground_mm of the
// lowest (ground seen inside the cell, the face along its edge).
[[nodiscard]] inline std::uint32_t sliver_edges(const PassStats& s,
                                                std::int32_t ground_mm) noexcept {
  const std::uint32_t all = s.far_edges & 0x0FU;
  if (all != 0) {
    return all;
  }
  const auto high = static_cast<std::uint32_t>(s.far_edges >> 4U);
  if (high == 0 || high == PassStats::kNoHigh) {
    return 0;
  }
  const bool ground_inside =
      s.inner_above_cm != PassStats::kNoInner && std::int32_t{s.inner_above_cm} * 10 <= ground_mm;
  return ground_inside ? high : 0;
}

// The statistics with the open pose folded in (what a reader uses).
[[nodiscard]] inline PassStats settled(const PassStats& s, double range_var) noexcept {
  PassStats out = s;
  fold_open(out, range_var);
  return out;
}

// An independent sample of variance 1/w (TerrainMap::add_sample): folded at once, no pose.
inline void add_independent(PassStats& s, double range_var, double w) noexcept {
  fold_open(s, range_var);
  s.open_pose = 0;
  s.mean_var_num += static_cast<float>(w);
}

}  // namespace terrastat
