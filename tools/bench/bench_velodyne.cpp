// Velodyne decode benchmark: points/s decoded from memory (no I/O) into LidarPoint with
// per-point time, per model on the real captures of ../shared/data (argument 1 or
// TERRASTAT_SHARED_DATA), plus a synthetic HDL-64E stream (no real capture is shipped).
// Thread CPU time, so other processes on the shared machine do not count. Not a test.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/pcap_reader.hpp"

namespace {

namespace vel = terrastat::hal::velodyne;

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

std::vector<std::vector<std::uint8_t>> load(const std::string& path) {
  std::vector<std::vector<std::uint8_t>> out;
  vel::PcapReader r;
  std::string error;
  if (!r.open(path, &error))
    return out;
  vel::UdpDatagram d;
  while (r.next(d)) {
    if (d.dst_port == vel::kDataPort && d.payload.size() == vel::kDataPacketSize) {
      out.emplace_back(d.payload.begin(), d.payload.end());
    }
  }
  return out;
}

void bench(const char* name, const std::vector<std::vector<std::uint8_t>>& packets,
           vel::Model model, const vel::Calibration& cal) {
  if (packets.empty()) {
    std::printf("%s: skipped (capture not found)\n", name);
    return;
  }
  vel::DecoderConfig cfg;
  cfg.model = model;
  cfg.override_product_id = true;
  vel::PacketDecoder dec;
  if (!dec.init(cfg, cal))
    return;
  std::vector<terrastat::LidarPoint> out(vel::PacketDecoder::max_points_per_packet());
  std::uint64_t points = 0;
  std::uint64_t returns = 0;
  double checksum = 0.0;
  const double t0 = cpu_seconds();
  double t1 = t0;
  for (int pass = 0; t1 - t0 < 1.0; ++pass) {
    for (const auto& p : packets) {
      const vel::DecodeResult r = dec.decode(p, 0, out);
      points += r.count;
      returns += vel::kMaxPointsPerPacket;
      checksum += r.count > 0 ? static_cast<double>(out[0].x) : 0.0;
    }
    t1 = cpu_seconds();
  }
  const double s = t1 - t0;
  std::printf("%s_decode: %.1f Mpoints/s\n", name, static_cast<double>(points) / s * 1e-6);
  std::printf("%s_returns_scanned: %.1f Mreturns/s\n", name,
              static_cast<double>(returns) / s * 1e-6);
  std::printf(
      "%s_packet: %.0f ns/packet\n", name,
      s * static_cast<double>(vel::kMaxPointsPerPacket) / static_cast<double>(returns) * 1e9);
  if (checksum == 12345.678)
    std::puts("");  // keeps the work observable
}

std::vector<std::vector<std::uint8_t>> synthetic_hdl64(std::size_t n) {
  std::vector<std::vector<std::uint8_t>> out(n, std::vector<std::uint8_t>(vel::kDataPacketSize));
  std::uint32_t state = 7;
  for (std::size_t k = 0; k < n; ++k) {
    auto& p = out[k];
    for (std::size_t b = 0; b < vel::kBlocksPerPacket; ++b) {
      std::uint8_t* blk = p.data() + b * vel::kBlockSize;
      vel::store_le16(blk, b % 2 ? vel::kFlagLower : vel::kFlagUpper);
      vel::store_le16(blk + 2, static_cast<std::uint16_t>((k * 6 * 17 + (b / 2) * 17) % 36000));
      for (std::size_t j = 0; j < vel::kChannelsPerBlock; ++j) {
        state = state * 1664525U + 1013904223U;
        vel::store_le16(blk + 4 + 3 * j, static_cast<std::uint16_t>(1000 + (state >> 20U)));
        blk[6 + 3 * j] = static_cast<std::uint8_t>(state >> 8U);
      }
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("TERRASTAT_SHARED_DATA");
  const std::string root = argc > 1 ? argv[1] : (env != nullptr ? env : "../shared/data");
  const std::string v = root + "/velodyne/";
  using vel::Model;
  const auto def = [](Model m) { return *vel::default_calibration(m); };
  bench("vlp16_mrpt", load(v + "sample_velodyne_vlp16_gps.pcap"), Model::kVlp16,
        def(Model::kVlp16));
  bench("vlp16_veloview", load(v + "vlp-16-test-90deg-1-50-frames.pcap"), Model::kVlp16,
        def(Model::kVlp16));
  bench("vlp16_dual_nebula", load(v + "nebula-vlp16-dual/nebula_vlp16_derived.pcap"), Model::kVlp16,
        def(Model::kVlp16));
  bench("vlp32c_nebula", load(v + "nebula-vlp32c/nebula_vlp32_derived.pcap"), Model::kVlp32c,
        def(Model::kVlp32c));
  bench("hdl32e_monterey", load(v + "monterey-first-100-packets.pcap"), Model::kHdl32e,
        def(Model::kHdl32e));
  bench("hdl32e_mrpt", load(v + "sample_velodyne_hdl32.pcap"), Model::kHdl32e, def(Model::kHdl32e));
  std::string error;
  const auto cal64 = vel::load_calibration_file(v + "calibration/64e_s2.1-sztaki.yaml", &error);
  if (cal64)
    bench("hdl64e_synthetic", synthetic_hdl64(2000), Model::kHdl64e, *cal64);
  return 0;
}
