#pragma once
// Point/pose sequence files (.tsq): what a replay feeds the maps. A header with the lidar
// mount, then batches; each batch holds the pose the INS reported, the true pose (ground
// truth, for evaluation), and the batch's sensor-frame returns, with a CRC per batch.
// Little-endian; a truncated or corrupted batch ends the read with an error.
#include <string>
#include <vector>

#include "core/common/point.hpp"
#include "core/common/pose.hpp"

namespace terrastat::sim {

struct Batch {
  Pose reported;
  Pose truth;
  std::vector<LidarPoint> points;
};

struct Sequence {
  Extrinsic mount;
  std::vector<Batch> batches;
};

// Empty string on success, else the reason.
std::string write_sequence(const Sequence& seq, const std::string& path);
std::string read_sequence(const std::string& path, Sequence& out);

}  // namespace terrastat::sim
