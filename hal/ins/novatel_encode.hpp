#pragma once
// Binary encoders for the logs the simulator and the tests need to produce: INSPVAX and
// INSSTDEV with a long header, INSPVAS with a short header, each with its NovAtel CRC.
// They write into a caller buffer and return the frame length (0 if it does not fit).
#include <cstddef>
#include <span>

#include "hal/ins/novatel_messages.hpp"

namespace terrastat::hal::novatel {

// Worst-case encoded sizes, for sizing buffers.
inline constexpr std::size_t kInsPvaXFrameBytes = 28 + 126 + 4;
inline constexpr std::size_t kInsStdevFrameBytes = 28 + 52 + 4;
inline constexpr std::size_t kInsPvaSFrameBytes = 12 + 88 + 4;

// Header fields used: week, ms_of_week, time_status, sequence, port, receiver_status (long).
std::size_t encode_inspvax(const Header& header, const InsPva& pva,
                           std::span<std::byte> out) noexcept;
std::size_t encode_insstdev(const Header& header, const InsStdev& stdev,
                            std::span<std::byte> out) noexcept;
// Header fields used: week, ms_of_week (short header); body carries pva.week/seconds.
std::size_t encode_inspvas(const Header& header, const InsPva& pva,
                           std::span<std::byte> out) noexcept;

}  // namespace terrastat::hal::novatel
