// Decoder against closed forms and hand-built packets: geometry of a single return, the
// firing tables of protocols.md, dual-return pairing, HDL-64E upper/lower blocks, every
// counted cause of rejection, NaN-free output and zero allocation on the packet path.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/firing_table.hpp"
#include "test/support/alloc_counter.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;
using Packet = std::array<std::uint8_t, kDataPacketSize>;

constexpr double kDeg = std::numbers::pi / 180.0;

Packet blank_packet(std::uint8_t product, ReturnMode mode, std::uint16_t az0, int step) {
  Packet p{};
  for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {
    store_le16(p.data() + b * kBlockSize, kFlagUpper);
    store_le16(p.data() + b * kBlockSize + 2,
               static_cast<std::uint16_t>((az0 + step * static_cast<int>(b)) % 36000));
  }
  store_le32(p.data() + kStampOffset, 1234567);
  p[kReturnModeOffset] = static_cast<std::uint8_t>(mode);
  p[kProductIdOffset] = product;
  return p;
}

void set_return(Packet& p, std::size_t b, std::size_t j, std::uint16_t raw, std::uint8_t i) {
  store_le16(p.data() + b * kBlockSize + 4 + 3 * j, raw);
  p[b * kBlockSize + 4 + 3 * j + 2] = i;
}

PacketDecoder make_decoder(Model m, DecoderConfig cfg = {}) {
  cfg.model = m;
  PacketDecoder d;
  REQUIRE(d.init(cfg, *default_calibration(m)));
  return d;
}

}  // namespace

TEST_CASE("firing tables follow the published timing", "[velodyne]") {
  const FiringTable v16 = make_firing_table(Model::kVlp16, ReturnMode::kStrongest);
  CHECK(v16.slots[1][17].time_offset_ns == std::lround((55.296 * 3 + 2.304) * 1000));
  CHECK(v16.slots[1][17].laser == 1);
  const FiringTable v16d = make_firing_table(Model::kVlp16, ReturnMode::kDual);
  CHECK(v16d.slots[3][5].time_offset_ns == std::lround((110.592 + 2.304 * 5) * 1000));
  CHECK(v16d.slots[3][5].kind == ReturnKind::kStrongest);
  CHECK(v16d.slots[2][5].kind == ReturnKind::kLast);
  const FiringTable h32 = make_firing_table(Model::kHdl32e, ReturnMode::kStrongest);
  CHECK(h32.slots[11][31].time_offset_ns == std::lround((46.08 * 11 + 1.152 * 31) * 1000));
  const FiringTable v32 = make_firing_table(Model::kVlp32c, ReturnMode::kStrongest);
  CHECK(v32.slots[2][7].time_offset_ns == std::lround((55.296 * 2 + 2.304 * 3) * 1000));
  const FiringTable h64 = make_firing_table(Model::kHdl64e, ReturnMode::kStrongest);
  // VeloView: last column, channel 31 is 2.34 us before the stamp; block 0 channel 0 is
  // 5 columns of 48 us plus 6.0 + 7 x 6.0 us before it.
  CHECK(h64.slots[11][31].time_offset_ns == -2340);
  CHECK(h64.slots[0][0].time_offset_ns == -std::lround((5 * 48.0 + 6.0 + 7 * 6.0) * 1000));
  CHECK(h64.slots[1][0].laser == 32);
  CHECK(h64.expected_flag[1] == kFlagLower);
}

