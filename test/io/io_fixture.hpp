#pragma once
// Test-side writers of other tools' formats (written here from their specifications, not
// with tools/io, so a reader's mistake is not repeated by its writer) and a comparison of
// two terrain map files cell by cell. Test-only; allocates freely.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/common/pose.hpp"
#include "tools/sim/sequence_file.hpp"

namespace terrastat::test {

// kPcdTimed: binary PCD with a float `time` field of `time_s` on every point.
enum class CloudKind { kKittiBin, kPcdAscii, kPcdBinary, kPlyAscii, kPlyBinary, kCsv, kPcdTimed };
enum class PoseKind { kKitti, kKittiCalib, kTum, kCsvQuat, kCsvRpy };

// The lidar's pose in the map frame for batch b: vehicle pose · mount.
Eigen::Isometry3d lidar_in_map(const Pose& vehicle, const Extrinsic& mount);

// One file per batch, named scan_NNNNNN.ext, in `dir`; returns the paths in order.
std::vector<std::string> write_clouds(const sim::Sequence& seq, CloudKind kind,
                                      const std::filesystem::path& dir, float time_s = 0.0F);

// The trajectory as a pose file (and, for kKittiCalib, `calib` with a non-trivial Tr).
// `shift_east_m` moves pose `shift_index` (negative control).
void write_poses(const sim::Sequence& seq, PoseKind kind, const std::filesystem::path& path,
                 const std::filesystem::path& calib, double shift_east_m = 0.0,
                 std::size_t shift_index = 0);

// "X,Y,Z,R,P,Y" in metres and degrees of the mount (as --mount takes it).
std::string mount_arg(const Extrinsic& m);

// Cell-by-cell comparison of two terrain map files. The map locates and weights returns in
// float (core/terrain/locate_simd.hpp): a pose that reached it through another route (a
// rotation matrix or quaternion and back, a few double ulps off) places a return a little
// differently, and a return on a cell edge may land in the neighbour. So: cells with the same
// count must agree (mean within tol_m, variance within tol_m², weight within 1e-5
// relative, float weights), else `differing`; cells whose counts differ are explained by
// returns that crossed an edge, `moved_returns` = Σ|Δn| / 2, which the caller bounds.
struct MapDiff {
  std::string error;                // load failure or different grids
  std::size_t known_a = 0;          // cells with returns
  std::uint64_t returns_a = 0;      // Σ n
  std::size_t count_cells = 0;      // cells whose counts differ
  std::uint64_t moved_returns = 0;  // Σ |Δn| / 2 (rounded up)
  std::size_t differing = 0;        // same count, different statistics
  double max_mean_diff_m = 0.0;
};
MapDiff compare_terrain_files(const std::string& a, const std::string& b, double tol_m);

}  // namespace terrastat::test
