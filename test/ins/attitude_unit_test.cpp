// NovAtel attitude to the terrastat vehicle frame, checked against hand-computed axes.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "hal/ins/attitude.hpp"
#include "hal/ins/geodetic.hpp"

namespace ins = terrastat::hal::ins;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Axes {
  ins::Vec3 forward, left, up;  // vehicle axes in ENU
};

Axes axes_of(double roll_deg, double pitch_deg, double azimuth_deg) {
  double r[3][3];
  ins::rotation_matrix(ins::attitude_from_novatel(roll_deg, pitch_deg, azimuth_deg), r);
  return {{r[0][0], r[1][0], r[2][0]}, {r[0][1], r[1][1], r[2][1]}, {r[0][2], r[1][2], r[2][2]}};
}

void check_vec(const ins::Vec3& v, double x, double y, double z) {
  CHECK(v.x == Approx(x).margin(1e-12));
  CHECK(v.y == Approx(y).margin(1e-12));
  CHECK(v.z == Approx(z).margin(1e-12));
}

}  // namespace

TEST_CASE("level vehicle heading east: yaw 0, axes = ENU", "[ins]") {
  const auto a = ins::attitude_from_novatel(0, 0, 90);
  CHECK(a.yaw == Approx(0.0).margin(1e-15));
  const Axes ax = axes_of(0, 0, 90);
  check_vec(ax.forward, 1, 0, 0);
  check_vec(ax.left, 0, 1, 0);
  check_vec(ax.up, 0, 0, 1);
}

TEST_CASE("level vehicle heading north, north-east, west", "[ins]") {
  CHECK(ins::attitude_from_novatel(0, 0, 0).yaw == Approx(std::numbers::pi / 2));
  check_vec(axes_of(0, 0, 0).forward, 0, 1, 0);
  check_vec(axes_of(0, 0, 0).left, -1, 0, 0);  // left of north is west
  const double h = std::sqrt(0.5);
  check_vec(axes_of(0, 0, 45).forward, h, h, 0);
  check_vec(axes_of(0, 0, 45).left, -h, h, 0);
  CHECK(std::abs(ins::attitude_from_novatel(0, 0, 270).yaw) == Approx(std::numbers::pi));
  check_vec(axes_of(0, 0, 270).forward, -1, 0, 0);
}

TEST_CASE("10 deg roll right heading east: right side down", "[ins]") {
  // NovAtel roll is right-handed about the forward axis: positive lowers the right side.
  const Axes ax = axes_of(10, 0, 90);
  const double c = std::cos(10 * kDeg);
  const double s = std::sin(10 * kDeg);
  check_vec(ax.forward, 1, 0, 0);
  check_vec(ax.left, 0, c, s);  // left (north) side rises
  check_vec(ax.up, 0, -s, c);   // roof leans to the right (south)
  CHECK(ins::attitude_from_novatel(10, 0, 90).roll == Approx(10 * kDeg));
}

TEST_CASE("10 deg pitch nose-up heading east and heading north", "[ins]") {
  // NovAtel pitch is right-handed about the right axis: positive raises the nose. In the
  // terrastat frame (y left) nose-up is a negative pitch.
  const double c = std::cos(10 * kDeg);
  const double s = std::sin(10 * kDeg);
  check_vec(axes_of(0, 10, 90).forward, c, 0, s);
  check_vec(axes_of(0, 10, 0).forward, 0, c, s);
  CHECK(ins::attitude_from_novatel(0, 10, 90).pitch == Approx(-10 * kDeg));
}