TEST_CASE("a single VLP-16 return lands where the closed form says", "[velodyne]") {
  PacketDecoder d = make_decoder(Model::kVlp16);
  Packet p = blank_packet(0x22, ReturnMode::kStrongest, 9000, 40);  // 90 deg = to the right
  set_return(p, 0, 1, 5000, 77);                                    // laser 1 (+1 deg), 10 m
  std::array<LidarPoint, kMaxPointsPerPacket> out{};
  const DecodeResult r = d.decode(p, 1'000'000, out);
  REQUIRE(r.count == 1);
  const LidarPoint& q = out[0];
  // Laser 1 fires 2.304 us into the block: 40 units per 110.592 us block moves it on.
  const double az = (90.0 + 40.0 / 110.592 * 2.304 * 0.01) * kDeg;
  CHECK(q.x == Approx(10.0 * std::cos(1 * kDeg) * std::cos(az)).margin(1e-6));
  CHECK(q.y == Approx(-10.0 * std::cos(1 * kDeg) * std::sin(az)).epsilon(1e-6));
  CHECK(q.z == Approx(10.0 * std::sin(1 * kDeg)).epsilon(1e-6));
  CHECK(q.intensity == 77.0F);
  CHECK(q.laser == 1);
  CHECK(q.ring == 8);  // elevation rank of +1 deg among -15..15 in 2 deg steps
  CHECK(q.t_ns == 1'000'000 + 2304);
  CHECK(q.azimuth_rad == Approx(az).epsilon(1e-6));
}

TEST_CASE("dual return pairs blocks and drops repeated returns", "[velodyne]") {
  PacketDecoder d = make_decoder(Model::kVlp16);
  Packet p = blank_packet(0x22, ReturnMode::kDual, 100, 0);
  for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {  // pairs share an azimuth
    store_le16(p.data() + b * kBlockSize + 2, static_cast<std::uint16_t>(100 + 40 * (b / 2)));
  }
  set_return(p, 0, 0, 1000, 10);  // last
  set_return(p, 1, 0, 1000, 10);  // same return repeated: dropped
  set_return(p, 0, 1, 3000, 5);   // last
  set_return(p, 1, 1, 1500, 90);  // strongest, nearer
  set_return(p, 2, 4, 2000, 80);  // last and strongest
  set_return(p, 3, 4, 1200, 30);  // so this one is the second strongest
  std::array<LidarPoint, kMaxPointsPerPacket> out{};
  const DecodeResult r = d.decode(p, 0, out);
  REQUIRE(r.count == 5);
  CHECK(d.counters().dual_duplicate == 1);
  CHECK(out[0].kind == ReturnKind::kLast);
  CHECK(out[2].kind == ReturnKind::kStrongest);
  CHECK(out[2].t_ns == out[1].t_ns);  // both returns of one firing share its time
  CHECK(out[3].kind == ReturnKind::kLast);
  CHECK(out[4].kind == ReturnKind::kSecondStrongest);
  CHECK(d.return_mode() == ReturnMode::kDual);
}

TEST_CASE("HDL-64E lower blocks carry lasers 32-63", "[velodyne]") {
  Calibration c;
  c.num_lasers = 64;
  for (std::size_t i = 0; i < 64; ++i) {
    c.lasers[i].vert_rad = (-24.0 + 0.4 * static_cast<double>(i)) * kDeg;
  }
  c.compute_rings();
  DecoderConfig cfg;
  cfg.model = Model::kHdl64e;
  PacketDecoder d;
  REQUIRE(d.init(cfg, c));
  Packet p = blank_packet(0x00, ReturnMode::kUnknown, 500, 0);
  for (std::size_t b = 1; b < kBlocksPerPacket; b += 2) {
    store_le16(p.data() + b * kBlockSize, kFlagLower);
  }
  set_return(p, 1, 3, 2500, 1);
  std::array<LidarPoint, kMaxPointsPerPacket> out{};
  REQUIRE(d.decode(p, 0, out).count == 1);
  CHECK(out[0].laser == 35);
  CHECK(out[0].ring == 35);
  // Channel 3 is 28th from the end: 2.34 + 7 x 6.0 us, five 48 us columns before the last.
  CHECK(out[0].t_ns == -std::lround((5 * 48.0 + 2.34 + 7 * 6.0) * 1000));
  store_le16(p.data() + 3 * kBlockSize, kFlagUpper);  // block 3 must be lower
  (void)d.decode(p, 0, out);
  CHECK(d.counters().bad_block_flag == 1);
}

