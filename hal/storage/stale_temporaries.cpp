#include "hal/storage/stale_temporaries.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace terrastat::hal {
namespace {

// The pid of "<name>.tmp.<digits>", or 0 if the name is not of that form.
pid_t temporary_pid(std::string_view name) noexcept {
  const auto at = name.rfind(".tmp.");
  if (at == std::string_view::npos || at == 0 || at + 5 >= name.size() || name.size() - at > 15) {
    return 0;
  }
  long pid = 0;
  for (const char c : name.substr(at + 5)) {
    if (c < '0' || c > '9') {
      return 0;
    }
    pid = pid * 10 + (c - '0');
  }
  return pid > 0 && pid <= 0x3fffffff ? static_cast<pid_t>(pid) : 0;
}

bool has_prefix(std::string_view name, std::initializer_list<std::string_view> prefixes) {
  for (const std::string_view p : prefixes) {
    if (!p.empty() && name.substr(0, p.size()) == p) {
      return true;
    }
  }
  return false;
}

}  // namespace

StaleCleanup remove_dead_temporaries(const std::string& folder,
                                     std::initializer_list<std::string_view> prefixes) {
  StaleCleanup out;
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  DIR* d = dir >= 0 ? ::fdopendir(dir) : nullptr;
  if (d == nullptr) {
    out.error = folder + ": " + std::strerror(errno);
    if (dir >= 0) {
      ::close(dir);
    }
    return out;
  }
  while (const dirent* e = ::readdir(d)) {
    const std::string_view name(e->d_name);
    const pid_t pid = temporary_pid(name);
    struct stat st {};
    if (pid == 0 || !has_prefix(name, prefixes) ||
        ::fstatat(dir, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode)) {
      continue;
    }
    if (::kill(pid, 0) == 0 || errno != ESRCH) {
      ++out.kept_alive;  // running (or not ours to ask about): leave it
      continue;
    }
    if (::unlinkat(dir, e->d_name, 0) == 0 || errno == ENOENT) {
      ++out.removed;
    } else {
      ++out.failed;
      if (out.error.empty()) {
        out.error = folder + "/" + std::string(name) + ": " + std::strerror(errno);
      }
    }
  }
  ::closedir(d);
  return out;
}

}  // namespace terrastat::hal
