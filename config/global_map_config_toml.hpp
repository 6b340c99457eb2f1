#pragma once
// Reading [global_tiles] (format in global_map_config.hpp) from a parsed TOML document; only
// the config loader includes this, so toml++ stays out of every other header.
#include <toml++/toml.h>

#include <string>

#include "config/global_map_config.hpp"

namespace terrastat::config {

// Reads the section if present (absent keys keep their defaults), refuses unknown keys and
// wrong types or ranges with the key's name; empty on success.
std::string read_global_tiles(const toml::table& root, GlobalTilesConfig& out);

}  // namespace terrastat::config
