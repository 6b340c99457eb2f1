#pragma once
// Test helpers: a capture loaded into memory, and decoding it into VeloView-style frames.
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/point.hpp"
#include "hal/velodyne/decoder.hpp"

namespace terrastat::test {

struct CapturedPacket {
  std::int64_t capture_time_ns = 0;
  std::uint32_t src_ip = 0;
  std::uint16_t dst_port = 0;
  std::vector<std::uint8_t> payload;
};

std::vector<CapturedPacket> load_capture(const std::string& path);

struct Frames {
  std::vector<std::vector<LidarPoint>> frames;
  hal::velodyne::DecodeCounters counters;
};

// Decodes every 1206-byte packet on port 2368, splitting frames at DecodeResult::boundary;
// the packet time is its ToH stamp (the tests only need relative time).
Frames decode_frames(const std::vector<CapturedPacket>& packets,
                     const hal::velodyne::DecoderConfig& config,
                     const hal::velodyne::Calibration& calibration);

}  // namespace terrastat::test
