// Calibration parsers on hand-written text: both YAML styles give the same result, and
// malformed files (found by the fuzz target among others) are refused with a reason.
#include <catch2/catch.hpp>

#include <limits>
#include <string>

#include "hal/velodyne/calibration.hpp"

using namespace terrastat::hal::velodyne;

namespace {

std::string yaml_lasers(int n, bool flow) {
  std::string s = "distance_resolution: 0.002\nlasers:\n";
  for (int i = 0; i < n; ++i) {
    const std::string vert = std::to_string(-0.2 + 0.02 * i);
    s += flow ? "- {laser_id: " + std::to_string(i) +
                    ", rot_correction: 0.0, vert_correction: " + vert + "}\n"
              : "- laser_id: " + std::to_string(i) +
                    "\n  rot_correction: 0.0\n  vert_correction: " + vert + "\n";
  }
  return s + "num_lasers: " + std::to_string(n) + "\n";
}

}  // namespace

TEST_CASE("flow and block YAML maps parse to the same calibration", "[velodyne]") {
  std::string error;
  const auto a = parse_calibration_yaml(yaml_lasers(16, true), &error);
  const auto b = parse_calibration_yaml(yaml_lasers(16, false), &error);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->num_lasers == 16);
  CHECK(a->validate().empty());
  for (std::size_t i = 0; i < 16; ++i) {
    CHECK(a->lasers[i].vert_rad == b->lasers[i].vert_rad);
    CHECK(a->ring[i] == i);
  }
}

TEST_CASE("malformed calibration text is refused with a reason", "[velodyne]") {
  std::string error;
  for (const char* bad : {"lasers:\n- {laser_id: 88888888888, vert_correction: 0.1}\n",
                          "lasers:\n- {laser_id: nan, vert_correction: 0.1}\n",
                          "lasers:\n- {laser_id: 0, vert_correction: x}\n",
                          "num_lasers: 1e20\nlasers:\n- {laser_id: 0}\n", "num_lasers: 16\n"}) {
    error.clear();
    CHECK_FALSE(parse_calibration_yaml(bad, &error));
    CHECK_FALSE(error.empty());
  }
  CHECK_FALSE(parse_calibration_xml("<DB><points_></points_></DB>", &error));
  CHECK_FALSE(
      parse_calibration_xml("<enabled_><item>1</item></enabled_><points_><item><px><id_>nan</id_>"
                            "<rotCorrection_>0</rotCorrection_><vertCorrection_>1</"
                            "vertCorrection_></px></item></points_>",
                            &error));
  // calibration_fuzz: 65 enabled lasers overran the ring table (ASan stack overflow): now
  // refused as an unsupported model.
  std::string many = "<enabled_>";
  for (int i = 0; i < 65; ++i) {
    many += "<item>1</item>";
  }
  many += "</enabled_><points_></points_>";
  CHECK_FALSE(parse_calibration_xml(many, &error));
  CHECK(error.find("unsupported model") != std::string::npos);
  // Values that parse but are not physical are caught by validate().
  auto c = parse_calibration_yaml(yaml_lasers(16, true), &error);
  REQUIRE(c);
  c->lasers[3].vert_rad = 2.0;
  CHECK_FALSE(c->validate().empty());
  c->lasers[3].vert_rad = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(c->validate().empty());
}