TEST_CASE("malformed packets are counted per cause and dropped", "[velodyne]") {
  PacketDecoder d = make_decoder(Model::kHdl32e);
  std::array<LidarPoint, kMaxPointsPerPacket> out{};
  Packet p = blank_packet(0x21, ReturnMode::kStrongest, 0, 16);
  for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {
    set_return(p, b, 0, 1000, 1);
  }
  const std::span<const std::uint8_t> whole(p);
  CHECK_FALSE(d.decode(whole.first(1205), 0, out).accepted);
  std::array<std::uint8_t, 1207> longer{};
  CHECK_FALSE(d.decode(longer, 0, out).accepted);
  CHECK(d.counters().wrong_size == 2);
  Packet bad = p;
  store_le16(bad.data() + 2 * kBlockSize, 0xABCD);
  store_le16(bad.data() + 3 * kBlockSize + 2, 36001);  // 36000 is 0 deg (kept), 36001 is not
  CHECK(d.decode(bad, 0, out).count == 10);
  CHECK(d.counters().bad_block_flag == 1);
  CHECK(d.counters().azimuth_out_of_range == 1);
  CHECK(d.counters().no_return ==
        std::uint64_t{10} * 31);  // the 10 accepted blocks have one return each
  Packet vlp = p;
  vlp[kProductIdOffset] = 0x22;
  CHECK_FALSE(d.decode(vlp, 0, out).accepted);
  CHECK(d.counters().product_mismatch == 1);
  CHECK(d.decode(p, 0, std::span<LidarPoint>(out).first(5)).count == 5);
  CHECK(d.counters().output_full == 7);
}

TEST_CASE("garbage never yields a non-finite point and never allocates", "[velodyne]") {
  DecoderConfig cfg;
  cfg.override_product_id = true;
  PacketDecoder d = make_decoder(Model::kVlp32c, cfg);
  std::array<LidarPoint, kMaxPointsPerPacket> out{};
  Packet p{};
  std::uint32_t state = 12345;
  std::size_t points = 0;
  terrastat::test::AllocationScope scope;
  for (int n = 0; n < 2000; ++n) {
    for (auto& byte : p) {
      state = state * 1664525U + 1013904223U;
      byte = static_cast<std::uint8_t>(state >> 24U);
    }
    // Half the packets get valid flags so that the geometry runs on random values.
    for (std::size_t b = 0; n % 2 == 0 && b < kBlocksPerPacket; ++b) {
      store_le16(p.data() + b * kBlockSize, kFlagUpper);
    }
    const DecodeResult r = d.decode(p, 0, out);
    for (std::size_t i = 0; i < r.count; ++i) {
      points += std::isfinite(out[i].x) && std::isfinite(out[i].y) && std::isfinite(out[i].z) &&
                        std::isfinite(out[i].azimuth_rad) && std::abs(out[i].x) < 600.0F
                    ? 1U
                    : 1000000U;
    }
  }
  CHECK(scope.count() == 0);
  CHECK(points > 1000);
  CHECK(points < 1000000);
}

