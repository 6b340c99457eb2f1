#include "firmware/signals.hpp"

#include <pthread.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace terrastat::firmware {

bool SignalWatch::block(std::string* error) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGHUP);
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) {
    *error = "cannot block SIGTERM/SIGINT/SIGHUP";
    return false;
  }
  fd_ = signalfd(-1, &set, SFD_CLOEXEC);
  if (fd_ < 0) {
    *error = std::string("signalfd: ") + std::strerror(errno);
    return false;
  }
  return true;
}

void* SignalWatch::watch(void* arg) noexcept {
  auto& self = *static_cast<SignalWatch*>(arg);
  (void)pthread_setname_np(pthread_self(), "signals");
  for (;;) {
    signalfd_siginfo info{};
    const ssize_t n = read(self.fd_, &info, sizeof info);
    if (n != static_cast<ssize_t>(sizeof info)) {
      if (n < 0 && errno == EINTR) {
        continue;
      }
      return nullptr;
    }
    const auto sig = static_cast<int>(info.ssi_signo);
    self.last_.store(sig);
    if (sig == SIGHUP) {
      self.hangups_.fetch_add(1);
    } else {
      self.stop_.store(true, std::memory_order_release);
    }
  }
}

bool SignalWatch::start(std::string* error) {
  pthread_t t{};
  if (pthread_create(&t, nullptr, watch, this) != 0 || pthread_detach(t) != 0) {
    *error = "cannot start the signal watcher";
    return false;
  }
  return true;
}

}  // namespace terrastat::firmware
