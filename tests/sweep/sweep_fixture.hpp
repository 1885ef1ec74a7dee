#pragma once
// What the sweep tests share: the binary, the base scenario, a short sweep, and a fixture with its
// own folder that runs the binary in it.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "text_files.hpp"

namespace visforce::test {

namespace fs = std::filesystem;

inline const std::string kCli = VISFORCE_CLI;
inline const std::string kGainA = std::string(VISFORCE_SOURCE_DIR) + "/scenarios/paper_l2_gain_a.yaml";

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}
// A short sweep: Gain A cut to 0.3 s, two gain sets, three random keys, `runs` draws per point.
inline std::string small_sweep(int runs, const std::string& extra = "") {
  return "base: " + kGainA + "\nseed: 11\n" +
         "grid:\n  simulation.duration: [0.3]\n  controller.K_p: [[80, 40], [5, 2.5]]\n"
         "random:\n  camera.depth: {uniform: [0.4, 0.6]}\n  arm.masses[0]: {normal: [1.0, 0.1]}\n"
         "  controller.K_Fc[1]: {log_uniform: [0.005, 0.05]}\n"
         "runs: " + std::to_string(runs) + "\n" + extra;
}

// `visforce sweep FILE --out OUT --threads N` in a child process writing to `log`; its process id.
inline pid_t start_sweep(const fs::path& file, const fs::path& out, const fs::path& log, int threads = 1) {
  const std::string n = std::to_string(threads);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(kCli.c_str(), kCli.c_str(), "sweep", file.c_str(), "--out", out.c_str(), "--threads", n.c_str(),
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  return pid;
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = visforce::test::fresh_test_folder("visforce_sweep");
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }

  fs::path root() const { return root_; }

  fs::path write_sweep(const std::string& text, const std::string& name = "sweep.yaml") const {
    write_text(root_ / name, text);
    return root_ / name;
  }

  // Runs the binary in root(); returns the exit status, with stdout and stderr in out_ and err_.
  int run(const std::vector<std::string>& args) {
    const visforce::test::CommandResult r = visforce::test::run_command(root_, root_, kCli, args);
    out_ = r.out;
    err_ = r.err;
    return r.status;
  }

  std::string out_, err_;

 private:
  fs::path root_;
};

}  // namespace visforce::test
