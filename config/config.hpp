#pragma once
// terrastat.toml -> validated parameter structs. Loading happens once at start-up; any
// unknown key, wrong type or out-of-range value is reported with its key path and the
// whole configuration is refused (the executive then does not start).
#include <optional>
#include <string>
#include <string_view>

#include "config/can_config.hpp"
#include "config/firmware_config.hpp"
#include "config/global_map_config.hpp"
#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_config.hpp"
#include "core/trav/rollover/rollover.hpp"

namespace terrastat::config {

struct Config {
  TerrainMapConfig terrain;
  GlobalMapConfig global;
  GlobalTilesConfig global_tiles;  // the tiled global maps ([global_tiles])
  TravConfig trav;
  RolloverConfig rollover;
  FirmwareConfig firmware = default_firmware_config();  // firmware_config.hpp
  CanOutputSection can_output;                          // [can_output], config/can_config.hpp
};

struct LoadResult {
  Config config;
  std::string error;  // empty when config is valid
};

LoadResult load_file(const std::string& path);
LoadResult load_string(const std::string& toml_text);

// The weight-mode names, one spelling for [weights] mode and the CLI's --weights:
// inverse_variance | paper_eq5 | uniform. nullopt for anything else.
std::optional<WeightMode> parse_weight_mode(std::string_view name);
inline constexpr std::string_view kWeightModeNames = "inverse_variance|paper_eq5|uniform";

}  // namespace terrastat::config
