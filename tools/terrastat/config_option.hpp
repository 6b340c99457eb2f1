#pragma once
// `--config FILE` for the map-building commands: the file's terrain, global map,
// traversability and rollover sections replace the compiled defaults (which equal the
// shipped config/terrastat.toml, test/config). A bad file is bad input (kFailed) with the
// loader's message (file, line, key, allowed range).
#include "tools/sim/replay.hpp"
#include "tools/terrastat/args.hpp"
#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

// kOk, or the exit status after the error was reported.
int apply_config_option(const Args& args, Report& report, sim::ReplayOptions& options);

}  // namespace terrastat::cli
