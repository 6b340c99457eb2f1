#include "tools/sim/world_drive.hpp"

#include <cmath>

#include "core/terrain/rotation.hpp"

namespace terrastat::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Casts the rays of one batch. Spinning: azimuths [az0, az1); line: the whole fan of every
// scanner. Sensor-frame points (the mount is unrotated; a line scanner's pitch is in its ray
// directions), each stamped t0 + its firing offset.
void cast_batch(const World& world, const SensorModel& s, const Pose& truth, double az0, double az1,
                TimeNs t0, double batch_s, std::mt19937_64& rng, std::vector<LidarPoint>& out) {
  const Mat3 r = rotation_zyx(truth.roll, truth.pitch, truth.yaw);
  const double h = s.mount_height_m;
  const double o[3] = {truth.x + r[2] * h, truth.y + r[5] * h, truth.z + r[8] * h};
  std::normal_distribution<double> noise(0.0, s.range_sigma_m);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const bool line = s.kind == SensorModel::Kind::kLine;
  const double lo = line ? -0.5 * s.fan_rad : az0;
  const double hi = line ? 0.5 * s.fan_rad + 1e-9 : az1;
  for (double az = lo; az < hi; az += s.azimuth_step_rad) {
    const double frac = (az - lo) / (hi - lo);
    const auto t_ns = t0 + static_cast<TimeNs>(std::llround(frac * batch_s * 1e9));
    for (std::size_t b = 0; b < s.elevations_rad.size(); ++b) {
      const double el = s.elevations_rad[b];
      // Spinning: a cone of elevation el. Line: a fan in a plane pitched down by −el.
      double v[3];
      if (line) {
        const double c = std::cos(-el);
        const double sn = std::sin(-el);
        v[0] = std::cos(az) * c;
        v[1] = std::sin(az);
        v[2] = -std::cos(az) * sn;
      } else {
        v[0] = std::cos(el) * std::cos(az);
        v[1] = std::cos(el) * std::sin(az);
        v[2] = std::sin(el);
      }
      double d[3];
      for (std::size_t i = 0; i < 3; ++i) {
        d[i] = r[3 * i] * v[0] + r[3 * i + 1] * v[1] + r[3 * i + 2] * v[2];
      }
      const double dist = world.cast(o, d, s.max_range_m, rng);
      if (dist < s.min_range_m || u(rng) < s.dropout) {
        continue;
      }
      const double m = dist + noise(rng);
      LidarPoint p;
      p.x = static_cast<float>(m * v[0]);
      p.y = static_cast<float>(m * v[1]);
      p.z = static_cast<float>(m * v[2]);
      p.intensity = 100.0F;
      p.t_ns = t_ns;
      p.laser = static_cast<std::uint8_t>(b);
      p.ring = static_cast<std::uint8_t>(b);
      p.azimuth_rad = static_cast<float>(az);
      out.push_back(p);
    }
  }
}

}  // namespace

Pose ground_pose(const World& world, double x, double y, double heading) {
  Pose p;
  p.x = x;
  p.y = y;
  p.z = world.natural_ground(x, y);
  p.yaw = heading;
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  constexpr double kHalf = 0.8;  // half the wheelbase / track the vehicle rests on
  const double along = world.natural_ground(x + kHalf * c, y + kHalf * s) -
                       world.natural_ground(x - kHalf * c, y - kHalf * s);
  const double left = world.natural_ground(x - kHalf * s, y + kHalf * c) -
                      world.natural_ground(x + kHalf * s, y - kHalf * c);
  p.pitch = -std::atan(along / (2 * kHalf));  // nose up is negative pitch (Ry convention)
  p.roll = std::atan(left / (2 * kHalf));     // left side up positive
  return p;
}

Sequence simulate_world_drive(const World& world, const SensorModel& sensor,
                              const InsErrorModel& ins, const DrivePlan& plan) {
  Sequence seq;
  seq.mount = Extrinsic{0.0, 0.0, sensor.mount_height_m, 0.0, 0.0, 0.0};
  std::mt19937_64 rng(plan.seed);
  std::mt19937_64 ins_rng(plan.seed ^ 0x9e3779b97f4a7c15ULL);
  const bool line = sensor.kind == SensorModel::Kind::kLine;
  const int per_rev = line ? 1 : sensor.sectors_per_revolution;
  const double batch_s = 1.0 / (sensor.rate_hz * per_rev);
  const double duration =
      plan.length_m > 0.0 ? plan.length_m / plan.speed_mps : plan.revolutions / sensor.rate_hz;
  const auto n = static_cast<long>(std::llround(duration / batch_s));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double bias_roll = 0.0;
  double bias_pitch = 0.0;
  const double reported = ins.reported();
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * batch_s;
    const auto t_ns = static_cast<TimeNs>(std::llround(t * 1e9));
    const double s = plan.length_m > 0.0 ? plan.speed_mps * t : 0.0;
    Batch b;
    b.truth = ground_pose(world, plan.x0 + s * std::cos(plan.heading_rad),
                          plan.y0 + s * std::sin(plan.heading_rad), plan.heading_rad);
    b.truth.t_ns = t_ns;
    b.reported = b.truth;
    double er = 0.0;
    double ep = 0.0;
    if (ins.kind == InsErrorModel::Kind::kUniform) {
      er = ins.a_rad * uni(ins_rng);
      ep = ins.a_rad * uni(ins_rng);
    } else if (ins.kind == InsErrorModel::Kind::kNormal) {
      er = ins.a_rad * gauss(ins_rng);
      ep = ins.a_rad * gauss(ins_rng);
    }
    const double walk = ins.bias_walk_rad_per_sqrt_s * std::sqrt(batch_s);
    bias_roll += walk * gauss(ins_rng);
    bias_pitch += walk * gauss(ins_rng);
    b.reported.roll += er + bias_roll;
    b.reported.pitch += ep + bias_pitch;
    b.reported.z += ins.position_sigma_m * gauss(ins_rng);
    const double ps = ins.position_sigma_m > 0.0 ? ins.position_sigma_m : 0.005;
    b.reported.sigma = PoseSigma{ps, ps, ps, reported, reported, reported};
    const int k = static_cast<int>(i % per_rev);
    const double az0 = 2 * kPi * k / per_rev - kPi;
    cast_batch(world, sensor, b.truth, az0, az0 + 2 * kPi / per_rev, t_ns, batch_s, rng, b.points);
    seq.batches.push_back(std::move(b));
  }
  return seq;
}

}  // namespace terrastat::sim
