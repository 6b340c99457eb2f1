// VeloView's recorded expectations (.test files) for two real captures: frame counts,
// per-frame point counts and listed point values. VeloView's conventions, aligned here:
// frames split when the block azimuth wraps, empty frames skipped, zero distances dropped;
// points in packet/block/channel order; VeloView X (right), Y (forward) -> ours y = -X, x = Y.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "hal/velodyne/calibration.hpp"
#include "test/support/shared_data.hpp"
#include "test/velodyne/capture_support.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

struct ExpectedPoint {
  std::size_t index;
  double x, y, z, intensity;
};
struct Expected {
  std::size_t frame_count = 0;
  std::map<std::size_t, std::size_t> point_counts;
  std::map<std::size_t, std::vector<ExpectedPoint>> points;
};

Expected read_test_file(const std::string& path) {
  std::ifstream in(path);
  Expected e;
  std::string key;
  std::size_t frame = 0;
  while (in >> key) {
    if (key == "frame_count") {
      in >> e.frame_count;
    } else if (key == "frame") {
      in >> frame;
    } else if (key == "point_count") {
      in >> e.point_counts[frame];
    } else if (key == "point_values") {
      ExpectedPoint p{};
      double laser_or_flag = 0;
      in >> p.index >> p.x >> p.y >> p.z >> p.intensity >> laser_or_flag;
      e.points[frame].push_back(p);
    } else {
      std::string rest;
      std::getline(in, rest);
    }
  }
  return e;
}

// VeloView rounds the interpolated azimuth to 0.01 deg and estimates the spin from the
// median integer block difference; this decoder uses the packet-average rate unrounded.
// Together that is at most 0.01 deg of azimuth, so the horizontal position may move
// tangentially by r * 1.75e-4 m. Range and height do not depend on azimuth: they must agree
// to the file's 6 significant digits.
double print_tolerance(double v) { return 1e-5 * std::abs(v) + 1e-6; }

void check_point(const LidarPoint& q, const ExpectedPoint& p) {
  const double r_xy = std::hypot(p.x, p.y);
  CHECK(std::abs(q.z - p.z) <= print_tolerance(std::hypot(r_xy, p.z)));
  CHECK(std::abs(std::hypot(q.x, q.y) - r_xy) <= print_tolerance(r_xy));
  const double tangential = r_xy * 0.01 * M_PI / 180.0 + print_tolerance(r_xy);
  CHECK(std::hypot(q.x - p.y, q.y + p.x) <= tangential);
  CHECK(q.intensity == Approx(p.intensity));
}

void check_capture(const char* pcap, const char* xml, const char* test, DecoderConfig config) {
  std::string error;
  const auto calib = load_calibration_file(test::shared_data(xml).string(), &error);
  REQUIRE(calib);
  const Expected e = read_test_file(test::shared_data(test).string());
  const auto packets = test::load_capture(test::shared_data(pcap).string());
  const test::Frames f = test::decode_frames(packets, config, *calib);
  CHECK(f.frames.size() == e.frame_count);
  for (const auto& [frame, count] : e.point_counts) {
    REQUIRE(frame < f.frames.size());
    CHECK(f.frames[frame].size() == count);
  }
  for (const auto& [frame, pts] : e.points) {
    for (const ExpectedPoint& p : pts) {
      REQUIRE(p.index < f.frames[frame].size());
      const LidarPoint& q = f.frames[frame][p.index];
      INFO("frame " << frame << " point " << p.index << " got " << q.x << " " << q.y << " " << q.z
                    << " laser " << int(q.laser));
      check_point(q, p);
    }
  }
}

}  // namespace

TEST_CASE("HDL-32E monterey capture matches VeloView's expectations", "[velodyne][data]") {
  DecoderConfig config;
  config.model = Model::kHdl32e;
  check_capture("velodyne/monterey-first-100-packets.pcap", "velodyne/HDL-32.xml",
                "velodyne/monterey.test", config);
}

TEST_CASE("early-firmware VLP-16 capture matches VeloView's expectations", "[velodyne][data]") {
  DecoderConfig config;
  config.model = Model::kVlp16;
  config.override_product_id = true;  // this unit reports 0x21 (HDL-32E)
  check_capture("velodyne/vlp-16-test-90deg-1-50-frames.pcap", "velodyne/VLP-16.xml",
                "velodyne/vlp-16.test", config);
}
