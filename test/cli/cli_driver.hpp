#pragma once
// Runs the built `terrastat` binary as a user would (fork + exec), with stdout and stderr
// captured, optionally stdout sent to a given file (/dev/full) and a file-size limit
// (RLIMIT_FSIZE) applied to the child, and a timeout (a hang is a failure, not a stuck
// test). Test-only; allocates freely.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace terrastat::test {

struct RunOptions {
  std::string stdout_path;     // empty: captured
  long long fsize_limit = -1;  // bytes; -1: none
  long long as_limit = -1;     // address space (RLIMIT_AS), bytes; -1: none
  int timeout_s = 60;
};

struct RunResult {
  int exit_code = -1;  // -1 when killed by a signal (crash, timeout)
  int signal = 0;
  bool timed_out = false;
  std::string out;
  std::string err;
};

RunResult run_terrastat(const std::vector<std::string>& args, const RunOptions& options = {});

// Path, size and content hash of every file under `dir` (recursively), to prove that a
// failed command changed nothing and left nothing behind.
using Snapshot = std::map<std::string, std::string>;
Snapshot snapshot(const std::filesystem::path& dir);

std::string read_text(const std::filesystem::path& p);
void write_bytes(const std::filesystem::path& p, const std::string& bytes);

}  // namespace terrastat::test
