#include "visforce/io/temp_files.hpp"

#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>

extern char** environ;

namespace visforce {
namespace {

// A slot is free (0), being filled or emptied (1, skipped by the handler) or in use (2).
constexpr int kFree = 0, kBusy = 1, kUsed = 2;

struct PathSlot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
struct ChildSlot {
  std::atomic<int> state{kFree};
  pid_t pid = 0;
};

PathSlot g_paths[64];
ChildSlot g_children[16];

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

template <class Slot, std::size_t N>
int claim(Slot (&slots)[N]) noexcept {
  for (std::size_t i = 0; i < N; ++i) {
    int expected = kFree;
    if (slots[i].state.compare_exchange_strong(expected, kBusy, std::memory_order_acquire)) return static_cast<int>(i);
  }
  return -1;
}

template <class Slot, std::size_t N>
void release(Slot (&slots)[N], int slot) noexcept {
  if (slot >= 0) slots[slot].state.store(kFree, std::memory_order_release);
}

}  // namespace

TempFileGuard::TempFileGuard(const std::filesystem::path& path) noexcept {
  const std::string& text = path.native();
  if (text.size() >= PATH_MAX) return;
  slot_ = claim(g_paths);
  if (slot_ < 0) return;
  std::memcpy(g_paths[slot_].path, text.c_str(), text.size() + 1);
  g_paths[slot_].state.store(kUsed, std::memory_order_release);
}

TempFileGuard::~TempFileGuard() { release(g_paths, slot_); }

ChildGuard::ChildGuard(pid_t pid) noexcept {
  slot_ = claim(g_children);
  if (slot_ < 0) return;
  g_children[slot_].pid = pid;
  g_children[slot_].state.store(kUsed, std::memory_order_release);
}

ChildGuard::~ChildGuard() { release(g_children, slot_); }

InterruptsBlocked::InterruptsBlocked() noexcept {
  sigset_t interrupts;
  sigemptyset(&interrupts);
  sigaddset(&interrupts, SIGINT);
  sigaddset(&interrupts, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &interrupts, &old_);
}

InterruptsBlocked::~InterruptsBlocked() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

int spawn_registered_child(pid_t& pid, const char* program, const posix_spawn_file_actions_t* actions,
                           char* const argv[], std::optional<ChildGuard>& guard) noexcept {
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  int rc = 0;
  {
    const InterruptsBlocked blocked;
    rc = ::posix_spawnp(&pid, program, actions, &attr, argv, environ);
    if (rc == 0) guard.emplace(pid);
  }
  posix_spawnattr_destroy(&attr);
  return rc;
}

void clean_up_for_signal() noexcept {
  // The children first: a child still running could create its output after the unlink.
  for (ChildSlot& c : g_children) {
    if (c.state.load(std::memory_order_acquire) != kUsed) continue;
    ::kill(c.pid, SIGKILL);
    while (::waitpid(c.pid, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  for (PathSlot& p : g_paths) {
    if (p.state.load(std::memory_order_acquire) == kUsed) ::unlink(p.path);
  }
}

}  // namespace visforce
