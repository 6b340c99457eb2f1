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

std::size_t min_stack_bytes() noexcept {
#ifdef TERRASTAT_SANITIZED
  return std::size_t{4} << 20U;
#else
  return static_cast<std::size_t>(PTHREAD_STACK_MIN);
#endif
}

}  // namespace terrastat::sched
