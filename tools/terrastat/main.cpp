// terrastat: offline tools around the executive (render, simulate, decode, map, ins, audit).
#include <cstdio>
#include <string_view>
#include <vector>

#include "tools/terrastat/command.hpp"

namespace {

void usage(std::FILE* out) {
  std::fputs("usage: terrastat <command> [options]   (terrastat <command> --help)\n\ncommands:\n",
             out);
  for (const auto& c : terrastat::cli::commands()) {
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  }
}

}  // namespace

int main(int argc, char* argv[]) {
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    usage(args.empty() ? stderr : stdout);
    return args.empty() ? 2 : 0;
  }
  for (const auto& c : terrastat::cli::commands()) {
    if (c.name == args[0]) {
      return c.run(std::span<const std::string_view>(args).subspan(1));
    }
  }
  std::fprintf(stderr, "terrastat: unknown command '%.*s'\n", static_cast<int>(args[0].size()),
               args[0].data());
  usage(stderr);
  return 2;
}
