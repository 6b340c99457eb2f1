#include "test/support/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <cstring>
#include <thread>

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, no header declares it

namespace terrastat::test {
namespace {

using Clock = std::chrono::steady_clock;

bool names(const char* entry, const std::string& name) {
  return std::strncmp(entry, name.c_str(), name.size()) == 0 && entry[name.size()] == '=';
}

// The parent's environment with `env` applied, as "NAME=value" strings.
std::vector<std::string> child_environment(
    const std::vector<std::pair<std::string, std::string>>& env) {
  std::vector<std::string> out;
  for (char** e = environ; *e != nullptr; ++e) {
    bool replaced = false;
    for (const auto& [name, value] : env) {
      replaced = replaced || names(*e, name);
    }
    if (!replaced) {
      out.emplace_back(*e);
    }
  }
  for (const auto& [name, value] : env) {
    if (!value.empty()) {
      out.push_back(name);
      out.back().append("=").append(value);
    }
  }
  return out;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  p.reserve(strings.size() + 1);
  for (std::string& s : strings) {
    p.push_back(s.data());
  }
  p.push_back(nullptr);
  return p;
}

}  // namespace

ChildProcess spawn_with_stderr(const std::vector<std::string>& argv,
                               const std::vector<std::pair<std::string, std::string>>& env,
                               const std::string& stdout_path) {
  REQUIRE(!argv.empty());
  std::vector<std::string> args = argv;
  std::vector<std::string> environment = child_environment(env);
  const std::vector<char*> arg_p = pointers(args);
  const std::vector<char*> env_p = pointers(environment);
  int p[2];
  // Close-on-exec: a later child must not inherit this one's read end, which would keep the
  // pipe open after the test closed its own (the write end is dup2'd onto the child's
  // stderr, which clears the flag there).
  REQUIRE(pipe2(p, O_CLOEXEC) == 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const int out = open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out >= 0) {
      dup2(out, STDOUT_FILENO);
    }
    dup2(p[1], STDERR_FILENO);
    execve(arg_p[0], arg_p.data(), env_p.data());
    _exit(127);
  }
  close(p[1]);
  return {pid, p[0]};
}

bool read_until(int fd, const std::string& what, double timeout_s, std::string& said) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (said.find(what) == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
    if (left.count() <= 0) {
      break;
    }
    pollfd pfd{fd, POLLIN, 0};
    if (poll(&pfd, 1, static_cast<int>(left.count())) <= 0) {
      continue;  // timeout (checked above) or EINTR
    }
    char buf[512];
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      break;  // closed
    }
    said.append(buf, static_cast<std::size_t>(n));
  }
  return said.find(what) != std::string::npos;
}

int wait_exit(pid_t pid, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  pid_t done = 0;
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 && Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace terrastat::test
