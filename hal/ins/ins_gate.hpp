#pragma once
// The gate between the INS and the pose history: validates each solution (finite, physically
// plausible, INS status in the configured good set, sigmas present and sane, time moving
// forward), converts it to a terrastat::Pose in the local ENU map frame (origin = first
// accepted position) and pushes it into a PoseSink (a PoseHistory, or the firmware's pose
// ring, so that the history is owned by the task that reads it). Every rejection is counted by
// cause; nothing rejected reaches the history. No allocation after construction.
#include <cstdint>
#include <optional>

#include "core/common/pose.hpp"
#include "hal/ins/geodetic.hpp"
#include "hal/ins/ins_sample.hpp"
#include "hal/ins/novatel_messages.hpp"
#include "hal/ins/pose_history.hpp"
#include "hal/ins/pose_sink.hpp"

namespace terrastat::hal::ins {

struct InsGateConfig {
  // Bit n set: INS status n is good enough for the map. Default INS_SOLUTION_GOOD only.
  std::uint32_t good_status_mask = 1U << 3U;
  double max_speed_mps = 70.0;
  double min_height_m = -500.0;
  double max_height_m = 9000.0;
  double max_position_sigma_m = 50.0;
  double max_attitude_sigma_deg = 20.0;
  // INSPVA/INSPVAS carry no sigmas: use the last INSSTDEV if it is at most this old.
  TimeNs max_stdev_age_ns = 3 * kNsPerS;
};

struct InsGateStats {
  std::uint64_t accepted = 0;
  std::uint64_t rejected_status = 0;
  std::uint64_t rejected_non_finite = 0;
  std::uint64_t rejected_out_of_range = 0;  // position, speed, attitude or sigma implausible
  std::uint64_t rejected_no_sigma = 0;
  std::uint64_t rejected_time_backwards = 0;  // not after the newest accepted sample
  std::uint64_t rejected_history = 0;         // history refused it for another reason
  std::uint64_t stdev_updates = 0;
  std::uint64_t stdev_rejected = 0;
  std::uint64_t status_changes = 0;
};

enum class GateResult : std::uint8_t {
  kAccepted,
  kIgnored,  // message carries no pose (counted by the caller's decode stats)
  kStatus,
  kNonFinite,
  kOutOfRange,
  kNoSigma,
  kTimeBackwards,
  kHistory,
  kStdevStored,
  kStdevRejected,
};

class InsGate {
 public:
  InsGate(const InsGateConfig& config, PoseSink& sink) noexcept : config_(config), sink_(sink) {}

  GateResult on_message(const novatel::Message& message) noexcept;
  GateResult on_sample(const InsSample& sample) noexcept;

  [[nodiscard]] const InsGateStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const std::optional<LocalEnu>& frame() const noexcept { return frame_; }
  [[nodiscard]] std::uint32_t last_status() const noexcept { return last_status_; }

 private:
  GateResult on_stdev(const novatel::InsStdev& s, TimeNs t_gps_ns) noexcept;
  GateResult check(const InsSample& s) noexcept;
  [[nodiscard]] bool sigma_sane(const std::array<float, 9>& sigma) const noexcept;
  [[nodiscard]] Pose to_pose(const InsSample& s, const std::array<float, 9>& sigma) noexcept;

  InsGateConfig config_;
  PoseSink& sink_;
  bool have_accepted_ = false;
  TimeNs last_accepted_ns_ = 0;  // time of the newest pose the sink took
  InsGateStats stats_;
  std::optional<LocalEnu> frame_;
  bool have_status_ = false;
  std::uint32_t last_status_ = 0;
  bool have_stdev_ = false;
  TimeNs stdev_t_ns_ = 0;
  std::array<float, 9> stdev_{};
};

}  // namespace terrastat::hal::ins
