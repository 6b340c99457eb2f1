#include "hal/velodyne/model.hpp"

#include <array>

#include "hal/velodyne/packet_format.hpp"

namespace terrastat::hal::velodyne {
namespace {

constexpr std::array<ModelInfo, 6> kModels{{
    {Model::kUnknown, "unknown", 0x00, 0, 0.002, 754.0},
    {Model::kVlp16, "VLP-16", 0x22, 16, 0.002, 754.0},
    {Model::kVlp16HiRes, "VLP-16-HiRes", 0x24, 16, 0.002, 754.0},
    {Model::kVlp32c, "VLP-32C", 0x28, 32, 0.004, 1507.0},
    {Model::kHdl32e, "HDL-32E", 0x21, 32, 0.002, 1808.0},
    {Model::kHdl64e, "HDL-64E", 0x00, 64, 0.002, 3472.17},
}};

}  // namespace

const ModelInfo& model_info(Model model) noexcept {
  const auto index = static_cast<std::size_t>(model);
  return index < kModels.size() ? kModels[index] : kModels[0];
}

std::optional<Model> model_from_name(std::string_view name) noexcept {
  for (const ModelInfo& info : kModels) {
    if (info.model != Model::kUnknown && info.name == name) {
      return info.model;
    }
  }
  return std::nullopt;
}

double peak_packet_rate_hz(Model model, ReturnMode hdl64e_mode) noexcept {
  const double single = model_info(model).nominal_packet_rate_hz;
  if (model != Model::kHdl64e) {
    return 2.0 * single;
  }
  // Single: 6 columns of 48 us a packet; dual: 3 columns of 57.6 us (encoder.hpp).
  return hdl64e_mode == ReturnMode::kDual ? single * (6.0 * 48.0) / (3.0 * 57.6) : single;
}

Model detect_model(std::span<const std::uint8_t> packet) noexcept {
  if (packet.size() != kDataPacketSize) {
    return Model::kUnknown;
  }
  if (load_le16(packet.data() + kBlockSize) == kFlagLower) {
    return Model::kHdl64e;
  }
  const std::uint8_t product = packet[kProductIdOffset];
  for (const ModelInfo& info : kModels) {
    if (info.product_id != 0 && info.product_id == product) {
      return info.model;
    }
  }
  return Model::kUnknown;
}

}  // namespace terrastat::hal::velodyne
