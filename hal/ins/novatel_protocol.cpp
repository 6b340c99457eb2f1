#include "hal/ins/novatel_protocol.hpp"

#include <array>
#include <utility>

namespace terrastat::hal::novatel {
namespace {

template <typename T>
struct Named {
  std::string_view name;
  T value;
};

constexpr std::array<Named<std::uint32_t>, 12> kInsStatus{{
    {"INS_INACTIVE", 0},
    {"INS_ALIGNING", 1},
    {"INS_HIGH_VARIANCE", 2},
    {"INS_SOLUTION_GOOD", 3},
    {"INS_SOLUTION_FREE", 6},
    {"INS_ALIGNMENT_COMPLETE", 7},
    {"DETERMINING_ORIENTATION", 8},
    {"WAITING_INITIALPOS", 9},
    {"WAITING_AZIMUTH", 10},
    {"INITIALIZING_BIASES", 11},
    {"MOTION_DETECT", 12},
    {"WAITING_ALIGNMENTORIENTATION", 14},
}};

constexpr std::array<Named<std::uint32_t>, 30> kPositionType{{
    {"NONE", 0},
    {"FIXEDPOS", 1},
    {"FIXEDHEIGHT", 2},
    {"DOPPLER_VELOCITY", 8},
    {"SINGLE", 16},
    {"PSRDIFF", 17},
    {"WAAS", 18},
    {"PROPAGATED", 19},
    {"L1_FLOAT", 32},
    {"NARROW_FLOAT", 34},
    {"L1_INT", 48},
    {"WIDE_INT", 49},
    {"NARROW_INT", 50},
    {"RTK_DIRECT_INS", 51},
    {"INS_SBAS", 52},
    {"INS_PSRSP", 53},
    {"INS_PSRDIFF", 54},
    {"INS_RTKFLOAT", 55},
    {"INS_RTKFIXED", 56},
    {"PPP_CONVERGING", 68},
    {"PPP", 69},
    {"OPERATIONAL", 70},
    {"WARNING", 71},
    {"OUT_OF_BOUNDS", 72},
    {"INS_PPP_CONVERGING", 73},
    {"INS_PPP", 74},
    {"PPP_BASIC_CONVERGING", 77},
    {"PPP_BASIC", 78},
    {"INS_PPP_BASIC_CONVERGING", 79},
    {"INS_PPP_BASIC", 80},
}};

constexpr std::array<Named<std::uint32_t>, 15> kSolutionStatus{{
    {"SOL_COMPUTED", 0},
    {"INSUFFICIENT_OBS", 1},
    {"NO_CONVERGENCE", 2},
    {"SINGULARITY", 3},
    {"COV_TRACE", 4},
    {"TEST_DIST", 5},
    {"COLD_START", 6},
    {"V_H_LIMIT", 7},
    {"VARIANCE", 8},
    {"RESIDUALS", 9},
    {"INTEGRITY_WARNING", 13},
    {"PENDING", 18},
    {"INVALID_FIX", 19},
    {"UNAUTHORIZED", 20},
    {"INVALID_RATE", 22},
}};

constexpr std::array<Named<std::uint8_t>, 11> kTimeStatus{{
    {"UNKNOWN", 20},
    {"APPROXIMATE", 60},
    {"COARSEADJUSTING", 80},
    {"COARSE", 100},
    {"COARSESTEERING", 120},
    {"FREEWHEELING", 130},
    {"FINEADJUSTING", 140},
    {"FINE", 160},
    {"FINEBACKUPSTEERING", 170},
    {"FINESTEERING", 180},
    {"SATTIME", 200},
}};

constexpr std::array<Named<std::uint16_t>, 11> kMessages{{
    {"BESTPOS", 42},
    {"TIME", 101},
    {"INSCOV", 264},
    {"INSPVA", 507},
    {"INSPVAS", 508},
    {"CORRIMUDATA", 812},
    {"INSPVAX", 1465},
    {"INSSTDEV", 2051},
    {"CORRIMUS", 2264},
    {"INSPVACMP", 1889},
    {"INSPVASDCMP", 1890},
}};

template <typename T, std::size_t N>
std::optional<T> find_value(const std::array<Named<T>, N>& table, std::string_view name) {
  for (const auto& entry : table) {
    if (entry.name == name) {
      return entry.value;
    }
  }
  return std::nullopt;
}

template <typename T, std::size_t N>
std::string_view find_name(const std::array<Named<T>, N>& table, T value) {
  for (const auto& entry : table) {
    if (entry.value == value) {
      return entry.name;
    }
  }
  return "?";
}

}  // namespace

bool is_known_ins_status(std::uint32_t value) noexcept {
  return find_name(kInsStatus, value) != "?";
}

std::optional<std::uint32_t> ins_status_from_name(std::string_view name) noexcept {
  return find_value(kInsStatus, name);
}

std::string_view ins_status_name(std::uint32_t value) noexcept {
  return find_name(kInsStatus, value);
}

std::optional<std::uint32_t> position_type_from_name(std::string_view name) noexcept {
  return find_value(kPositionType, name);
}

std::optional<std::uint32_t> solution_status_from_name(std::string_view name) noexcept {
  return find_value(kSolutionStatus, name);
}

std::optional<std::uint8_t> time_status_from_name(std::string_view name) noexcept {
  return find_value(kTimeStatus, name);
}

std::optional<std::uint16_t> message_id_from_name(std::string_view name) noexcept {
  return find_value(kMessages, name);
}

std::string_view message_name(std::uint16_t id) noexcept { return find_name(kMessages, id); }

}  // namespace terrastat::hal::novatel
