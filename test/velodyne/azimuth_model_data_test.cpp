// Two decoding rules checked on the real captures:
//  * blocks whose azimuth reads exactly 36000 (360.00 deg, the same direction as 0) are
//    decoded as 0 deg, as VeloView and nebula do: 32 returns in the VeloView VLP-16
//    capture and 17 in monterey, counted here straight from the packet bytes;
//  * the packet timing is checked against the model: the early-firmware VLP-16 capture
//    whose factory byte says HDL-32E is refused unless told, and --model VLP-32C on VLP-16
//    data is refused, while the right model passes.
#include <catch2/catch.hpp>

#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/capture_decoder.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "test/support/shared_data.hpp"
#include "test/velodyne/capture_support.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

// Non-zero returns in blocks with azimuth 36000 and a valid flag: an independent count from
// the raw bytes (a return is 3 bytes: distance u16, reflectivity u8).
std::size_t returns_at_36000(const std::vector<test::CapturedPacket>& packets) {
  std::size_t n = 0;
  for (const auto& p : packets) {
    if (p.dst_port != kDataPort || p.payload.size() != kDataPacketSize) {
      continue;
    }
    for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {
      const std::uint8_t* block = p.payload.data() + b * kBlockSize;
      if (load_le16(block) != kFlagUpper || load_le16(block + 2) != kAzimuthUnits) {
        continue;
      }
      for (std::size_t j = 0; j < kChannelsPerBlock; ++j) {
        n += load_le16(block + 4 + 3 * j) != 0 ? 1U : 0U;
      }
    }
  }
  return n;
}

// Negative control: the same capture with every azimuth-36000 block's flag broken, so the
// decoder must drop exactly those blocks.
std::vector<test::CapturedPacket> without_36000(std::vector<test::CapturedPacket> packets) {
  for (auto& p : packets) {
    if (p.payload.size() != kDataPacketSize) {
      continue;
    }
    for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {
      std::uint8_t* block = p.payload.data() + b * kBlockSize;
      if (load_le16(block + 2) == kAzimuthUnits) {
        store_le16(block, 0x0000);
      }
    }
  }
  return packets;
}

std::size_t points(const test::Frames& f) {
  std::size_t n = 0;
  for (const auto& frame : f.frames) {
    n += frame.size();
  }
  return n;
}

void check_kept(const char* pcap, const char* xml, Model model, std::size_t expected) {
  std::string error;
  const auto cal = load_calibration_file(test::shared_data(xml).string(), &error);
  REQUIRE(cal);
  DecoderConfig cfg;
  cfg.model = model;
  cfg.override_product_id = true;
  const auto packets = test::load_capture(test::shared_data(pcap).string());
  CHECK(returns_at_36000(packets) == expected);
  const auto all = test::decode_frames(packets, cfg, *cal);
  const auto dropped = test::decode_frames(without_36000(packets), cfg, *cal);
  CHECK(all.counters.azimuth_out_of_range == 0);
  // Every return of those blocks is kept (the range gate of DecoderConfig is 0..500 m and
  // these are single-return captures, so none is dropped for another reason).
  CHECK(points(all) - points(dropped) == expected);
}

}  // namespace

TEST_CASE("azimuth-36000 blocks are kept as 0 deg", "[velodyne][data]") {
  check_kept("velodyne/vlp-16-test-90deg-1-50-frames.pcap", "velodyne/VLP-16.xml", Model::kVlp16,
             32);
  check_kept("velodyne/monterey-first-100-packets.pcap", "velodyne/HDL-32.xml", Model::kHdl32e, 17);
}

TEST_CASE("packet timing that does not fit the model refuses the capture", "[velodyne][data]") {
  const std::string vlp16 =
      test::shared_data("velodyne/vlp-16-test-90deg-1-50-frames.pcap").string();
  CaptureSummary s;
  std::string error;
  CaptureOptions o;
  // Factory byte HDL-32E, data VLP-16: refused, naming what the timing fits.
  CHECK_FALSE(decode_capture(vlp16, o, nullptr, &s, &error));
  CHECK(error.find("do not fit HDL-32E") != std::string::npos);
  CHECK(error.find("VLP-16") != std::string::npos);
  CHECK(s.model_check.checked);
  CHECK(s.model_check.interval_us == Approx(1e6 / 754.0).epsilon(0.05));
  // A wrong model given explicitly is refused as well.
  o.model = Model::kVlp32c;
  error.clear();
  CHECK_FALSE(decode_capture(vlp16, o, nullptr, &s, &error));
  CHECK(error.find("--model") != std::string::npos);
  // The right model passes; so does the mismatch when accepted explicitly (and says so).
  o.model = Model::kVlp16;
  CHECK(decode_capture(vlp16, o, nullptr, &s, &error));
  CHECK(s.model_check.fits);
  CHECK(s.points > 0);
  o.model.reset();
  o.accept_model_mismatch = true;
  CHECK(decode_capture(vlp16, o, nullptr, &s, &error));
  CHECK_FALSE(s.model_check.fits);
  // HDL-32E data with its own factory byte passes unchanged.
  o = {};
  CHECK(decode_capture(test::shared_data("velodyne/monterey-first-100-packets.pcap").string(), o,
                       nullptr, &s, &error));
  CHECK(s.model_check.fits);
}
