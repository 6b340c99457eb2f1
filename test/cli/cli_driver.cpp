#include "test/cli/cli_driver.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

namespace terrastat::test {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

RunResult run_terrastat(const std::vector<std::string>& args, const RunOptions& o) {
  static int counter = 0;
  const fs::path tmp = fs::temp_directory_path() /
                       ("cli-run-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  const std::string out_path = o.stdout_path.empty() ? tmp.string() + ".out" : o.stdout_path;
  const std::string err_path = tmp.string() + ".err";
  std::vector<std::string> argv_s = {TERRASTAT_BINARY};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(argv_s.size() + 1);
  for (auto& s : argv_s) {
    argv.push_back(s.data());
  }
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (out < 0 || err < 0 || in < 0) {
      ::_exit(126);
    }
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    if (o.fsize_limit >= 0) {
      const rlimit lim{static_cast<rlim_t>(o.fsize_limit), static_cast<rlim_t>(o.fsize_limit)};
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    if (o.as_limit >= 0) {
      const rlimit lim{static_cast<rlim_t>(o.as_limit), static_cast<rlim_t>(o.as_limit)};
      ::setrlimit(RLIMIT_AS, &lim);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  RunResult r;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(o.timeout_s);
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
  }
  if (o.stdout_path.empty()) {
    r.out = read_text(out_path);
    fs::remove(out_path);
  }
  r.err = read_text(err_path);
  fs::remove(err_path);
  return r;
}

Snapshot snapshot(const fs::path& dir) {
  Snapshot s;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; it != end; it.increment(ec)) {
    if (!it->is_regular_file()) {
      continue;
    }
    const std::string body = read_text(it->path());
    s[fs::relative(it->path(), dir).string()] =
        std::to_string(body.size()) + ":" + std::to_string(std::hash<std::string>{}(body));
  }
  return s;
}

}  // namespace terrastat::test
