// terrastat: offline tools around the executive (render, simulate, decode, map, ins, audit).
// The rules every command follows (exit status, stdout/stderr, outputs) are in docs/cli.md;
// main() enforces the last of them for all: standard output is checked when the command
// returns, and no exception leaves a command unreported.
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string_view>
#include <vector>

#include "tools/terrastat/command.hpp"
#include "tools/terrastat/completion.hpp"
#include "tools/terrastat/report.hpp"

#ifndef TERRASTAT_VERSION
#define TERRASTAT_VERSION "unknown"
#endif

namespace {

using terrastat::cli::kFailed;
using terrastat::cli::kUsage;

void usage(std::FILE* out) {
  std::fputs(
      "usage: terrastat <command> [options]   (terrastat <command> --help)\n"
      "       every command also takes --json (one JSON summary on stdout) and --quiet\n"
      "       terrastat --version | terrastat --completion bash (the bash completion script)\n"
      "\ncommands:\n",
      out);
  for (const auto& c : terrastat::cli::commands()) {
    std::fprintf(out, "  %-10.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  }
}

int dispatch(const std::vector<std::string_view>& args) {
  if (args.empty()) {
    usage(stderr);
    return kUsage;
  }
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    usage(stdout);
    return 0;
  }
  if (args[0] == "--completion") {
    if (args.size() != 2 || args[1] != "bash") {
      std::fputs("terrastat: --completion takes one shell: bash\n", stderr);
      return kUsage;
    }
    std::fputs(terrastat::cli::bash_completion().c_str(), stdout);
    return 0;
  }
  if (args[0] == "--version") {
    std::printf("terrastat %s\n", TERRASTAT_VERSION);
    return 0;
  }
  for (const auto& c : terrastat::cli::commands()) {
    if (c.name == args[0]) {
      return c.run(std::span<const std::string_view>(args).subspan(1));
    }
  }
  std::fprintf(stderr, "terrastat: unknown command '%.*s' (terrastat --help lists them)\n",
               static_cast<int>(args[0].size()), args[0].data());
  return kUsage;
}

}  // namespace

int main(int argc, char* argv[]) {
  // A file-size limit (RLIMIT_FSIZE) must show up as a failed write (EFBIG) that the
  // command reports, not as a signal that kills it with its temporary files in place.
  std::signal(SIGXFSZ, SIG_IGN);
  const std::vector<std::string_view> args(argv + 1, argv + argc);
  int rc = kFailed;
  try {
    rc = dispatch(args);
  } catch (const std::bad_alloc&) {
    std::fputs("terrastat: out of memory (a configured size is too large for this machine)\n",
               stderr);
    rc = kFailed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "terrastat: %s\n", e.what());
    rc = kFailed;
  }
  // Standard output is an output like any other: a full disk, /dev/full or a closed pipe
  // must not end in a silent success.
  errno = 0;
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    std::fprintf(stderr, "terrastat: writing standard output failed: %s\n",
                 errno != 0 ? std::strerror(errno) : "I/O error");
    return kFailed;
  }
  return rc;
}
