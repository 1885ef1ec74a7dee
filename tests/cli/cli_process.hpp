#pragma once
// The command line started in a child process the test controls: under a file-size limit (a full
// disk without privileges), with something planted just before it starts (its process id known),
// or to be sent a signal mid-work.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "text_files.hpp"

namespace visforce::cli_test {

struct ChildOptions {
  /// RLIMIT_FSIZE in bytes: a write past it fails with EFBIG (SIGXFSZ is ignored), as on a full disk.
  std::optional<rlim_t> file_size_limit;
  /// Run in the child just before exec, with getpid() the CLI's process id (e.g. to plant a file at
  /// a temporary name).
  std::function<void()> before_exec;
};

/// `cli args` started in `workdir`, stdout and stderr into `logdir`/stdout.txt and stderr.txt.
inline pid_t start_cli(const std::string& cli, const std::filesystem::path& workdir, const std::filesystem::path& logdir,
                       const std::vector<std::string>& args, const ChildOptions& o = {}) {
  const std::string out = (logdir / "stdout.txt").string(), err = (logdir / "stderr.txt").string();
  std::vector<std::string> all{cli};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // The child: only what is safe between fork and exec, and _exit on any failure.
  if (::chdir(workdir.c_str()) != 0) ::_exit(126);
  const int fd_out = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int fd_err = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd_out < 0 || fd_err < 0 || ::dup2(fd_out, 1) < 0 || ::dup2(fd_err, 2) < 0) ::_exit(126);
  // As from a terminal, whatever this test inherited (a background job ignores SIGINT).
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  if (o.before_exec) o.before_exec();
  if (o.file_size_limit) {
    ::signal(SIGXFSZ, SIG_IGN);  // kept across exec: EFBIG instead of the signal
    const rlimit limit{*o.file_size_limit, *o.file_size_limit};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
  }
  ::execv(cli.c_str(), argv.data());
  ::_exit(127);
}

/// How a child ended.
struct Ended {
  int exit_code = -1;  ///< its exit status, or -1 when it was killed by a signal
  int signal = 0;      ///< the signal that killed it, or 0
};

inline Ended wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return {};
  }
  if (WIFEXITED(status)) return {WEXITSTATUS(status), 0};
  if (WIFSIGNALED(status)) return {-1, WTERMSIG(status)};
  return {};
}

/// Polls `ready` every millisecond until it holds (true) or the child `pid` has ended (false). The
/// 10-minute bound only keeps a broken build from hanging the suite; it is no timing limit.
inline bool wait_until(pid_t pid, const std::function<bool()>& ready) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(10);
  while (std::chrono::steady_clock::now() < give_up) {
    if (ready()) return true;
    siginfo_t info{};
    // WNOWAIT: the child stays to be waited for by wait_for.
    if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

}  // namespace visforce::cli_test
