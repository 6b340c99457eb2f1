#pragma once
// cos/sin of every raw azimuth (0.01 degree steps), computed once at first use (init).
#include <array>
#include <cstddef>

#include "hal/velodyne/packet_format.hpp"

namespace terrastat::hal::velodyne {

struct AzimuthTable {
  std::array<double, kAzimuthUnits> cos{};
  std::array<double, kAzimuthUnits> sin{};
};

const AzimuthTable& azimuth_table() noexcept;

}  // namespace terrastat::hal::velodyne
