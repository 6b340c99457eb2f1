#include "sched/os_hooks.hpp"

#include <sys/mman.h>

#include <cerrno>

namespace terrastat::sched {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TERRASTAT_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TERRASTAT_SANITIZED 1
#endif
#endif

int real_lock_memory() noexcept {
#ifdef TERRASTAT_SANITIZED
  return ENOTSUP;
#else
  return ::mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? 0 : errno;
#endif
}

int real_create_thread(pthread_t* thread, const pthread_attr_t* attr, void* (*fn)(void*),
                       void* arg) noexcept {
  return ::pthread_create(thread, attr, fn, arg);
}

}  // namespace

OsHooks real_os_hooks() noexcept { return {&real_lock_memory, &real_create_thread}; }

}  // namespace terrastat::sched
