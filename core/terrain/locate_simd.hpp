#pragma once
// Locating pass of TerrainMap ingest, four returns at a time with GCC/Clang vector
// extensions, which lower to SSE2 on x86-64 and to NEON on aarch64 (the ECU) from one
// source. Coordinates relative to the lidar are computed in float: the returns arrive as
// float, and a rotation in float adds at most ~1e-7 of the range (7 µm at 120 m), far below
// the sensor's 2-4 mm distance resolution. Absolute elevations are formed in double.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/common/point.hpp"

namespace terrastat::detail {

using v4f = float __attribute__((vector_size(16)));
using v4i = std::int32_t __attribute__((vector_size(16)));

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
};

// Per-lane verdicts: -1 where the condition holds.
struct LocatedQuad {
  v4i ok, invalid, out_of_range, out_of_band;  // outside-map is the remainder
  v4i slot, block;
  v4f dz, r2;
};

inline v4f splat(float v) { return v4f{v, v, v, v}; }
inline v4i splat_i(std::int32_t v) { return v4i{v, v, v, v}; }

// Loads x, y, z of four consecutive returns (the first 16 bytes of each is x, y, z,
// intensity) and transposes them into one vector per coordinate.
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

inline LocatedQuad locate_quad(const LocateParams& k, v4f x, v4f y, v4f z) {
  LocatedQuad q;
  const v4f rr = x * x + y * y + z * z;
  // NaN fails every comparison; infinities square to inf. Both are "invalid".
  const v4i finite = rr < splat(__builtin_inff());
  const v4i in_range = (rr >= splat(k.r2_min)) & (rr <= splat(k.r2_max));
  const v4f dz = splat(k.r[6]) * x + splat(k.r[7]) * y + splat(k.r[8]) * z;
  const v4i in_band = (dz >= splat(k.dz_lo)) & (dz <= splat(k.dz_hi));
  const v4f lx =
      (splat(k.r[0]) * x + splat(k.r[1]) * y + splat(k.r[2]) * z + splat(k.x0)) * splat(k.inv_res);
  const v4f ly =
      (splat(k.r[3]) * x + splat(k.r[4]) * y + splat(k.r[5]) * z + splat(k.y0)) * splat(k.inv_res);
  const v4i inside =
      (lx >= splat(0.0F)) & (lx < splat(k.nx)) & (ly >= splat(0.0F)) & (ly < splat(k.ny));
  q.invalid = ~finite;
  q.out_of_range = finite & ~in_range;
  q.out_of_band = finite & in_range & ~in_band;
  q.ok = finite & in_range & in_band & inside;
  // Lanes that failed are zeroed before the conversion: converting NaN or a huge float to
  // an integer is undefined. (A zeroed lane then names the origin's slot, harmlessly.)
  const v4i ix =
      __builtin_convertvector(__builtin_bit_cast(v4f, __builtin_bit_cast(v4i, lx) & q.ok), v4i);
  const v4i iy =
      __builtin_convertvector(__builtin_bit_cast(v4f, __builtin_bit_cast(v4i, ly) & q.ok), v4i);
  v4i sx = ix + splat_i(k.slot_x0);
  v4i sy = iy + splat_i(k.slot_y0);
  sx -= (sx >= splat_i(k.nxi)) & splat_i(k.nxi);
  sy -= (sy >= splat_i(k.nyi)) & splat_i(k.nyi);
  q.slot = sy * splat_i(k.nxi) + sx;
  q.block = (sy >> k.block_shift) * splat_i(k.blocks_x) + (sx >> k.block_shift);
  q.dz = dz;
  q.r2 = rr;
  return q;
}

}  // namespace terrastat::detail
