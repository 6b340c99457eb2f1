#include <cmath>

#include "tools/io/cloud.hpp"

namespace terrastat::io {

bool cloud_format_of(const std::string& path, CloudFormat& out) {
  const auto ends = [&](const char* ext) {
    const std::string e(ext);
    if (path.size() < e.size()) {
      return false;
    }
    for (std::size_t i = 0; i < e.size(); ++i) {
      const char c = path[path.size() - e.size() + i];
      if ((c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c) != e[i]) {
        return false;
      }
    }
    return true;
  };
  if (ends(".bin")) {
    out = CloudFormat::kKittiBin;
  } else if (ends(".pcd")) {
    out = CloudFormat::kPcd;
  } else if (ends(".ply")) {
    out = CloudFormat::kPly;
  } else if (ends(".csv")) {
    out = CloudFormat::kCsv;
  } else {
    return false;
  }
  return true;
}

std::string read_cloud(const std::string& path, CloudFormat format, Cloud& out) {
  out = Cloud{};
  switch (format) {
    case CloudFormat::kKittiBin:
      return read_kitti_bin(path, out);
    case CloudFormat::kPcd:
      return read_pcd(path, out);
    case CloudFormat::kPly:
      return read_ply(path, out);
    case CloudFormat::kCsv:
      return read_csv_cloud(path, out);
  }
  return path + ": unknown cloud format";
}

void add_point(Cloud& out, double x, double y, double z, double intensity, double t_s) {
  // A float coordinate that overflows is as unusable as a NaN one.
  constexpr double kMaxAbs = 1e6;  // metres; no lidar return is a thousand km away
  const bool ok = std::abs(x) <= kMaxAbs && std::abs(y) <= kMaxAbs && std::abs(z) <= kMaxAbs &&
                  std::isfinite(t_s) && std::abs(t_s) <= 1e3;
  if (!ok) {
    ++out.non_finite;
    return;
  }
  LidarPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  p.intensity = std::isfinite(intensity) ? static_cast<float>(intensity) : 0.0F;
  p.t_ns = static_cast<TimeNs>(std::llround(t_s * 1e9));
  p.azimuth_rad = static_cast<float>(std::atan2(-y, x));
  out.points.push_back(p);
}

}  // namespace terrastat::io
