#pragma once
// Locating pass of TerrainMap ingest, eight returns at a time with GCC/Clang vector
// extensions. One source lowers to AVX2 on x86-64-v3, to pairs of SSE2 registers on
// baseline x86-64 and to pairs of NEON registers on aarch64 (the ECU). Coordinates relative
// to the lidar are computed in float: the returns arrive as float, and a rotation in float
// adds at most ~1e-7 of the range (7 µm at 120 m), far below the sensor's 2-4 mm distance
// resolution. Absolute elevations are formed in double by the caller.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "core/common/point.hpp"

// GCC and Clang warn that passing 32-byte vectors by value has a different ABI with and without
// AVX. Everything here is inline and used inside terrain_ingest.cpp only: no call crosses an
// ABI boundary. The warning is silenced for this header's text only (push here, pop at the
// end), so an includer's own functions are still checked.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpsabi"
#elif defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace terrastat::detail {

inline constexpr int kLanes = 8;
using vf = float __attribute__((vector_size(4 * kLanes)));
using vi = std::int32_t __attribute__((vector_size(4 * kLanes)));
using v4f = float __attribute__((vector_size(16)));

// Everything the locating pass needs, precomputed once per batch.
struct LocateParams {
  float r[9];            // map <- lidar rotation, row-major
  float x0, y0;          // lidar position relative to the window origin, metres
  float inv_res;         // cells per metre
  float nx, ny;          // window size, cells
  float r2_min, r2_max;  // range gate, m²
  float dz_lo, dz_hi;    // height band relative to the lidar, metres
  std::int32_t nxi, nyi;
  std::int32_t slot_x0, slot_y0;  // storage column/row of the window origin
  std::int32_t block_shift, blocks_x;
  // Weight terms (weight.hpp) for the whole batch.
  int weight_mode;    // 0 inverse variance, 1 paper eq. 5, 2 uniform
  float angular_var;  // dθ² + dφ², rad²
  float floor_var;    // σ_range² + σ_pos², m²
  // The edge zone (TerrainMapConfig::edge_zone_m) in cells: a position in the cell below
  // zone_lo or above zone_hi = 1 − zone_lo is near that edge.
  float zone_lo, zone_hi;
};

// Per-lane verdicts: -1 where the condition holds.
struct Located8 {
  vi ok, invalid, out_of_range, out_of_band;  // outside-map is the remainder
  vi slot, block;
  vi edges;  // the far edges of its cell (the ray leaves by) whose zone it lies in
             // (pass_stats.hpp kEdge*)
  vf dz, w;
};

inline vf splat(float v) { return vf{} + v; }
inline vi splat_i(std::int32_t v) { return vi{} + v; }

// x, y, z of four consecutive returns (the first 16 bytes of each are x, y, z, intensity),
// transposed into one 4-lane vector per coordinate.
inline void load_quad(const LidarPoint* p, v4f& x, v4f& y, v4f& z) {
  v4f a, b, c, d;
  std::memcpy(&a, &p[0], sizeof a);
  std::memcpy(&b, &p[1], sizeof b);
  std::memcpy(&c, &p[2], sizeof c);
  std::memcpy(&d, &p[3], sizeof d);
  const v4f ab_lo = __builtin_shufflevector(a, b, 0, 4, 1, 5);  // ax bx ay by
  const v4f cd_lo = __builtin_shufflevector(c, d, 0, 4, 1, 5);  // cx dx cy dy
  const v4f ab_hi = __builtin_shufflevector(a, b, 2, 6, 3, 7);  // az bz ai bi
  const v4f cd_hi = __builtin_shufflevector(c, d, 2, 6, 3, 7);
  x = __builtin_shufflevector(ab_lo, cd_lo, 0, 1, 4, 5);
  y = __builtin_shufflevector(ab_lo, cd_lo, 2, 3, 6, 7);
  z = __builtin_shufflevector(ab_hi, cd_hi, 0, 1, 4, 5);
}

inline vf join(v4f lo, v4f hi) { return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7); }

// x, y, z of eight consecutive returns.
inline void load_oct(const LidarPoint* p, vf& x, vf& y, vf& z) {
  v4f x0, y0, z0, x1, y1, z1;
  load_quad(p, x0, y0, z0);
  load_quad(p + 4, x1, y1, z1);
  x = join(x0, x1);
  y = join(y0, y1);
  z = join(z0, z1);
}

