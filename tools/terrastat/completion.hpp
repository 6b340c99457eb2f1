#pragma once
// `terrastat --completion bash`: a bash completion script generated from the command
// registry (command.hpp) and each command's declared options (args.hpp DeclaredOptions),
// so it cannot drift from the parser. Installed by `cmake --install` as
// share/bash-completion/completions/terrastat. Tools only: allocates, uses exceptions.
#include <string>

#include "tools/terrastat/args.hpp"
#include "tools/terrastat/command.hpp"

namespace terrastat::cli {

// The options `command` declares, without running it (describe mode, args.hpp).
DeclaredOptions describe_command(const Command& command);

// The whole script: commands, then per command its valued options (completed with file
// names after them) and flags.
std::string bash_completion();

}  // namespace terrastat::cli
