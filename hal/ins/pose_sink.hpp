#pragma once
// Where the INS gate puts the poses it accepts. PoseHistory is one (a single-threaded
// tool or test owns gate and history together); the firmware's is a ring of poses, so the
// INS task never writes the history the map task reads (pipeline/pose_ring.hpp).
#include <cstdint>

#include "core/common/pose.hpp"

namespace terrastat::hal::ins {

enum class PushResult : std::uint8_t { kOk, kNotIncreasing, kInvalid, kFull };

class PoseSink {
 public:
  PoseSink() = default;
  PoseSink(const PoseSink&) = default;
  PoseSink& operator=(const PoseSink&) = default;
  PoseSink(PoseSink&&) = default;
  PoseSink& operator=(PoseSink&&) = default;
  virtual ~PoseSink() = default;
  // Called on the INS task with poses in strictly increasing time. Must not allocate or
  // block; anything but kOk is counted by the gate as rejected_history.
  virtual PushResult push(const Pose& pose) noexcept = 0;
};

}  // namespace terrastat::hal::ins
