#pragma once
// A binary run as a child process by the host tests that judge terrastatd (or the CLI) as a
// process: started with stderr into a pipe, read until it says something, awaited with a
// bound. Test code: allocates, blocks, REQUIREs on failure. The bench VM's rig has its own
// (test/vm/hil_rig.hpp: SCHED_OTHER children of a real-time harness).
#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace terrastat::test {

struct ChildProcess {
  pid_t pid = -1;
  int err = -1;  // read end of the child's stderr (the caller closes it)
};

// `argv` executed (argv[0] a path) with stdout on `stdout_path` (default /dev/null) and
// stderr into a pipe. `env`: (NAME, value) set in the child's environment, value "" removes
// NAME. argv and the environment are built before fork(): the child of a threaded process
// may make only async-signal-safe calls until exec.
ChildProcess spawn_with_stderr(const std::vector<std::string>& argv,
                               const std::vector<std::pair<std::string, std::string>>& env = {},
                               const std::string& stdout_path = "/dev/null");

// Appends what `fd` delivers to `said` until `what` is in it, the pipe closes or timeout_s
// passes (poll: bounded even if the child neither writes nor exits). True when `what` came.
bool read_until(int fd, const std::string& what, double timeout_s, std::string& said);

// The child's exit code, waited for up to timeout_s; -1 when it was still running then
// (killed with SIGKILL and reaped) or ended by a signal.
int wait_exit(pid_t pid, double timeout_s);

}  // namespace terrastat::test
