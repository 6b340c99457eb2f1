#pragma once
// Test helper: synthetic INSPVAX / INSPVAS / INSSTDEV streams made with the encoder.
#include <cstddef>
#include <vector>

#include "hal/ins/novatel_messages.hpp"

namespace terrastat::test {

// A plausible INSPVAX solution number i of a 20 Hz drive heading north-east at 1 m/s.
hal::novatel::InsPva sample_pva(int i);
hal::novatel::Header sample_header(int i);  // week 2200, 20 Hz from 100 s

// `n` INSPVAX frames back to back; `offsets` receives where each one starts.
std::vector<std::byte> inspvax_stream(int n, std::vector<std::size_t>* offsets = nullptr);

}  // namespace terrastat::test