TEST_CASE("the vectorised path agrees with the checked one, two-point terms included",
          "[velodyne]") {
  Calibration c;
  c.num_lasers = 64;
  for (std::size_t i = 0; i < 64; ++i) {
    const double f = static_cast<double>(i);
    c.lasers[i] = {0.002 * (f - 32),
                   (-24.0 + 0.45 * f) * kDeg,
                   1.4 + 0.002 * f,
                   1.5,
                   1.45,
                   0.2 - 0.001 * f,
                   i % 2 ? 0.026 : -0.026,
                   10.0,
                   1.0,
                   0,
                   255,
                   i % 3 != 0};
  }
  c.compute_rings();
  DecoderConfig cfg;
  cfg.model = Model::kHdl64e;
  cfg.min_range_m = 2.0;
  PacketDecoder fast;
  PacketDecoder checked;
  REQUIRE(fast.init(cfg, c));
  cfg.reference_path = true;
  REQUIRE(checked.init(cfg, c));
  std::array<LidarPoint, kMaxPointsPerPacket> a{};
  std::array<LidarPoint, kMaxPointsPerPacket> b{};
  std::uint32_t state = 99;
  for (int n = 0; n < 300; ++n) {
    Packet p =
        blank_packet(0, ReturnMode::kUnknown, static_cast<std::uint16_t>((n * 35) % 36000), 0);
    for (std::size_t blk = 0; blk < kBlocksPerPacket; ++blk) {
      store_le16(p.data() + blk * kBlockSize, blk % 2 ? kFlagLower : kFlagUpper);
      store_le16(
          p.data() + blk * kBlockSize + 2,
          static_cast<std::uint16_t>((static_cast<std::size_t>(n) * 35 + 6 * (blk / 2)) % 36000));
      for (std::size_t j = 0; j < kChannelsPerBlock; ++j) {
        state = state * 1664525U + 1013904223U;
        set_return(p, blk, j, static_cast<std::uint16_t>((state >> 16U) % 30000),
                   static_cast<std::uint8_t>(state >> 8U));
      }
    }
    const auto ra = fast.decode(p, 1000, a);
    const auto rb = checked.decode(p, 1000, b);
    REQUIRE(ra.count == rb.count);
    for (std::size_t i = 0; i < ra.count; ++i) {
      const double r = std::hypot(b[i].x, b[i].y, b[i].z);
      CHECK(std::hypot(a[i].x - b[i].x, a[i].y - b[i].y, a[i].z - b[i].z) <= 2e-6 * r + 1e-5);
      CHECK(a[i].t_ns == b[i].t_ns);
      CHECK(a[i].laser == b[i].laser);
      CHECK(a[i].ring == b[i].ring);
      CHECK(a[i].azimuth_rad == b[i].azimuth_rad);
    }
  }
  CHECK(fast.counters().out_of_range == checked.counters().out_of_range);
  CHECK(fast.counters().no_return == checked.counters().no_return);
}

TEST_CASE("a block at azimuth 36000 decodes exactly as one at 0", "[velodyne]") {
  // 36000 x 0.01 deg is a full turn: the same direction as 0. Two packets that differ only in
  // that field of block 0 (the rest of the track the same) give identical points.
  PacketDecoder a = make_decoder(Model::kHdl32e);
  PacketDecoder b = make_decoder(Model::kHdl32e);
  Packet at_zero = blank_packet(0x21, ReturnMode::kStrongest, 0, 16);
  for (std::size_t blk = 0; blk < kBlocksPerPacket; ++blk) {
    set_return(at_zero, blk, 5, 4000, 9);
  }
  Packet at_full_turn = at_zero;
  store_le16(at_full_turn.data() + 2, 36000);
  std::array<LidarPoint, kMaxPointsPerPacket> out_a{};
  std::array<LidarPoint, kMaxPointsPerPacket> out_b{};
  const auto ra = a.decode(at_zero, 0, out_a);
  const auto rb = b.decode(at_full_turn, 0, out_b);
  REQUIRE(ra.count == kBlocksPerPacket);
  REQUIRE(rb.count == ra.count);
  CHECK(b.counters().azimuth_out_of_range == 0);
  for (std::size_t i = 0; i < ra.count; ++i) {
    CHECK(out_a[i].x == out_b[i].x);
    CHECK(out_a[i].y == out_b[i].y);
    CHECK(out_a[i].azimuth_rad == out_b[i].azimuth_rad);
  }
  // 36001 is no direction: the block is dropped and counted.
  store_le16(at_full_turn.data() + 2, 36001);
  CHECK(b.decode(at_full_turn, 0, out_b).count == kBlocksPerPacket - 1);
  CHECK(b.counters().azimuth_out_of_range == 1);
}
