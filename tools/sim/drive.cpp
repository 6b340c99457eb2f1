#include "tools/sim/drive.hpp"

#include <cmath>

namespace terrastat::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

Pose truth_at(const Scene& scene, double s, TimeNs t) {
  Pose p;
  p.t_ns = t;
  p.x = s;
  p.y = 0.0;
  p.z = scene.ground(s, 0.0);
  const double ds = 0.5;
  p.pitch = -std::atan((scene.ground(s + ds, 0.0) - scene.ground(s - ds, 0.0)) / (2 * ds));
  p.yaw = 0.0;
  return p;
}

Sequence simulate_drive(const Scene& scene, const LidarModel& lidar, const DriveConfig& cfg) {
  Sequence seq;
  seq.mount = Extrinsic{0.0, 0.0, cfg.lidar_height_m, 0.0, 0.0, 0.0};
  std::mt19937_64 rng(cfg.seed);
  std::normal_distribution<double> att(0.0, cfg.ins_attitude_sigma_rad);
  std::normal_distribution<double> pos(0.0, cfg.ins_position_sigma_m);
  const double sector_s = 1.0 / (cfg.spin_hz * cfg.sectors_per_revolution);
  const auto n = static_cast<long>(cfg.length_m / cfg.speed_mps / sector_s);
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * sector_s;
    const auto t_ns = static_cast<TimeNs>(std::llround(t * 1e9));
    Batch b;
    b.truth = truth_at(scene, cfg.speed_mps * t, t_ns);
    b.reported = b.truth;
    b.reported.roll += att(rng);
    b.reported.pitch += att(rng);
    b.reported.z += pos(rng);
    b.reported.sigma = PoseSigma{cfg.ins_position_sigma_m,   cfg.ins_position_sigma_m,
                                 cfg.ins_position_sigma_m,   cfg.ins_attitude_sigma_rad,
                                 cfg.ins_attitude_sigma_rad, cfg.ins_attitude_sigma_rad};
    const int k = static_cast<int>(i % cfg.sectors_per_revolution);
    const double az0 = 2 * kPi * k / cfg.sectors_per_revolution - kPi;
    cast_sector(scene, lidar, b.truth, seq.mount, az0, az0 + 2 * kPi / cfg.sectors_per_revolution,
                t_ns, rng, b.points);
    seq.batches.push_back(std::move(b));
  }
  return seq;
}

}  // namespace terrastat::sim
