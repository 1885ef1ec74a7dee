#pragma once
// The command line started on a pseudo-terminal, as from an interactive shell: what it wrote to the
// terminal (stdout and stderr both) and how it ended.
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

namespace visforce::cli_test {

struct TerminalResult {
  int status = -1;   ///< the exit status, or -1 when the process did not exit normally
  std::string text;  ///< everything written to the terminal (the terminal writes "\n" as "\r\n")
};

inline TerminalResult run_on_terminal(const std::string& cli, const std::filesystem::path& workdir,
                                      const std::vector<std::string>& args) {
  std::vector<std::string> all{cli};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid < 0) return {};
  if (pid == 0) {
    if (::chdir(workdir.c_str()) != 0) ::_exit(126);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  TerminalResult r;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) {
      r.text.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child has closed its side
    }
  }
  ::close(master);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace visforce::cli_test
