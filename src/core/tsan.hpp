#pragma once
// ThreadSanitizer does not see oneTBB's own synchronisation (libtbb is not instrumented): that the
// caller's writes happen before a parallel_for's tasks run, and the tasks' writes before it
// returns. tsan_ordered_loop states the two edges oneTBB guarantees, so that a report is a race in
// visforce's code; without -fsanitize=thread it is the loop alone. One address for every loop: a
// task cannot name a per-loop one without reading its captures first, which is the read to be
// ordered. Core includes no oneTBB header: the loop itself is the caller's.
#include <cstddef>

// GCC says -fsanitize=thread by __SANITIZE_THREAD__, clang by __has_feature(thread_sanitizer).
#if defined(__SANITIZE_THREAD__)
#define VISFORCE_TSAN_EDGES 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VISFORCE_TSAN_EDGES 1
#endif
#endif

#if defined(VISFORCE_TSAN_EDGES)
#include <sanitizer/tsan_interface.h>
#endif

namespace visforce::detail {

inline char tsan_tasks = 0;

/// loop(task) with task(i) = body(i) between the two edges: `loop` is the caller's parallel loop
/// over its indices (tbb::parallel_for, in an arena or not), `body` what each index does.
template <class Body, class Loop>
void tsan_ordered_loop(const Body& body, const Loop& loop) {
  const auto task = [&body](std::size_t i) {
#if defined(VISFORCE_TSAN_EDGES)
    __tsan_acquire(&tsan_tasks);
#endif
    body(i);
#if defined(VISFORCE_TSAN_EDGES)
    __tsan_release(&tsan_tasks);
#endif
  };
#if defined(VISFORCE_TSAN_EDGES)
  // The task is fully made before the edge.
  asm volatile("" : : "r"(&task) : "memory");
  __tsan_release(&tsan_tasks);
#endif
  loop(task);
#if defined(VISFORCE_TSAN_EDGES)
  __tsan_acquire(&tsan_tasks);
#endif
}

}  // namespace visforce::detail
