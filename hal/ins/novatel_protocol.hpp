#pragma once
// NovAtel OEM6/OEM7 wire constants (docs/ins.md, protocols.md section 3): sync bytes, header
// sizes, message ids and the enumerations the INS logs carry. Only what terrastat decodes.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace terrastat::hal::novatel {

inline constexpr std::uint8_t kSync0 = 0xAA;
inline constexpr std::uint8_t kSync1 = 0x44;
inline constexpr std::uint8_t kSyncLong = 0x12;
inline constexpr std::uint8_t kSyncShort = 0x13;
inline constexpr std::size_t kLongHeaderBytes = 28;
inline constexpr std::size_t kShortHeaderBytes = 12;
inline constexpr std::size_t kCrcBytes = 4;

enum class MessageId : std::uint16_t {
  kBestPos = 42,
  kTime = 101,
  kInsCov = 264,
  kInsPva = 507,
  kInsPvaS = 508,
  kCorrImuData = 812,
  kInsPvaX = 1465,
  kInsStdev = 2051,
  kCorrImuS = 2264,
  kInsPvaCmp = 1889,
  kInsPvaSdCmp = 1890,
};

// Body sizes of the binary logs (bytes after the header, before the CRC).
inline constexpr std::size_t kInsPvaBody = 88;
inline constexpr std::size_t kInsPvaXBody = 126;
inline constexpr std::size_t kInsStdevBody = 52;
inline constexpr std::size_t kInsCovBody = 228;
inline constexpr std::size_t kCorrImuDataBody = 60;
inline constexpr std::size_t kCorrImuSBody = 60;
inline constexpr std::size_t kBestPosBody = 72;
inline constexpr std::size_t kTimeBody = 44;

// Inertial solution status (OEM7 InertialSolutionStatus).
enum class InsStatus : std::uint32_t {
  kInactive = 0,
  kAligning = 1,
  kHighVariance = 2,
  kSolutionGood = 3,
  kSolutionFree = 6,
  kAlignmentComplete = 7,
  kDeterminingOrientation = 8,
  kWaitingInitialPos = 9,
  kWaitingAzimuth = 10,
  kInitializingBiases = 11,
  kMotionDetect = 12,
  kWaitingAlignmentOrientation = 14,
};

// True for the values NovAtel defines; anything else on the wire is a corrupt field.
bool is_known_ins_status(std::uint32_t value) noexcept;

// Enumeration names as the ASCII logs print them.
std::optional<std::uint32_t> ins_status_from_name(std::string_view name) noexcept;
std::string_view ins_status_name(std::uint32_t value) noexcept;
std::optional<std::uint32_t> position_type_from_name(std::string_view name) noexcept;
std::optional<std::uint32_t> solution_status_from_name(std::string_view name) noexcept;
std::optional<std::uint8_t> time_status_from_name(std::string_view name) noexcept;

// Log name (without the trailing format letter, e.g. "INSPVAX") to message id.
std::optional<std::uint16_t> message_id_from_name(std::string_view name) noexcept;
std::string_view message_name(std::uint16_t id) noexcept;

}  // namespace terrastat::hal::novatel
