#pragma once
// Subcommands of the `terrastat` tool register themselves at static-initialisation time:
//   TERRASTAT_COMMAND(render, "write a terrain map as PNG", run_render);
// so that each area adds its command in its own file.
#include <span>
#include <string_view>

namespace terrastat::cli {

using CommandFn = int (*)(std::span<const std::string_view> args);

struct Command {
  std::string_view name;
  std::string_view summary;
  CommandFn run;
};

// Adds a command to the registry; returns true so it can initialise a static.
bool register_command(const Command& command);

std::span<const Command> commands();

}  // namespace terrastat::cli

#define TERRASTAT_COMMAND(ident, summary, fn)                    \
  namespace {                                                    \
  [[maybe_unused]] const bool kRegistered_##ident =              \
      ::terrastat::cli::register_command({#ident, summary, fn}); \
  }
