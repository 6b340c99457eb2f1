#pragma once
// [can_output] of terrastat.toml -> the cost-cell output's configuration
// (core/cancost/can_output_config.hpp) plus the interface it is sent on. Start-up only.
#include <string>

#include "core/cancost/can_output_config.hpp"

namespace terrastat::config {

struct CanOutputSection {
  cancost::CanOutputConfig protocol;
  std::string interface = "can0";  // SocketCAN interface name

  // terrastatd's live output on SocketCAN (firmware/can_socket_output.hpp, docs/hil.md).
  bool live_socket = true;       // live runs send on `interface`; false: OUT/cost.candump only
  bool check_txqueuelen = true;  // refuse a device queue shorter than one slice (0: vcan, none)
};

// Reads [can_output] of a parsed document if present (absent keys keep their defaults),
// refusing unknown keys, wrong types (both "line N: [can_output] ...", like every section)
// and what cancost::check_config() rejects ("can_output.<key> ..."). Leaves err alone when
// it already holds an earlier problem.
// Table is toml::table (instantiated in can_config.cpp; a template so that this header
// does not pull toml++ into every includer of config.hpp).
template <class Table>
void read_can_output(const Table& root, CanOutputSection& out, std::string& err);

}  // namespace terrastat::config
