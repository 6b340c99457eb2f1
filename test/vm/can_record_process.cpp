#include "test/vm/can_record_process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <thread>

#include "hal/can/socketcan.hpp"
#include "test/vm/vm_support.hpp"

namespace terrastat::test::vm {

namespace {

int decode_status(int status) {
  if (WIFEXITED(status)) {
    return WEXITSTATUS(status);
  }
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

}  // namespace

ExecArgv::ExecArgv(const std::vector<std::string>& argv) : strings_(argv) {
  ptrs_.reserve(strings_.size() + 1);
  for (std::string& a : strings_) {
    ptrs_.push_back(a.data());
  }
  ptrs_.push_back(nullptr);
}

[[noreturn]] void exec_child(const ExecArgv& argv, int out_fd, int err_fd) noexcept {
  if (out_fd >= 0) {
    dup2(out_fd, STDOUT_FILENO);
  }
  if (err_fd >= 0) {
    dup2(err_fd, STDERR_FILENO);
  }
  execv(argv.data()[0], argv.data());
  _exit(127);
}

bool CanRecordProcess::start(const std::string& binary, const std::string& ifname,
                             const std::string& log, const std::vector<std::string>& extra,
                             const std::string& stderr_path, int fifo_priority) {
  (void)stop();
  std::vector<std::string> argv = {binary, "can-record", ifname, "--out", log};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const ExecArgv args(argv);
  const pid_t p = fork();
  if (p < 0) {
    return false;
  }
  if (p == 0) {
    if (fifo_priority > 0) {
      sched_param sp{};
      sp.sched_priority = fifo_priority;
      (void)sched_setscheduler(0, SCHED_FIFO, &sp);
    }
    const int out = open("/dev/null", O_WRONLY);
    const int err =
        stderr_path.empty() ? -1 : open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    exec_child(args, out, err);
  }
  pid_ = p;
  status_ = -1;
  hal::CanSocket s;
  hal::CanSocketOptions o;
  o.fd = false;
  if (s.open(ifname.c_str(), o) != hal::CanOpenStatus::ok) {
    return false;
  }
  hal::CanFrame marker;
  marker.id = kRecordMarkerId;
  for (int i = 0; i < 200; ++i) {
    (void)s.send(marker);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!read_text(log).empty()) {
      return true;
    }
    if (reap(WNOHANG) > 0) {
      return false;  // it ended: a bad argument, a missing interface
    }
  }
  return false;
}

int CanRecordProcess::reap(int options) {
  int status = 0;
  pid_t r = 0;
  do {
    r = waitpid(pid_, &status, options);
  } while (r < 0 && errno == EINTR);
  if (r == pid_) {
    status_ = decode_status(status);
    pid_ = -1;
  }
  return r;
}

int CanRecordProcess::stop() {
  if (pid_ <= 0) {
    return -1;
  }
  kill(pid_, SIGTERM);
  (void)reap(0);
  return status_;
}

int run_to_end(const std::vector<std::string>& argv, const std::string& output_path,
               double timeout_s) {
  const ExecArgv args(argv);
  const pid_t p = fork();
  if (p < 0) {
    return -1;
  }
  if (p == 0) {
    const int out = open(output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    exec_child(args, out, out);
  }
  const TimeNs end = monotonic_now_ns() + static_cast<TimeNs>(timeout_s * 1e9);
  int status = 0;
  while (waitpid(p, &status, WNOHANG) == 0) {
    if (monotonic_now_ns() > end) {
      kill(p, SIGKILL);
      waitpid(p, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return decode_status(status);
}

}  // namespace terrastat::test::vm
