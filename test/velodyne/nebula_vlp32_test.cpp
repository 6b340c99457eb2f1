// nebula's reference cloud (x y z only) for the first scan of its VLP-32C capture
// (SOURCE-nebula-velodyne.txt: strongest, min_range 0.4, max_range 50, cloud angles 270..90,
// scan_phase 180, calib VLP32.yaml, which has no offsets). The sensor sends only 270..90 deg.
// nebula interpolates a VLP-32C channel j by j * 2.304/55.296 of the block difference (the
// lasers fire in pairs: this decoder uses j/2), uses no interpolation in block 11, and
// rounds to 0.01 deg. The test predicts nebula's azimuth for every decoded return, turns
// the decoded point to it about z (exact without offsets), and requires a one-to-one match
// with the reference cloud to float precision.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <unordered_map>

#include "hal/velodyne/calibration.hpp"
#include "test/support/shared_data.hpp"
#include "test/velodyne/capture_support.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

struct Xyz {
  float x, y, z;
};

std::vector<Xyz> read_pcd_xyz(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  const std::size_t at = s.find("DATA binary\n") + 12;
  std::vector<Xyz> out((s.size() - at) / 12);
  std::memcpy(out.data(), s.data() + at, out.size() * 12);
  return out;
}

int az_of(const std::vector<std::uint8_t>& pkt, std::size_t b) {
  return load_le16(pkt.data() + b * kBlockSize + 2);
}

bool in_nebula_window(int block_az) { return block_az >= 27000 || block_az <= 9000; }

struct Predicted {
  Xyz p;
  double tol;
  bool matched = false;
};

// The decoder's own azimuth against the block-difference interpolation with paired firing
// (2.304 us per pair, 55.296 us per block): they differ only by the gap between that local
// rate and the packet-average rate the decoder uses.
void check_own_azimuth(const LidarPoint& q, const std::vector<std::uint8_t>& pkt, std::size_t b,
                       std::size_t j, double rot_units) {
  const int base = az_of(pkt, b);
  const int diff = (az_of(pkt, b + 1) - base + 36000) % 36000;
  const double average = ((az_of(pkt, 11) - az_of(pkt, 0) + 36000) % 36000) / 11.0;
  const std::size_t pair = j / 2;  // lasers fire in pairs
  const double frac = 2.304 * static_cast<double>(pair) / 55.296;
  const double expected = base + diff * frac - rot_units;
  double got = static_cast<double>(q.azimuth_rad) * 18000.0 / M_PI;
  double err = std::remainder(got - expected, 36000.0);
  CHECK(std::abs(err) <= std::abs(diff - average) * frac + 2e-3);
}

// Rotates a decoded return to the azimuth nebula computes for it (see header comment).
Predicted to_nebula(const LidarPoint& q, const std::vector<std::uint8_t>& pkt, std::size_t b,
                    std::size_t j, double rot_units) {
  const int base = az_of(pkt, b);
  const int diff = b < 11 ? (az_of(pkt, b + 1) - base + 36000) % 36000 : 0;
  double a = base + diff * 2.304 / 55.296 * static_cast<double>(j) - rot_units;
  a = a < 0 ? a + 36000 : a;
  const double nebula_rad = static_cast<double>(std::lround(a) % 36000) * M_PI / 18000.0;
  // Ours: x = r cos(az), y = -r sin(az) with az clockwise; turn by (ours - nebula's).
  const double delta = static_cast<double>(q.azimuth_rad) - nebula_rad;
  const double c = std::cos(delta);
  const double s = std::sin(delta);
  const Xyz p{static_cast<float>(c * q.x - s * q.y), static_cast<float>(s * q.x + c * q.y), q.z};
  return {p, 3e-6 * std::hypot(q.x, q.y, q.z) + 1e-6};
}

long cell(float v) { return std::lround(std::floor(v / 0.05F)); }
long key(const Xyz& p) {
  return (cell(p.x) * 73856093L) ^ (cell(p.y) * 19349663L) ^ (cell(p.z) * 83492791L);
}

}  // namespace

TEST_CASE("VLP-32C strongest matches nebula's reference cloud", "[velodyne][data]") {
  const auto ref =
      read_pcd_xyz(test::shared_data("velodyne/nebula-vlp32c/1713492677464078412.pcd").string());
  REQUIRE(ref.size() == 26216);
  std::string error;
  const auto cal = load_calibration_file(
      test::shared_data("velodyne/nebula-vlp32c/VLP32.yaml").string(), &error);
  REQUIRE(cal);
  const auto pk = test::load_capture(
      test::shared_data("velodyne/nebula-vlp32c/nebula_vlp32_derived.pcap").string());
  DecoderConfig cfg;
  cfg.model = Model::kVlp32c;
  cfg.min_range_m = 0.4 + 1e-9;
  cfg.max_range_m = 50.0 - 1e-9;
  PacketDecoder dec;
  REQUIRE(dec.init(cfg, *cal));
  std::vector<Predicted> mine;
  std::vector<LidarPoint> buf(PacketDecoder::max_points_per_packet());
  for (std::size_t k = 0; k <= 75; ++k) {  // the first scan ends at the 90 -> 270 deg jump
    const auto r = dec.decode(pk[k].payload, 0, buf);
    for (std::size_t i = 0; i < r.count; ++i) {
      const LidarPoint& q = buf[i];
      const auto b = static_cast<std::size_t>(q.t_ns / 55296);
      const std::size_t j = q.laser;
      if (!in_nebula_window(az_of(pk[k].payload, b))) {
        continue;
      }
      const double rot_units = cal->lasers[j].rot_rad * 18000.0 / M_PI;
      mine.push_back(to_nebula(q, pk[k].payload, b, j, rot_units));
      if (b < 11 && k < 75) {
        check_own_azimuth(q, pk[k].payload, b, j, rot_units);
      }
    }
  }
  std::unordered_multimap<long, std::size_t> grid;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    grid.insert({key(mine[i].p), i});
  }
  std::size_t unmatched = 0;
  for (const Xyz& n : ref) {
    Predicted* hit = nullptr;
    for (int dx = -1; dx <= 1 && hit == nullptr; ++dx) {
      for (int dy = -1; dy <= 1 && hit == nullptr; ++dy) {
        for (int dz = -1; dz <= 1 && hit == nullptr; ++dz) {
          const Xyz probe{n.x + 0.05F * static_cast<float>(dx),
                          n.y + 0.05F * static_cast<float>(dy),
                          n.z + 0.05F * static_cast<float>(dz)};
          auto [lo, hi] = grid.equal_range(key(probe));
          for (auto it = lo; it != hi && hit == nullptr; ++it) {
            Predicted& m = mine[it->second];
            if (!m.matched && std::hypot(m.p.x - n.x, m.p.y - n.y, m.p.z - n.z) <= m.tol) {
              hit = &m;
            }
          }
        }
      }
    }
    if (hit == nullptr) {
      ++unmatched;
    } else {
      hit->matched = true;
    }
  }
  CHECK(unmatched == 0);
  std::size_t extra = 0;
  for (const Predicted& m : mine) {
    extra += m.matched ? 0U : 1U;
  }
  CHECK(extra == 0);
  CHECK(mine.size() == ref.size());
}
