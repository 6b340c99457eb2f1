#pragma once
// One scan of points read from a file in another tool's format, for `terrastat ingest`
// (docs/point-clouds.md). Small readers of our own rather than PCL: PCD and PLY as used
// for lidar scans are a header and a table, and libpcl-dev would add hundreds of MiB of
// dependencies (Boost, VTK, FLANN) to the build and the cross build for that.
//
// Every reader: the file must be a regular file within kMaxCloudFileBytes and hold at
// most kMaxCloudPoints points; every header field and every byte count is checked; an
// error is one string naming the file and the cause. Points with a non-finite coordinate
// (organised PCD clouds mark "no return" with NaN) are dropped and counted, never mapped.
// Allocates; not for real-time paths.
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/point.hpp"

namespace terrastat::io {

// As the .tsq format's batch bound (tools/sim/sequence_file.hpp): a scan is one batch.
inline constexpr std::size_t kMaxCloudPoints = std::size_t{1} << 22U;

struct Cloud {
  // Sensor frame (x forward, y left, z up), metres. t_ns: the point's time relative to the
  // scan's own time (its pose's), when the format carries one (has_time); else 0.
  std::vector<LidarPoint> points;
  bool has_time = false;
  std::uint64_t non_finite = 0;  // points dropped: a NaN or infinite x, y, z or time
};

enum class CloudFormat : std::uint8_t { kKittiBin, kPcd, kPly, kCsv };

// From the file name's extension (.bin, .pcd, .ply, .csv); false when it is none of them.
bool cloud_format_of(const std::string& path, CloudFormat& out);

// Empty string on success, else "PATH: reason". `out` is replaced.
std::string read_cloud(const std::string& path, CloudFormat format, Cloud& out);

// The readers, one file each (kitti_bin.cpp, pcd.cpp, ply.cpp, csv_cloud.cpp).
// KITTI velodyne: little-endian float32 records x, y, z, reflectance (0..1).
std::string read_kitti_bin(const std::string& path, Cloud& out);
// PCD v0.7 (and 0.6 without VIEWPOINT): DATA ascii or binary; fields x y z, optional
// intensity, optional time (F: seconds) or t (U: nanoseconds, Ouster's convention).
// binary_compressed is refused as such.
std::string read_pcd(const std::string& path, Cloud& out);
// PLY 1.0: format ascii or binary_little_endian; element vertex with properties x y z,
// optional intensity, optional time (seconds); other elements after vertex are ignored.
std::string read_ply(const std::string& path, Cloud& out);
// CSV: x,y,z[,t] (t in seconds), an optional header line naming them.
std::string read_csv_cloud(const std::string& path, Cloud& out);

// Appends a point read from a file to `out` unless a value is not finite (then counted).
// t_s: seconds relative to the scan's time, or 0 without time.
void add_point(Cloud& out, double x, double y, double z, double intensity, double t_s);

}  // namespace terrastat::io
