#pragma once
// The two privileged calls the executive makes, behind function pointers so that a test
// can make them fail the way an unprivileged container does (EPERM) on a machine where
// they would succeed.
#include <pthread.h>

#include <cstddef>

namespace terrastat::sched {

struct OsHooks {
  // mlockall(MCL_CURRENT | MCL_FUTURE); returns 0 or an errno value.
  int (*lock_memory)() noexcept = nullptr;
  // pthread_create; returns 0 or an errno value (EPERM when SCHED_FIFO is not allowed).
  int (*create_thread)(pthread_t* thread, const pthread_attr_t* attr, void* (*fn)(void*),
                       void* arg) noexcept = nullptr;
};

// The real calls. Under ASan/TSan lock_memory does not lock (locking the sanitizers'
// terabytes of shadow mappings would exhaust memory) and returns ENOTSUP instead, so the
// run is recorded as not memory-locked.
OsHooks real_os_hooks() noexcept;

// Smallest thread stack the executive will give a task: PTHREAD_STACK_MIN, or 4 MiB under
// the sanitizers, whose pthread_create needs about 1 MiB of its own on the stack.
std::size_t min_stack_bytes() noexcept;

}  // namespace terrastat::sched
