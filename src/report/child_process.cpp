#include "report/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "visforce/io/temp_files.hpp"


namespace visforce {

int run_child_process(const std::string& program, const std::vector<std::string>& args,
                      const std::filesystem::path& cwd, std::string* output) {
  std::vector<std::string> all;
  all.push_back(program);
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2] = {-1, -1};
  if (output && ::pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error("cannot make a pipe to " + program + ": " + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string dir = cwd.string();
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  if (output) posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  pid_t pid = 0;
  std::optional<ChildGuard> registered;  // killed by the CLI's SIGINT / SIGTERM handler
  const int rc = spawn_registered_child(pid, program.c_str(), &actions, argv.data(), registered);
  posix_spawn_file_actions_destroy(&actions);
  if (output) ::close(fds[1]);
  if (rc != 0) {
    if (output) ::close(fds[0]);
    throw std::runtime_error("cannot start " + program + ": " + std::strerror(rc));
  }
  if (output) {
    char buf[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fds[0], buf, sizeof buf);
      if (n > 0) {
        output->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        break;
      }
    }
    ::close(fds[0]);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("waiting for " + program + ": " + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace visforce
