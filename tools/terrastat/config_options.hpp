#pragma once
// The options every map-pipeline command shares, read the one way: --config FILE through
// config::load_file (the same loader and checks as the firmware) and --weights NAME through
// config::parse_weight_mode (the same spelling as [weights] mode). Start-up only; prints
// "COMMAND: why" on stderr and returns false when an option is refused.
#include <string_view>

#include "tools/sim/replay.hpp"
#include "tools/terrastat/args.hpp"

namespace terrastat::cli {

// Without --config the options keep their defaults.
bool apply_config_option(const Args& a, std::string_view command, sim::ReplayOptions& opt);
// Without --weights the mode is unchanged.
bool apply_weights_option(const Args& a, std::string_view command, WeightMode& mode);

}  // namespace terrastat::cli
