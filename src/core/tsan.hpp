#pragma once
// ThreadSanitizer does not see oneTBB's own synchronisation (libtbb is not instrumented): that the
// caller's writes happen before a parallel_for's tasks run, and the tasks' writes before it
// returns. These state the two edges oneTBB guarantees, so that a report is a race in visforce's
// code; without -fsanitize=thread they are nothing. One address for every loop: a task cannot name
// a per-loop one without reading its captures first, which is the read to be ordered.
#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace visforce::detail {

inline char tsan_tasks = 0;

/// Before the loop, with the task it runs: the task is fully made before the edge.
inline void tsan_before_tasks([[maybe_unused]] const void* task) noexcept {
#if defined(__SANITIZE_THREAD__)
  asm volatile("" : : "r"(task) : "memory");
  __tsan_release(&tsan_tasks);
#endif
}

/// First and last in each task.
inline void tsan_task_begins() noexcept {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(&tsan_tasks);
#endif
}
inline void tsan_task_ends() noexcept {
#if defined(__SANITIZE_THREAD__)
  __tsan_release(&tsan_tasks);
#endif
}

/// After the loop: every task's writes are seen.
inline void tsan_after_tasks() noexcept {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(&tsan_tasks);
#endif
}

}  // namespace visforce::detail
