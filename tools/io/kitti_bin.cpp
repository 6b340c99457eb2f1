// KITTI velodyne scans (.bin): n records of four little-endian float32, x y z in metres in
// the Velodyne frame (x forward, y left, z up: already terrastat's sensor frame) and the
// reflectance in 0..1, which is scaled to the 0..255 of LidarPoint::intensity. No header,
// no time: a file whose size is not a multiple of 16 bytes is truncated or not a scan.
#include <bit>
#include <cstring>

#include "tools/io/cloud.hpp"
#include "tools/io/read_bounded.hpp"

namespace terrastat::io {

std::string read_kitti_bin(const std::string& path, Cloud& out) {
  std::vector<char> bytes;
  if (auto err = read_bounded(path, kMaxCloudFileBytes, bytes); !err.empty()) {
    return err;
  }
  constexpr std::size_t kRecord = 16;
  if (bytes.empty()) {
    return path + ": empty scan";
  }
  if (bytes.size() % kRecord != 0) {
    return path + ": " + std::to_string(bytes.size()) +
           " bytes is not a whole number of 16-byte points (truncated, or not a KITTI scan)";
  }
  const std::size_t n = bytes.size() / kRecord;
  if (n > kMaxCloudPoints) {
    return path + ": more than " + std::to_string(kMaxCloudPoints) + " points";
  }
  static_assert(sizeof(float) == 4 && std::endian::native == std::endian::little,
                "records are copied as they are on disk");
  out.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    float v[4];
    std::memcpy(v, bytes.data() + i * kRecord, kRecord);
    add_point(out, v[0], v[1], v[2], static_cast<double>(v[3]) * 255.0, 0.0);
  }
  return {};
}

}  // namespace terrastat::io
