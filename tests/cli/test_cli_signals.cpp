// SIGINT and SIGTERM during `run`, `certify`, `sweep` and `plot`: the exit status is 128 + the
// signal (130, 143), no temporary file is left, a child (gnuplot) dies with the command, the journal
// holds whole rows (but perhaps a last one cut short, which resume drops), and the sweep started
// again ends with the sweep.csv of an uninterrupted one.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "cli_fixture.hpp"
#include "cli_process.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;

// Whether the process `pid` has a handler for `signo` (its bit in SigCgt of /proc/PID/status).
bool catches(pid_t pid, int signo) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (signo - 1)) & 1;
  }
  return false;
}

class SignalTest : public CliTest, public ::testing::WithParamInterface<int> {
 protected:
  int signo() const { return GetParam(); }

  pid_t start(const std::vector<std::string>& args) { return start_cli(kCli, work(), root(), args); }

  // Sends the signal to the child `pid` once it catches it and `ready` holds, and expects it to exit
  // with 128 + it. Before the command installs its handler the signal's default action kills it,
  // which a slow start (under the sanitizers, 0.1 s of CPU before main) would otherwise hit.
  void interrupt_when(pid_t pid, const std::function<bool()>& ready) {
    ASSERT_GT(pid, 0);
    const bool in_time = wait_until(pid, [&] { return catches(pid, signo()) && ready(); });
    if (in_time) ::kill(pid, signo());
    const Ended e = wait_for(pid);
    ASSERT_TRUE(in_time) << "it ended before it could be interrupted: " << read_text(root() / "stderr.txt");
    EXPECT_EQ(e.exit_code, 128 + signo()) << "signal " << e.signal << ": " << read_text(root() / "stderr.txt");
    expect_no_temporary_files(work());
  }
};

std::string signal_name(const ::testing::TestParamInfo<int>& info) { return info.param == SIGINT ? "SIGINT" : "SIGTERM"; }

// Whether a file named `prefix` + ".tmp." + something is in `dir`.
bool has_temporary(const fs::path& dir, const std::string& prefix) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename().string().rfind(prefix + ".tmp.", 0) == 0) return true;
  }
  return false;
}

// CPU time the process `pid` used, in clock ticks (utime + stime of /proc/PID/stat).
long cpu_ticks(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(stat.substr(close + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stol(field);
    if (i == 15) stime = std::stol(field);
  }
  return utime + stime;
}

// The processes whose parent is `pid` (field 4 of /proc/N/stat).
std::vector<pid_t> children_of(pid_t pid) {
  std::vector<pid_t> found;
  std::error_code ec;
  for (fs::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(it->path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));
    std::string state;
    pid_t parent = 0;
    if (fields >> state >> parent && parent == pid) found.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return found;
}

TEST_P(SignalTest, RunWhileWritingTrajectoryCsv) {
  // 20,000 samples: trajectory.csv is being written for long enough to be caught at it.
  const pid_t pid = start({"run", scenario_path("paper_l2_gain_a"), "--out", "r", "--set", "simulation.duration=20"});
  interrupt_when(pid, [&] { return has_temporary(work() / "r", "trajectory.csv"); });
  EXPECT_FALSE(fs::exists(work() / "r/trajectory.csv"));
  EXPECT_FALSE(fs::exists(work() / "r/summary.json"));
}

TEST_P(SignalTest, CertifyMidSearch) {
  // The worst-case search takes seconds; interrupted once the command has used a tenth of a second.
  const pid_t pid = start({"certify", scenario_path("paper_l2_gain_a"), "--out", "c"});
  interrupt_when(pid, [&] { return cpu_ticks(pid) >= 10; });
  EXPECT_FALSE(fs::exists(work() / "c/certificate.json"));
}

TEST_P(SignalTest, SweepResumesToTheUninterruptedCsv) {
  const fs::path file = root() / "s.yaml";
  write_text(file, "base: " + scenario_path("paper_l2_gain_a") + "\nseed: 11\n" +
                       "grid:\n  simulation.duration: [0.3]\n  controller.K_p: [[80, 40], [5, 2.5]]\n"
                       "random:\n  camera.depth: {uniform: [0.4, 0.6]}\n  arm.masses[0]: {normal: [1.0, 0.1]}\n"
                       "runs: 100\n");
  const std::vector<std::string> args{"sweep", file.string(), "--out", "s", "--threads", "2"};
  const fs::path ref = root() / "ref";
  fs::create_directories(ref);
  ASSERT_EQ(wait_for(start_cli(kCli, ref, root(), args)).exit_code, 0) << read_text(root() / "stderr.txt");
  const std::string whole = read_text(ref / "s/sweep.csv");
  const auto reference_lines = split(read_text(ref / "s/sweep.journal"), '\n');
  const std::set<std::string> reference(reference_lines.begin(), reference_lines.end());

  const fs::path journal = work() / "s/sweep.journal";
  const pid_t pid = start(args);
  interrupt_when(pid, [&] { return fs::exists(journal) && split(read_text(journal), '\n').size() >= 8; });
  EXPECT_FALSE(fs::exists(work() / "s/sweep.csv"));
  // Whole rows of the uninterrupted sweep, each once; only the last may be cut short.
  const std::string text = read_text(journal);
  const auto rows = split(text, '\n');
  ASSERT_GE(rows.size(), 2u);
  std::set<std::string> seen;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    EXPECT_TRUE(reference.count(rows[i])) << "line " << i + 1 << ": " << rows[i];
    EXPECT_TRUE(seen.insert(rows[i]).second) << "twice: " << rows[i];
  }
  EXPECT_LT(seen.size(), reference.size()) << "it had finished";

  const Ended resumed = wait_for(start(args));
  ASSERT_EQ(resumed.exit_code, 0) << read_text(root() / "stderr.txt");
  EXPECT_NE(read_text(root() / "stdout.txt").find("resumed"), std::string::npos);
  EXPECT_EQ(read_text(work() / "s/sweep.csv"), whole);
}

// gnuplot dies with the command, also when only the command got the signal (kill(pid), not the
// process group): its handler kills and reaps it before removing the temporary files.
TEST_P(SignalTest, PlotTakesGnuplotWithIt) {
  ASSERT_EQ(run({"run", scenario_path("paper_l2_gain_a"), "--out", "r", "--set", "simulation.duration=0.5"}).status, 0);
  const pid_t pid = start({"plot", "r", "--out", "f"});
  std::vector<pid_t> children;
  interrupt_when(pid, [&] { return !(children = children_of(pid)).empty(); });
  ASSERT_FALSE(children.empty());
  for (const pid_t child : children) {
    EXPECT_FALSE(fs::exists("/proc/" + std::to_string(child))) << "child " << child << " outlived the command";
  }
}

INSTANTIATE_TEST_SUITE_P(Signals, SignalTest, ::testing::Values(SIGINT, SIGTERM), signal_name);

}  // namespace
