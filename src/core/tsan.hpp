#pragma once
// ThreadSanitizer does not see oneTBB's own synchronisation (libtbb is not instrumented): that the
// caller's writes happen before a parallel_for's tasks run, and the tasks' writes before it
// returns. These state the two edges oneTBB guarantees, on one address per loop, so that a report
// is a race in visforce's code; without -fsanitize=thread they are nothing.
#if defined(__SANITIZE_THREAD__)
#include <sanitizer/tsan_interface.h>
#endif

namespace visforce::detail {

/// Everything this thread wrote so far happens before what a later tsan_acquire(p) thread reads.
inline void tsan_release([[maybe_unused]] const void* p) noexcept {
#if defined(__SANITIZE_THREAD__)
  __tsan_release(const_cast<void*>(p));
#endif
}

inline void tsan_acquire([[maybe_unused]] const void* p) noexcept {
#if defined(__SANITIZE_THREAD__)
  __tsan_acquire(const_cast<void*>(p));
#endif
}

}  // namespace visforce::detail