inline Located8 locate_oct(const LocateParams& k, const vf& x, const vf& y, const vf& z) {
  Located8 q{};  // every member is assigned below; the zeroing folds away
  const vf rr = x * x + y * y + z * z;
  // NaN fails every comparison; infinities square to inf. Both are "invalid".
  const vi finite = rr < __builtin_inff();
  const vi in_range = (rr >= k.r2_min) & (rr <= k.r2_max);
  const vf dz = k.r[6] * x + k.r[7] * y + k.r[8] * z;
  const vi in_band = (dz >= k.dz_lo) & (dz <= k.dz_hi);
  const vf rx = k.r[0] * x + k.r[1] * y + k.r[2] * z;  // the ray, map frame
  const vf ry = k.r[3] * x + k.r[4] * y + k.r[5] * z;
  const vf lx = (rx + k.x0) * k.inv_res;
  const vf ly = (ry + k.y0) * k.inv_res;
  const vi inside = (lx >= 0.0F) & (lx < k.nx) & (ly >= 0.0F) & (ly < k.ny);
  q.invalid = ~finite;
  q.out_of_range = finite & ~in_range;
  q.out_of_band = finite & in_range & ~in_band;
  q.ok = finite & in_range & in_band & inside;
  // Lanes that failed are zeroed before the conversion: converting NaN or a huge float to
  // an integer is undefined. (A zeroed lane then names the origin's slot, harmlessly.)
  const vf lx_ok = __builtin_bit_cast(vf, __builtin_bit_cast(vi, lx) & q.ok);
  const vf ly_ok = __builtin_bit_cast(vf, __builtin_bit_cast(vi, ly) & q.ok);
  const vi ix = __builtin_convertvector(lx_ok, vi);
  const vi iy = __builtin_convertvector(ly_ok, vi);
  vi sx = ix + k.slot_x0;
  vi sy = iy + k.slot_y0;
  sx -= (sx >= k.nxi) & k.nxi;
  sy -= (sy >= k.nyi) & k.nyi;
  q.slot = sy * k.nxi + sx;
  q.block = (sy >> k.block_shift) * k.blocks_x + (sx >> k.block_shift);
  // The position within the cell, lx − ix, is exact in float (ix ≤ lx < ix + 1 ≤ 2²⁴).
  // Rejected lanes (zeroed) give any verdict, never read.
  const vf fx = lx_ok - __builtin_convertvector(ix, vf);
  const vf fy = ly_ok - __builtin_convertvector(iy, vf);
  // Only the edges the ray crosses going out (its far edges): a return near the edge it
  // came in by is on the cell's own side of any face there.
  q.edges = ((fx < k.zone_lo) & (rx < 0.0F) & 1) | ((fx > k.zone_hi) & (rx > 0.0F) & 2) |
            ((fy < k.zone_lo) & (ry < 0.0F) & 4) | ((fy > k.zone_hi) & (ry > 0.0F) & 8);
  q.dz = dz;
  // The weight of weight.hpp's point_weight, in float (relative error ~1e-7): one vector
  // division for eight returns instead of eight scalar ones. Rejected lanes may hold any
  // value; they are never read.
  const vf var = rr * k.angular_var + k.floor_var;
  if (k.weight_mode == 0) {
    q.w = 1.0F / var;
  } else if (k.weight_mode == 1) {
    vf root{};
    for (int i = 0; i < kLanes; ++i) {
      root[i] = __builtin_sqrtf(var[i]);
    }
    q.w = 1.0F / root;
  } else {
    q.w = splat(1.0F);
  }
  return q;
}

// Stores the accepted lanes of q (ok = -1), in lane order, at the front of each output array
// and returns how many there are. All kLanes entries of each array may be written.
#if defined(__AVX2__)
// x86-64-v3: one permutation per field from a 256-entry table of lane indices (2 KB),
// instead of a scalar store per lane and field.
inline constexpr std::array<std::uint64_t, 256> kCompactLanes = [] {
  std::array<std::uint64_t, 256> t{};
  for (std::size_t m = 0; m < 256; ++m) {
    std::uint64_t packed = 0;
    std::size_t k = 0;
    for (std::uint64_t lane = 0; lane < 8; ++lane) {
      if (((m >> lane) & 1U) != 0) {
        packed |= lane << (8 * k++);
      }
    }
    t[m] = packed;
  }
  return t;
}();

inline std::size_t compact_oct(const Located8& q, const vi& index, std::int32_t* index_out,
                               std::int32_t* slot_out, std::int32_t* block_out,
                               std::int32_t* edges_out, float* dz_out, float* w_out) noexcept {
  const auto mask = static_cast<unsigned>(_mm256_movemask_ps(__builtin_bit_cast(__m256, q.ok)));
  const __m256i perm =
      _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(kCompactLanes[mask])));
  const auto put_i = [&](const vi& v, std::int32_t* out) {
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out),
                        _mm256_permutevar8x32_epi32(__builtin_bit_cast(__m256i, v), perm));
  };
  const auto put_f = [&](const vf& v, float* out) {
    _mm256_storeu_ps(out, _mm256_permutevar8x32_ps(__builtin_bit_cast(__m256, v), perm));
  };
  put_i(index, index_out);
  put_i(q.slot, slot_out);
  put_i(q.block, block_out);
  put_i(q.edges, edges_out);
  put_f(q.dz, dz_out);
  put_f(q.w, w_out);
  return static_cast<std::size_t>(__builtin_popcount(mask));
}
#else
// Portable: every lane is written at the current count, which advances only for accepted
// lanes (no branch per lane).
inline std::size_t compact_oct(const Located8& q, const vi& index, std::int32_t* index_out,
                               std::int32_t* slot_out, std::int32_t* block_out,
                               std::int32_t* edges_out, float* dz_out, float* w_out) noexcept {
  std::size_t n = 0;
  for (int lane = 0; lane < kLanes; ++lane) {
    index_out[n] = index[lane];
    slot_out[n] = q.slot[lane];
    block_out[n] = q.block[lane];
    edges_out[n] = q.edges[lane];
    dz_out[n] = q.dz[lane];
    w_out[n] = q.w[lane];
    n += static_cast<std::size_t>(q.ok[lane] & 1);
  }
  return n;
}
#endif

}  // namespace terrastat::detail

#if defined(__clang__)
#pragma clang diagnostic pop
#elif defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
