#pragma once
// visforce's one parallel loop: oneTBB's parallel_for over the indices [0, n), one task each, with the
// ordering oneTBB guarantees stated for ThreadSanitizer. libtbb is not instrumented, so TSan cannot
// see that the caller's writes happen before the tasks run, and the tasks' writes before the loop
// returns; the annotations state those two edges, so that a report is a race in visforce's code.
// Without -fsanitize=thread they are nothing. One address for every loop: a task cannot name a
// per-loop one without reading its captures first, which is the read to be ordered.
#include <cstddef>

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace visforce::detail {

inline char tsan_tasks = 0;

/// body(i) for i in [0, n), each index its own task (the bodies are whole runs or monodromies, far
/// heavier than a task), in `arena` when one is given. The results must depend on i alone, never
/// on which thread ran it or in what order: that is what keeps every output thread-count free.
template <class Body>
void parallel_for_index(std::size_t n, const Body& body, tbb::task_arena* arena = nullptr) {
  const auto task = [&body](std::size_t i) {
#if defined(__SANITIZE_THREAD__)
    __tsan_acquire(&tsan_tasks);
#endif
    body(i);
#if defined(__SANITIZE_THREAD__)
    __tsan_release(&tsan_tasks);
#endif
  };
  const auto loop = [&] { tbb::parallel_for(std::size_t{0}, n, std::size_t{1}, task, tbb::simple_partitioner()); };
#if defined(__SANITIZE_THREAD__)
  // The task is fully made before the edge.
  asm volatile("" : : "r"(&task) : "memory");
  __tsan_release(&tsan_tasks);
#endif
  if (arena) {
    arena->execute(loop);
  } else {
    loop();
  }
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(&tsan_tasks);
#endif
}

}  // namespace visforce::detail
