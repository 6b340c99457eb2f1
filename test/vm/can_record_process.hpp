#pragma once
// `terrastat can-record` (tools/terrastat/can_recorder.hpp) as a child process: the bus's
// recorder in the VM tests, in either guest (it needs no can-utils). Test code: allocates,
// forks, blocks.
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace terrastat::test::vm {

// The classic frame start() sends until it shows in the log; readers skip it.
inline constexpr std::uint32_t kRecordMarkerId = 0x7FF;

class CanRecordProcess {
 public:
  CanRecordProcess() = default;
  CanRecordProcess(const CanRecordProcess&) = delete;
  CanRecordProcess& operator=(const CanRecordProcess&) = delete;
  CanRecordProcess(CanRecordProcess&&) = delete;
  CanRecordProcess& operator=(CanRecordProcess&&) = delete;
  ~CanRecordProcess() { (void)stop(); }

  // Runs `BINARY can-record IFNAME --out LOG EXTRA...` (stdout to /dev/null, stderr to
  // stderr_path, or inherited when empty), at SCHED_FIFO fifo_priority (0: the caller's
  // policy), on the caller's CPUs. Returns once a marker frame sent on ifname every 20 ms
  // is in the log, i.e. the recorder is bound and writing: false if that took over 4 s or
  // the recorder exited (its status in exit_status()).
  bool start(const std::string& binary, const std::string& ifname, const std::string& log,
             const std::vector<std::string>& extra = {}, const std::string& stderr_path = "",
             int fifo_priority = 0);
  // SIGTERM, then waits for the exit. Returns the exit code (128 + N for a signal N); -1 if
  // it was not running.
  int stop();
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] int exit_status() const { return status_; }

 private:
  int reap(int options);

  pid_t pid_ = -1;
  int status_ = -1;
};

// argv as execv takes it, built before fork(): the child of a threaded process (the HIL
// harness runs a bus watcher that allocates) may make only async-signal-safe calls until
// exec, so it must not copy strings. Neither copied nor moved: the pointers are into its own
// strings.
class ExecArgv {
 public:
  explicit ExecArgv(const std::vector<std::string>& argv);
  ExecArgv(const ExecArgv&) = delete;
  ExecArgv& operator=(const ExecArgv&) = delete;
  ExecArgv(ExecArgv&&) = delete;
  ExecArgv& operator=(ExecArgv&&) = delete;
  ~ExecArgv() = default;
  [[nodiscard]] char* const* data() const noexcept { return ptrs_.data(); }

 private:
  std::vector<std::string> strings_;
  std::vector<char*> ptrs_;
};

// In a forked child: argv[0] executed with argv, stdout and stderr moved to out_fd and
// err_fd (-1: left as they are); _exit(127) if it cannot be executed. Never returns; only
// async-signal-safe calls.
[[noreturn]] void exec_child(const ExecArgv& argv, int out_fd, int err_fd) noexcept;

// Runs BINARY ARGS... to its end with stdout and stderr into `output_path`; its exit code
// (128 + N for a signal N), or -1 if it ran over timeout_s (then killed).
int run_to_end(const std::vector<std::string>& argv, const std::string& output_path,
               double timeout_s);

}  // namespace terrastat::test::vm
