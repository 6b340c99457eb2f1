#include "firmware/warm_up.hpp"

#include <array>
#include <cstddef>
#include <span>

#include "core/common/point.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/trav/rollover/rollover.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/encoder.hpp"

extern "C" void openblas_set_num_threads(int num_threads);

namespace terrastat::firmware {

void warm_up(const pipeline::PipelineConfig& config) {
  // OpenBLAS: one thread (its own pool would compete with the real-time tasks), and its
  // first call's mapping and locking of its buffers done now rather than on a job.
  openblas_set_num_threads(1);
  TerrainMap map(config.map.terrain, 0.0, 0.0);
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) {
      (void)map.add_sample(0.1 * i, 0.1 * j, 0.01 * i, 1.0);
    }
  }
  RolloverAnalysis roll(RolloverConfig{}, map.resolution());
  const PathPose pose{0.0, 0.0, 0.0};
  RollResult out;
  (void)roll.evaluate_path(map, std::span<const PathPose>(&pose, 1),
                           std::span<RollResult>(&out, 1));
  // One lidar packet through a decoder, one INS log through framer and decoder.
  namespace hv = hal::velodyne;
  if (const auto cal = hv::default_calibration(config.lidar.model)) {
    hv::PacketEncoder enc;
    hv::PacketDecoder dec;
    hv::DecoderConfig dc;
    dc.model = config.lidar.model;
    if (enc.init(hv::Model::kVlp16, *cal, hv::ReturnMode::kStrongest, 10.0, 0.0, 0) &&
        dec.init(dc, *cal)) {
      const hv::DataPacket pkt = enc.next_packet([](std::uint8_t, double, double) {
        return hv::SceneReturn{10.0, 50};
      });
      std::array<LidarPoint, hv::kMaxPointsPerPacket> pts{};
      (void)dec.decode(pkt, 0, pts);
    }
  }
  std::array<std::byte, hal::novatel::kInsPvaXFrameBytes> buf{};
  hal::novatel::Header h;
  h.week = 2400;
  hal::novatel::InsPva v;
  v.week = 2400;
  const std::size_t n = hal::novatel::encode_inspvax(h, v, buf);
  hal::novatel::Framer framer;
  (void)framer.write(std::span<const std::byte>(buf.data(), n));
  hal::novatel::Frame f;
  hal::novatel::Message m;
  while (framer.next(f)) {
    (void)hal::novatel::decode(f, m);
  }
}

}  // namespace terrastat::firmware
