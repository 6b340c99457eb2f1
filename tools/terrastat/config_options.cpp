#include "tools/terrastat/config_options.hpp"

#include <cstdio>
#include <string>

#include "config/config.hpp"

namespace terrastat::cli {

bool apply_config_option(const Args& a, std::string_view command, sim::ReplayOptions& opt) {
  const auto path = a.value("--config");
  if (!path) {
    return true;
  }
  const auto cfg = config::load_file(*path);
  if (!cfg.error.empty()) {
    std::fprintf(stderr, "%.*s: %s\n", static_cast<int>(command.size()), command.data(),
                 cfg.error.c_str());
    return false;
  }
  opt.local = cfg.config.terrain;
  opt.global = cfg.config.global;
  opt.trav = cfg.config.trav;
  opt.rollover = cfg.config.rollover;
  return true;
}

bool apply_weights_option(const Args& a, std::string_view command, WeightMode& mode) {
  const auto name = a.value("--weights");
  if (!name) {
    return true;
  }
  const auto m = config::parse_weight_mode(*name);
  if (!m) {
    std::fprintf(stderr, "%.*s: unknown --weights %s (%.*s)\n", static_cast<int>(command.size()),
                 command.data(), name->c_str(), static_cast<int>(config::kWeightModeNames.size()),
                 config::kWeightModeNames.data());
    return false;
  }
  mode = *m;
  return true;
}

}  // namespace terrastat::cli
