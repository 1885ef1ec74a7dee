#pragma once
// The temporary files and child processes in progress, for a signal handler: on SIGINT or SIGTERM
// the command line kills the children and removes the files before it exits. Fixed-size and
// lock-free, so that the handler may read it on any thread at any moment.
#include <signal.h>
#include <spawn.h>
#include <sys/types.h>

#include <filesystem>
#include <optional>

namespace visforce {

/// Registers `path` (before the file is created) until the guard goes (after its rename or
/// removal). A full registry (more than 64 at once) registers nothing: the file is then left
/// behind by a signal, as it would be by a kill.
class TempFileGuard {
 public:
  explicit TempFileGuard(const std::filesystem::path& path) noexcept;
  ~TempFileGuard();
  TempFileGuard(const TempFileGuard&) = delete;
  TempFileGuard& operator=(const TempFileGuard&) = delete;

 private:
  int slot_ = -1;
};

/// Registers a child process (gnuplot, ffmpeg) while it runs, until the guard goes.
class ChildGuard {
 public:
  explicit ChildGuard(pid_t pid) noexcept;
  ~ChildGuard();
  ChildGuard(const ChildGuard&) = delete;
  ChildGuard& operator=(const ChildGuard&) = delete;

 private:
  int slot_ = -1;
};

/// SIGINT and SIGTERM blocked on this thread while it lives: a child started under it is registered
/// before the handler can run here (a signal sent meanwhile waits). Start the child with an empty
/// signal mask (POSIX_SPAWN_SETSIGMASK).
class InterruptsBlocked {
 public:
  InterruptsBlocked() noexcept;
  ~InterruptsBlocked();
  InterruptsBlocked(const InterruptsBlocked&) = delete;
  InterruptsBlocked& operator=(const InterruptsBlocked&) = delete;

 private:
  sigset_t old_;
};

/// posix_spawnp(`pid`, `program`, `actions`, argv, environ) with an empty signal mask for the child,
/// whatever this thread blocks, and the child registered into `guard` under InterruptsBlocked, so
/// that no handler runs between its start and its registration. Returns posix_spawnp's status.
int spawn_registered_child(pid_t& pid, const char* program, const posix_spawn_file_actions_t* actions,
                           char* const argv[], std::optional<ChildGuard>& guard) noexcept;

/// Async-signal-safe: kills (SIGKILL) and reaps every registered child, then unlinks every
/// registered temporary file.
void clean_up_for_signal() noexcept;

}  // namespace visforce
