#pragma once
// The Velodyne models terrastat decodes, their fixed properties (laser count, distance
// LSB, factory byte) and detection from a data packet.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "hal/velodyne/packet_format.hpp"

namespace terrastat::hal::velodyne {

enum class Model : std::uint8_t { kUnknown = 0, kVlp16, kVlp16HiRes, kVlp32c, kHdl32e, kHdl64e };

struct ModelInfo {
  Model model;
  std::string_view name;
  std::uint8_t product_id;  // factory byte 1205; HDL-64E sets none (0)
  std::uint8_t num_lasers;
  double distance_resolution_m;
  double nominal_packet_rate_hz;  // single return, for replay and sanity checks
};

const ModelInfo& model_info(Model model) noexcept;
std::optional<Model> model_from_name(std::string_view name) noexcept;

// The most data packets a second the model sends, for sizing receive buffers from
// configuration. Single return: the nominal rate. Dual: twice it for the VLP and HDL-32E
// models, whose packets carry the mode (so a receiver configured without it takes the worst
// case and `hdl64e_mode` is ignored); the HDL-64E sends dual only when told `kDual` (its
// packets do not say), as 3 columns of 57.6 us a packet instead of 6 of 48 us (encoder.hpp):
// 5/3 of single, 5787 packets/s. Rates do not depend on the spin rate: the lasers fire on a
// fixed clock and a slower motor only packs the azimuths closer.
double peak_packet_rate_hz(Model model, ReturnMode hdl64e_mode) noexcept;

// Model reported by the packet: HDL-64E from its lower-block flag in block 1, the others
// from the factory byte. kUnknown when the packet is not a data packet or the byte is
// unknown (VLP-32A/B, VLS-128 are not supported). Old VLP-16 firmware reports 0x21 (HDL-32E):
// the configuration must override detection for such units.
Model detect_model(std::span<const std::uint8_t> packet) noexcept;

}  // namespace terrastat::hal::velodyne
