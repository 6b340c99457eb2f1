#pragma once
// Point/pose sequence files (.tsq): what a replay feeds the maps. Little-endian, version 2:
//   header  "TSTATSEQ", u32 version = 2, u32 flags = 0, the lidar mount (6 doubles: x y z
//           in metres, roll pitch yaw in radians), CRC-32 (ISO-HDLC) of the 64 bytes before;
//   batches "BTCH", u32 n, the pose the INS reported, the true pose (ground truth, for
//           evaluation; each pose: i64 t_ns then 12 doubles), n 32-byte LidarPoint records,
//           CRC-32 of the batch;
//   end     "TEND", u32 number of batches, CRC-32 of those 8 bytes.
// Every byte that can change a result is under a checksum, and the end record makes a file
// cut at a batch boundary detectable. A reader refuses a damaged, truncated or
// implausible file (non-finite mount or pose, more than kMaxPointsPerBatch points) with
// the reason; version 1 files (no header checksum, no end record) are refused as such.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/common/byte_io.hpp"
#include "core/common/point.hpp"
#include "core/common/pose.hpp"

namespace terrastat::sim {

inline constexpr std::size_t kMaxPointsPerBatch = std::size_t{1} << 22;

struct Batch {
  Pose reported;
  Pose truth;
  std::vector<LidarPoint> points;
};

struct Sequence {
  Extrinsic mount;
  std::vector<Batch> batches;
};

// Writes the whole sequence to `sink`; false on a refused write or an unencodable sequence
// (a batch over kMaxPointsPerBatch). The caller commits (hal/storage AtomicFileSink).
bool encode_sequence(const Sequence& seq, ByteSink& sink);

// Empty string on success, else the reason. `out` is filled only as far as it was read.
std::string decode_sequence(ByteSource& source, Sequence& out);

// File forms: written atomically (temporary file in the same folder, renamed only when
// complete, so an existing file is never harmed); read from a regular file only.
std::string write_sequence(const Sequence& seq, const std::string& path);
std::string read_sequence(const std::string& path, Sequence& out);

}  // namespace terrastat::sim
