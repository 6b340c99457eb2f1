#pragma once
// Test helper: frames and decodes a whole byte stream in chunks of varying size (as serial
// reads would deliver it) and tallies what came out.
#include <cstddef>
#include <functional>
#include <map>
#include <span>
#include <string>

#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"

namespace terrastat::test {

struct Census {
  std::map<std::string, int> by_name;  // binary: message id as text ("1465"); ASCII: log name
  hal::novatel::FramerStats framer;
  hal::novatel::DecodeStats decode;
};

using MessageSink = std::function<void(const hal::novatel::Message&)>;

// Chunk sizes cycle through 1, 7, 64, 1000, 4096 bytes unless `chunk` is non-zero.
Census run_census(std::span<const std::byte> stream, const MessageSink& sink = {},
                  std::size_t chunk = 0);

}  // namespace terrastat::test
