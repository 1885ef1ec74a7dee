#pragma once
// Small file and shell helpers shared by the tests that drive the command line.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace visforce::test {

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// Single-quoted for /bin/sh.
inline std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// What a command printed and how it ended.
struct CommandResult {
  int status = -1;  ///< the exit status, or -1 when the process did not exit normally
  std::string out, err;
};

/// Runs `program` with `args` in `workdir` through /bin/sh, its stdout and stderr captured in files
/// of `logdir` (outside `workdir`, so that the command's own files are all that `workdir` holds).
inline CommandResult run_command(const std::filesystem::path& workdir, const std::filesystem::path& logdir,
                                 const std::string& program, const std::vector<std::string>& args) {
  std::string cmd = "cd " + quote(workdir.string()) + " && " + quote(program);
  for (const auto& a : args) {
    cmd += ' ';
    cmd += quote(a);
  }
  cmd += " >";
  cmd += quote((logdir / "stdout.txt").string());
  cmd += " 2>";
  cmd += quote((logdir / "stderr.txt").string());
  const int rc = std::system(cmd.c_str());
  CommandResult r;
  r.status = (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
  r.out = read_text(logdir / "stdout.txt");
  r.err = read_text(logdir / "stderr.txt");
  return r;
}

/// A fresh, empty folder under the system's temporary folder for the running test, named after
/// `prefix`, the process and the test, so that parallel tests never share one.
inline std::filesystem::path fresh_test_folder(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace visforce::test
