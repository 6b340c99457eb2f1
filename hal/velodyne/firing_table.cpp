#include "hal/velodyne/firing_table.hpp"

#include <cmath>

namespace terrastat::hal::velodyne {
namespace {

// Offsets in microseconds for channel j of block b (firing group g = the block's rank
// among distinct azimuths), per protocols.md and the public decoders cited there.
// (Integer divisions are meant: firing sequence j / 16, laser pair j / 2.)
double vlp16_us(std::size_t g, std::size_t j) {
  const std::size_t sequence = j / 16;
  return 110.592 * static_cast<double>(g) + 55.296 * static_cast<double>(sequence) +
         2.304 * static_cast<double>(j % 16);
}
double vlp32c_us(std::size_t g, std::size_t j) {
  const std::size_t pair = j / 2;
  return 55.296 * static_cast<double>(g) + 2.304 * static_cast<double>(pair);
}
double hdl32e_us(std::size_t g, std::size_t j) {
  return 46.08 * static_cast<double>(g) + 1.152 * static_cast<double>(j);
}
// VeloView HDL64EAdjustTimeStamp: counted backwards from the stamp; upper and lower
// lasers with the same channel index fire together.
double hdl64e_us(std::size_t b, std::size_t j, bool dual) {
  const std::size_t jr = kChannelsPerBlock - 1 - j;
  const std::size_t br = kBlocksPerPacket - 1 - b;
  constexpr std::array<double, 4> kSingle{2.34, 3.54, 4.74, 6.0};
  constexpr std::array<double, 4> kDual{3.5, 4.7, 5.9, 7.2};
  const auto& t = dual ? kDual : kSingle;
  const std::size_t columns_after = dual ? br / 4 : br / 2;
  const std::size_t groups_after = jr / 4;
  const double column = (dual ? 57.6 : 48.0) * static_cast<double>(columns_after);
  return -(column + t[jr % 4] + static_cast<double>(groups_after) * t[3]);
}

double offset_us(Model model, std::size_t b, std::size_t j, bool dual) {
  const std::size_t g = dual ? b / 2 : b;
  switch (model) {
    case Model::kVlp16:
    case Model::kVlp16HiRes:
      return vlp16_us(g, j);
    case Model::kVlp32c:
      return vlp32c_us(g, j);
    case Model::kHdl32e:
      return hdl32e_us(g, j);
    case Model::kHdl64e:
      return hdl64e_us(b, j, dual);
    default:
      return 0.0;
  }
}

std::int32_t to_ns(double us) { return static_cast<std::int32_t>(std::lround(us * 1000.0)); }

ReturnKind kind_of(Model model, std::size_t b, ReturnMode mode) {
  if (mode == ReturnMode::kLast) {
    return ReturnKind::kLast;
  }
  if (mode != ReturnMode::kDual) {
    return ReturnKind::kStrongest;
  }
  // 16/32 lasers: even block last, odd strongest; HDL-64E: blocks 0,1 strongest, 2,3 last.
  if (model == Model::kHdl64e) {
    return (b % 4) >= 2 ? ReturnKind::kLast : ReturnKind::kStrongest;
  }
  return (b % 2) == 0 ? ReturnKind::kLast : ReturnKind::kStrongest;
}

void fill_slot(FiringTable& t, Model model, ReturnMode mode, std::size_t b, std::size_t j) {
  const bool hdl64 = model == Model::kHdl64e;
  const bool dual = t.dual;
  Slot& s = t.slots[b][j];
  const bool lower = hdl64 && (b % 2) == 1;
  s.laser = static_cast<std::uint8_t>(
      model == Model::kVlp16 || model == Model::kVlp16HiRes ? j % 16 : j + (lower ? 32U : 0U));
  s.pattern = static_cast<std::uint8_t>(hdl64 ? s.laser : j);
  s.kind = kind_of(model, b, mode);
  s.second_of_pair = dual && (hdl64 ? (b % 4) >= 2 : (b % 2) == 1);
  s.time_offset_ns = to_ns(offset_us(model, b, j, dual));
}

}  // namespace

FiringTable make_firing_table(Model model, ReturnMode mode) noexcept {
  FiringTable t;
  const bool hdl64 = model == Model::kHdl64e;
  t.dual = mode == ReturnMode::kDual;
  t.blocks_per_group = static_cast<std::uint8_t>((hdl64 ? 2 : 1) * (t.dual ? 2 : 1));
  t.pattern_count = static_cast<std::uint8_t>(hdl64 ? 64 : 32);
  for (std::size_t b = 0; b < kBlocksPerPacket; ++b) {
    t.expected_flag[b] = hdl64 && (b % 2) == 1 ? kFlagLower : kFlagUpper;
    for (std::size_t j = 0; j < kChannelsPerBlock; ++j) {
      fill_slot(t, model, mode, b, j);
    }
    t.group_start_ns[b] = t.slots[b][0].time_offset_ns;
  }
  for (std::size_t b = 0; b < (hdl64 ? 2U : 1U); ++b) {
    for (std::size_t j = 0; j < kChannelsPerBlock; ++j) {
      const Slot& s = t.slots[b][j];
      t.pattern_dt_ns[s.pattern] = s.time_offset_ns - t.group_start_ns[b];
      t.pattern_laser[s.pattern] = s.laser;
    }
  }
  return t;
}

}  // namespace terrastat::hal::velodyne
