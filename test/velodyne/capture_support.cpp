#include "test/velodyne/capture_support.hpp"

#include <stdexcept>

#include "hal/velodyne/pcap_reader.hpp"

namespace terrastat::test {

std::vector<CapturedPacket> load_capture(const std::string& path) {
  hal::velodyne::PcapReader reader;
  std::string error;
  if (!reader.open(path, &error)) {
    throw std::runtime_error(error);
  }
  std::vector<CapturedPacket> out;
  hal::velodyne::UdpDatagram d;
  while (reader.next(d)) {
    out.push_back({d.capture_time_ns, d.src_ip, d.dst_port,
                   std::vector<std::uint8_t>(d.payload.begin(), d.payload.end())});
  }
  return out;
}

Frames decode_frames(const std::vector<CapturedPacket>& packets,
                     const hal::velodyne::DecoderConfig& config,
                     const hal::velodyne::Calibration& calibration) {
  using namespace hal::velodyne;
  PacketDecoder decoder;
  if (!decoder.init(config, calibration)) {
    throw std::runtime_error("decoder init failed");
  }
  Frames f;
  f.frames.emplace_back();
  std::vector<LidarPoint> buf(PacketDecoder::max_points_per_packet());
  for (const CapturedPacket& p : packets) {
    if (p.dst_port != kDataPort || p.payload.size() != kDataPacketSize) {
      continue;
    }
    const TimeNs t = static_cast<TimeNs>(data_packet_toh_us(p.payload)) * kNsPerUs;
    const DecodeResult r = decoder.decode(p.payload, t, buf);
    for (std::size_t i = 0; i < r.count; ++i) {
      if (r.has_boundary && i == r.boundary && !f.frames.back().empty()) {
        f.frames.emplace_back();
      }
      f.frames.back().push_back(buf[i]);
    }
  }
  f.counters = decoder.counters();
  return f;
}

}  // namespace terrastat::test