TEST_CASE("matches NovAtel's own rotation sequence for arbitrary angles", "[ins]") {
  // R_enu_span = Rz(-azimuth) Rx(pitch) Ry(roll), with span axes (right, forward, up);
  // the terrastat axes are forward = span y, left = -span x, up = span z.
  for (const auto& [roll, pitch, azimuth] :
       {std::tuple{5.0, -7.0, 123.0}, std::tuple{-30.0, 20.0, 300.0},
        std::tuple{1.0470, 0.3137, 94.2036}, std::tuple{170.0, 80.0, 359.0}}) {
    const double r = roll * kDeg;
    const double p = pitch * kDeg;
    const double a = -azimuth * kDeg;
    const double rz[3][3] = {
        {std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}};
    const double rx[3][3] = {
        {1, 0, 0}, {0, std::cos(p), -std::sin(p)}, {0, std::sin(p), std::cos(p)}};
    const double ry[3][3] = {
        {std::cos(r), 0, std::sin(r)}, {0, 1, 0}, {-std::sin(r), 0, std::cos(r)}};
    double t[3][3] = {};
    double span[3][3] = {};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
          t[i][j] += rz[i][k] * rx[k][j];
        }
      }
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) {
          span[i][j] += t[i][k] * ry[k][j];
        }
      }
    }
    const Axes ax = axes_of(roll, pitch, azimuth);
    check_vec(ax.forward, span[0][1], span[1][1], span[2][1]);
    check_vec(ax.left, -span[0][0], -span[1][0], -span[2][0]);
    check_vec(ax.up, span[0][2], span[1][2], span[2][2]);
  }
}

TEST_CASE("swri driver's ROS quaternion for roll 1, pitch 2, azimuth 3 deg", "[ins]") {
  // novatel_gps_tests.cpp ExpectSynchronizedImuMessages (REP-103 body frame, ENU).
  const auto a = ins::attitude_from_novatel(1.0, 2.0, 3.0);
  const auto q = ins::quaternion_from_rpy(a.roll, a.pitch, a.yaw);
  CHECK(q.x == Approx(0.018342027500639145).margin(1e-12));
  CHECK(q.y == Approx(-0.006653010553465184).margin(1e-12));
  CHECK(q.z == Approx(0.68833400334019520).margin(1e-12));
  CHECK(q.w == Approx(0.72513144141141830).margin(1e-12));
}

TEST_CASE("quaternion and rpy agree with the rotation matrix", "[ins]") {
  const ins::Attitude a{0.3, -0.2, 2.5};
  const auto q = ins::quaternion_from_rpy(a.roll, a.pitch, a.yaw);
  double r[3][3];
  ins::rotation_matrix(a, r);
  // First column of the quaternion's matrix.
  CHECK(1 - 2 * (q.y * q.y + q.z * q.z) == Approx(r[0][0]).margin(1e-12));
  CHECK(2 * (q.x * q.y + q.w * q.z) == Approx(r[1][0]).margin(1e-12));
  CHECK(2 * (q.x * q.z - q.w * q.y) == Approx(r[2][0]).margin(1e-12));
  const auto back = ins::rpy_from_quaternion(q);
  CHECK(back.roll == Approx(a.roll));
  CHECK(back.pitch == Approx(a.pitch));
  CHECK(back.yaw == Approx(a.yaw));
}

TEST_CASE("WGS-84 ECEF and ENU against closed forms", "[ins]") {
  const auto e0 = ins::geodetic_to_ecef({0, 0, 0});
  CHECK(e0.x == Approx(6378137.0));
  const auto pole = ins::geodetic_to_ecef({std::numbers::pi / 2, 0, 0});
  CHECK(pole.z == Approx(6356752.314245).margin(1e-6));
  CHECK(std::abs(pole.x) < 1e-6);

  const double lat = 43.4 * kDeg;
  const ins::LocalEnu enu({lat, -80.47 * kDeg, 300.0});
  const double e2 = ins::kWgs84F * (2 - ins::kWgs84F);
  const double w = 1 - e2 * std::sin(lat) * std::sin(lat);
  const double meridian = 6378137.0 * (1 - e2) / std::pow(w, 1.5);
  const double normal = 6378137.0 / std::sqrt(w);
  const double d = 1e-5;  // radians: ~64 m north, ~46 m east
  const auto n = enu.to_enu({lat + d, -80.47 * kDeg, 300.0});
  CHECK(n.y == Approx((meridian + 300) * d).epsilon(1e-5));
  CHECK(std::abs(n.x) < 1e-6);
  const auto east = enu.to_enu({lat, -80.47 * kDeg + d, 300.0});
  CHECK(east.x == Approx((normal + 300) * std::cos(lat) * d).epsilon(1e-5));
  const auto up = enu.to_enu({lat, -80.47 * kDeg, 310.0});
  CHECK(up.z == Approx(10.0).margin(1e-9));
  CHECK(std::abs(up.x) + std::abs(up.y) < 1e-9);
}
