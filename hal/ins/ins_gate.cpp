#include "hal/ins/ins_gate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hal/ins/attitude.hpp"
#include "hal/ins/time_base.hpp"

namespace terrastat::hal::ins {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool all_finite(const InsSample& s) {
  const double v[] = {s.latitude_deg, s.longitude_deg, s.height_ellipsoid_m,
                      s.north_mps,    s.east_mps,      s.up_mps,
                      s.roll_deg,     s.pitch_deg,     s.azimuth_deg};
  return std::all_of(std::begin(v), std::end(v), [](double d) { return std::isfinite(d); });
}

}  // namespace

bool sample_from_pva(const novatel::InsPva& pva, InsSample& out) noexcept {
  const auto t = gps_time_ns(pva.week, pva.seconds);
  if (!t) {
    return false;
  }
  out.t_gps_ns = *t;
  out.latitude_deg = pva.latitude_deg;
  out.longitude_deg = pva.longitude_deg;
  // INSPVAX reports height above mean sea level plus the undulation; INSPVA(S) leave the
  // undulation at 0 and report ellipsoidal height.
  out.height_ellipsoid_m = pva.height_m + static_cast<double>(pva.undulation_m);
  out.north_mps = pva.north_mps;
  out.east_mps = pva.east_mps;
  out.up_mps = pva.up_mps;
  out.roll_deg = pva.roll_deg;
  out.pitch_deg = pva.pitch_deg;
  out.azimuth_deg = pva.azimuth_deg;
  out.ins_status = pva.ins_status;
  out.has_sigma = pva.has_sigma;
  out.sigma = pva.sigma;
  return true;
}

GateResult InsGate::on_message(const novatel::Message& message) noexcept {
  if (const auto* pva = std::get_if<novatel::InsPva>(&message.body)) {
    InsSample s;
    if (!sample_from_pva(*pva, s)) {
      ++stats_.rejected_out_of_range;
      return GateResult::kOutOfRange;
    }
    return on_sample(s);
  }
  if (const auto* sd = std::get_if<novatel::InsStdev>(&message.body)) {
    const auto t = gps_time_from_ms(message.header.week, message.header.ms_of_week);
    if (!t) {
      ++stats_.stdev_rejected;
      return GateResult::kStdevRejected;
    }
    return on_stdev(*sd, *t);
  }
  return GateResult::kIgnored;
}

bool InsGate::sigma_sane(const std::array<float, 9>& sigma) const noexcept {
  for (std::size_t i = 0; i < sigma.size(); ++i) {
    const auto v = static_cast<double>(sigma[i]);
    const double limit = i < 3   ? config_.max_position_sigma_m
                         : i < 6 ? config_.max_speed_mps
                                 : config_.max_attitude_sigma_deg;
    if (!std::isfinite(v) || v < 0.0 || v > limit) {
      return false;
    }
  }
  return true;
}

GateResult InsGate::on_stdev(const novatel::InsStdev& s, TimeNs t_gps_ns) noexcept {
  if (!sigma_sane(s.sigma)) {
    ++stats_.stdev_rejected;
    return GateResult::kStdevRejected;
  }
  have_stdev_ = true;
  stdev_t_ns_ = t_gps_ns;
  stdev_ = s.sigma;
  ++stats_.stdev_updates;
  return GateResult::kStdevStored;
}

GateResult InsGate::check(const InsSample& s) noexcept {
  if (!all_finite(s)) {
    ++stats_.rejected_non_finite;
    return GateResult::kNonFinite;
  }
  if (have_status_ && s.ins_status != last_status_) {
    ++stats_.status_changes;
  }
  have_status_ = true;
  last_status_ = s.ins_status;
  if (s.ins_status >= 32U || ((config_.good_status_mask >> s.ins_status) & 1U) == 0U) {
    ++stats_.rejected_status;
    return GateResult::kStatus;
  }
  const double speed =
      std::sqrt(s.north_mps * s.north_mps + s.east_mps * s.east_mps + s.up_mps * s.up_mps);
  const bool in_range = std::abs(s.latitude_deg) <= 90.0 && std::abs(s.longitude_deg) <= 180.0 &&
                        s.height_ellipsoid_m >= config_.min_height_m &&
                        s.height_ellipsoid_m <= config_.max_height_m &&
                        speed <= config_.max_speed_mps && std::abs(s.roll_deg) <= 180.0 &&
                        std::abs(s.pitch_deg) <= 90.0 && s.azimuth_deg >= -360.0 &&
                        s.azimuth_deg <= 360.0;
  if (!in_range) {
    ++stats_.rejected_out_of_range;
    return GateResult::kOutOfRange;
  }
  if (have_accepted_ && s.t_gps_ns <= last_accepted_ns_) {
    ++stats_.rejected_time_backwards;
    return GateResult::kTimeBackwards;
  }
  return GateResult::kAccepted;
}

Pose InsGate::to_pose(const InsSample& s, const std::array<float, 9>& sigma) noexcept {
  const Geodetic g{s.latitude_deg * kDeg, s.longitude_deg * kDeg, s.height_ellipsoid_m};
  if (!frame_) {
    frame_.emplace(g);
  }
  const Vec3 enu = frame_->to_enu(g);
  const Attitude att = attitude_from_novatel(s.roll_deg, s.pitch_deg, s.azimuth_deg);
  Pose p;
  p.t_ns = s.t_gps_ns;
  p.x = enu.x;
  p.y = enu.y;
  p.z = enu.z;
  p.roll = att.roll;
  p.pitch = att.pitch;
  p.yaw = att.yaw;
  p.sigma.north = static_cast<double>(sigma[0]);
  p.sigma.east = static_cast<double>(sigma[1]);
  p.sigma.up = static_cast<double>(sigma[2]);
  p.sigma.roll = static_cast<double>(sigma[6]) * kDeg;
  p.sigma.pitch = static_cast<double>(sigma[7]) * kDeg;
  p.sigma.yaw = static_cast<double>(sigma[8]) * kDeg;
  return p;
}

GateResult InsGate::on_sample(const InsSample& s) noexcept {
  const GateResult r = check(s);
  if (r != GateResult::kAccepted) {
    return r;
  }
  std::array<float, 9> sigma = s.sigma;
  if (!s.has_sigma) {
    if (!have_stdev_ || std::abs(s.t_gps_ns - stdev_t_ns_) > config_.max_stdev_age_ns) {
      ++stats_.rejected_no_sigma;
      return GateResult::kNoSigma;
    }
    sigma = stdev_;
  }
  if (!sigma_sane(sigma)) {
    ++stats_.rejected_out_of_range;
    return GateResult::kOutOfRange;
  }
  if (sink_.push(to_pose(s, sigma)) != PushResult::kOk) {
    ++stats_.rejected_history;
    return GateResult::kHistory;
  }
  have_accepted_ = true;
  last_accepted_ns_ = s.t_gps_ns;
  ++stats_.accepted;
  return GateResult::kAccepted;
}

}  // namespace terrastat::hal::ins
