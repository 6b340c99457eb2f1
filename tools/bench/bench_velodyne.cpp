// Velodyne decode benchmark: points/s decoded from memory (no I/O) into LidarPoint with
// per-point time, per model on the real captures of ../shared/data (argument 1 or
// TERRASTAT_SHARED_DATA), plus a synthetic HDL-64E stream (no real capture is shipped).
// Per capture: points kept per second, returns scanned per second (every return slot of
// every packet, kept or not: dual streams keep about half, sparse captures two thirds),
// ns per packet, and the ratio to a floor measured in alternation on the same packets: a
// memory pass that reads each packet and writes as many output bytes as its kept points
// occupy. The sparse MRPT VLP-16 capture (35 % empty returns) is also given per packet
// against the dense VeloView VLP-16 one. Thread CPU time, minimum over short passes, so other
// processes on the shared machine do not count. Not a test.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
  if (!r.open(path, &error)) {
    return out;
  }
  vel::UdpDatagram d;
  while (r.next(d)) {
    if (d.dst_port == vel::kDataPort && d.payload.size() == vel::kDataPacketSize) {
      out.emplace_back(d.payload.begin(), d.payload.end());
    }
  }
  return out;
}

using Packets = std::vector<std::vector<std::uint8_t>>;

// The floor over packets [b, e): each packet's bytes read, its kept points' bytes written.
void memory_floor(const Packets& packets, const std::vector<std::size_t>& kept, std::size_t b,
                  std::size_t e, std::vector<terrastat::LidarPoint>& out) {
  auto* dst = reinterpret_cast<unsigned char*>(out.data());
  for (std::size_t k = b; k < e; ++k) {
    const std::size_t bytes = kept[k] * sizeof(terrastat::LidarPoint);
    const std::size_t copied = std::min(bytes, packets[k].size());
    std::memcpy(dst, packets[k].data(), copied);
    std::memset(dst + copied, 0, bytes - copied);
    asm volatile("" : : "g"(dst) : "memory");
  }
}

// Returns the decode's ns per packet (0 when skipped).
double bench(const char* name, const Packets& packets, vel::Model model,
             const vel::Calibration& cal) {
  if (packets.empty()) {
    std::printf("%s: skipped (capture not found)\n", name);
    return 0.0;
  }
  vel::DecoderConfig cfg;
  cfg.model = model;
  cfg.override_product_id = true;
  vel::PacketDecoder dec;
  if (!dec.init(cfg, cal)) {
    return 0.0;
  }
  std::vector<terrastat::LidarPoint> out(vel::PacketDecoder::max_points_per_packet());
  std::vector<std::size_t> kept(packets.size());
  double kept_total = 0.0;
  for (std::size_t k = 0; k < packets.size(); ++k) {
    kept[k] = dec.decode(packets[k], 0, out).count;
    kept_total += static_cast<double>(kept[k]);
  }
  // Passes of at most kPass packets, decode and floor in alternation, minimum of each.
  constexpr std::size_t kPass = 200;
  double best = 1e300;
  double best_floor = 1e300;
  double checksum = 0.0;
  for (const double t0 = cpu_seconds(); cpu_seconds() - t0 < 1.0;) {
    for (std::size_t b = 0; b < packets.size(); b += kPass) {
      const std::size_t e = std::min(packets.size(), b + kPass);
      const double a0 = cpu_seconds();
      for (std::size_t k = b; k < e; ++k) {
        const vel::DecodeResult r = dec.decode(packets[k], 0, out);
        checksum += r.count > 0 ? static_cast<double>(out[0].x) : 0.0;
      }
      const double a1 = cpu_seconds();
      memory_floor(packets, kept, b, e, out);
      const double a2 = cpu_seconds();
      const auto n = static_cast<double>(e - b);
      best = std::min(best, (a1 - a0) / n);
      best_floor = std::min(best_floor, (a2 - a1) / n);
    }
  }
  const double kept_per_packet = kept_total / static_cast<double>(packets.size());
  const auto slots = static_cast<double>(vel::kMaxPointsPerPacket);
  std::printf("%s_decode: %.1f Mpoints/s\n", name, kept_per_packet / best * 1e-6);
  std::printf("%s_returns_scanned: %.1f Mreturns/s\n", name, slots / best * 1e-6);
  std::printf("%s_kept_fraction: %.3f ratio\n", name, kept_per_packet / slots);
  std::printf("%s_packet: %.0f ns/packet\n", name, best * 1e9);
  std::printf("%s_packet_vs_memory_pass: %.2f ratio\n", name, best / best_floor);
  if (checksum == 12345.678) {
    std::puts("");  // keeps the work observable
  }
  return best * 1e9;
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
  const double sparse = bench("vlp16_mrpt", load(v + "sample_velodyne_vlp16_gps.pcap"),
                              Model::kVlp16, def(Model::kVlp16));
  const double dense = bench("vlp16_veloview", load(v + "vlp-16-test-90deg-1-50-frames.pcap"),
                             Model::kVlp16, def(Model::kVlp16));
  if (sparse > 0.0 && dense > 0.0) {
    // Same model, same 384 return slots per packet: the cost of the empty ones.
    std::printf("vlp16_sparse_vs_dense_per_packet: %.2f ratio\n", sparse / dense);
  }
  bench("vlp16_dual_nebula", load(v + "nebula-vlp16-dual/nebula_vlp16_derived.pcap"), Model::kVlp16,
        def(Model::kVlp16));
  bench("vlp32c_nebula", load(v + "nebula-vlp32c/nebula_vlp32_derived.pcap"), Model::kVlp32c,
        def(Model::kVlp32c));
  bench("hdl32e_monterey", load(v + "monterey-first-100-packets.pcap"), Model::kHdl32e,
        def(Model::kHdl32e));
  bench("hdl32e_mrpt", load(v + "sample_velodyne_hdl32.pcap"), Model::kHdl32e, def(Model::kHdl32e));
  std::string error;
  const auto cal64 = vel::load_calibration_file(v + "calibration/64e_s2.1-sztaki.yaml", &error);
  if (cal64) {
    bench("hdl64e_synthetic", synthetic_hdl64(2000), Model::kHdl64e, *cal64);
  }
  return 0;
}
