// The calibration files shipped with other decoders, read by both parsers: the same unit in
// db.xml (degrees, centimetres) and ros YAML (radians, metres) must give the same numbers,
// and the generic files must agree with the built-in tables of protocols.md.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numbers>

#include "hal/velodyne/calibration.hpp"
#include "test/support/shared_data.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

constexpr double kDeg = std::numbers::pi / 180.0;

Calibration load(const char* rel) {
  std::string error;
  const auto c = load_calibration_file(test::shared_data(rel).string(), &error);
  INFO(rel << ": " << error);
  REQUIRE(c);
  return *c;
}

// Files store 6-8 significant digits: 1e-6 of the unit (rad or m) is the printing limit.
void same_unit(const Calibration& a, const Calibration& b) {
  REQUIRE(a.num_lasers == b.num_lasers);
  CHECK(a.distance_resolution_m == Approx(b.distance_resolution_m));
  for (std::size_t i = 0; i < a.num_lasers; ++i) {
    INFO("laser " << i);
    const LaserCalibration& x = a.lasers[i];
    const LaserCalibration& y = b.lasers[i];
    CHECK(x.rot_rad == Approx(y.rot_rad).margin(1e-6));
    CHECK(x.vert_rad == Approx(y.vert_rad).margin(1e-6));
    CHECK(x.dist_m == Approx(y.dist_m).margin(1e-6));
    CHECK(x.dist_x_m == Approx(y.dist_x_m).margin(1e-6));
    CHECK(x.dist_y_m == Approx(y.dist_y_m).margin(1e-6));
    CHECK(x.vert_offset_m == Approx(y.vert_offset_m).margin(1e-6));
    CHECK(x.horiz_offset_m == Approx(y.horiz_offset_m).margin(1e-6));
    CHECK(x.focal_distance_m == Approx(y.focal_distance_m).margin(1e-6));
    CHECK(x.focal_slope == Approx(y.focal_slope).margin(1e-6));
    CHECK(a.ring[i] == b.ring[i]);
  }
}

void matches_default(const Calibration& c, Model m, double tol_deg) {
  const Calibration d = *default_calibration(m);
  REQUIRE(c.num_lasers == d.num_lasers);
  CHECK(c.distance_resolution_m == Approx(d.distance_resolution_m));
  for (std::size_t i = 0; i < c.num_lasers; ++i) {
    INFO("laser " << i);
    CHECK(c.lasers[i].vert_rad == Approx(d.lasers[i].vert_rad).margin(tol_deg * kDeg));
    CHECK(c.lasers[i].rot_rad == Approx(d.lasers[i].rot_rad).margin(tol_deg * kDeg));
    CHECK(c.ring[i] == d.ring[i]);
  }
}

}  // namespace

TEST_CASE("one HDL-64E unit in db.xml and YAML gives the same calibration", "[velodyne][data]") {
  const Calibration xml = load("velodyne/calibration/64e_s2.1-sztaki.xml");
  const Calibration yaml = load("velodyne/calibration/64e_s2.1-sztaki.yaml");
  same_unit(xml, yaml);
  CHECK(xml.lasers[0].two_point);
  CHECK(xml.lasers[0].max_intensity == yaml.lasers[0].max_intensity);
  same_unit(load("velodyne/calibration/32db.xml"), load("velodyne/calibration/32db.yaml"));
}

TEST_CASE("generic calibration files agree with the built-in tables", "[velodyne][data]") {
  matches_default(load("velodyne/calibration/VLP16db.yaml"), Model::kVlp16, 1e-9);
  matches_default(load("velodyne/VLP-16.xml"), Model::kVlp16, 1e-9);
  // The built-in tables carry protocols.md's rounding (0.001 deg Hi-Res/VLP-32C, 0.01 HDL-32E).
  matches_default(load("velodyne/calibration/VLP16_hires_db.yaml"), Model::kVlp16HiRes, 0.0011);
  matches_default(load("velodyne/calibration/VeloView-VLP-32C.yaml"), Model::kVlp32c, 0.0011);
  matches_default(load("velodyne/HDL-32.xml"), Model::kHdl32e, 0.0051);
  matches_default(load("velodyne/nebula-vlp32c/VLP32.yaml"), Model::kVlp32c, 0.0011);
  CHECK(load("velodyne/VLP-32c.xml").distance_resolution_m == Approx(0.004));
}

TEST_CASE("every HDL-64E file loads with a ring permutation", "[velodyne][data]") {
  for (const char* f : {"velodyne/HDL-64.xml", "velodyne/calibration/64e_utexas.yaml",
                        "velodyne/calibration/64e_s3-xiesc.yaml"}) {
    const Calibration c = load(f);
    CHECK(c.num_lasers == 64);
    std::array<std::uint8_t, 64> r{};
    std::copy_n(c.ring.begin(), 64, r.begin());
    std::sort(r.begin(), r.end());
    for (std::size_t i = 0; i < 64; ++i) {
      CHECK(r[i] == i);
    }
  }
}

TEST_CASE("a VLS-128 file is refused with a reason", "[velodyne][data]") {
  std::string error;
  CHECK_FALSE(load_calibration_file(test::shared_data("velodyne/calibration/VLS128.yaml").string(),
                                    &error));
  // Its laser ids are valid (0..127): the reason is the model, not a malformed entry.
  CHECK(error.find("unsupported model") != std::string::npos);
  CHECK(error.find("laser entry") == std::string::npos);
}
