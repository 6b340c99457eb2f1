#include "tools/terrastat/config_option.hpp"

#include "config/config.hpp"
#include "tools/terrastat/files.hpp"

namespace terrastat::cli {

int apply_config_option(const Args& args, Report& report, sim::ReplayOptions& options) {
  const auto path = args.value("--config");
  if (!path) {
    return kOk;
  }
  if (auto err = check_input(*path, kMiB, false); !err.empty()) {
    return report.fail(kFailed, "--config: %s", err.c_str());
  }
  const auto cfg = config::load_file(*path);
  if (!cfg.error.empty()) {
    return report.fail(kFailed, "%s", cfg.error.c_str());
  }
  options.local = cfg.config.terrain;
  options.global.terrain = cfg.config.global_tiles.terrain;
  options.global.trav = cfg.config.global_tiles.trav;
  options.trav = cfg.config.trav;
  options.rollover = cfg.config.rollover;
  return kOk;
}

}  // namespace terrastat::cli
