#pragma once
// Decoders from a verified frame (novatel_framer.hpp) to a Message. Binary and ASCII forms
// of a log give the same Message. Logs terrastat does not use decode to kUnknownMessage,
// which the caller counts and skips.
#include <cstdint>

#include "hal/ins/novatel_framer.hpp"
#include "hal/ins/novatel_messages.hpp"

namespace terrastat::hal::novatel {

enum class DecodeResult : std::uint8_t {
  kOk,
  kUnknownMessage,  // valid frame, log not handled here
  kBadLength,       // body length does not match the log's layout
  kBadField,        // ASCII field missing or unparsable, enumeration value undefined
};

struct DecodeStats {
  std::uint64_t ok = 0;
  std::uint64_t unknown_message = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t bad_field = 0;

  void count(DecodeResult r) noexcept;
};

DecodeResult decode(const Frame& frame, Message& out) noexcept;
DecodeResult decode_binary(const Frame& frame, Message& out) noexcept;
DecodeResult decode_ascii(const Frame& frame, Message& out) noexcept;

}  // namespace terrastat::hal::novatel
