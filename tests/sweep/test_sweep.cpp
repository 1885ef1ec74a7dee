// Sweeps: the sweep file's validation, the draws, the order of runs, and through the real binary:
// identical output whatever the thread count, a sweep killed with SIGKILL and started again, and
// shards merged into the unsharded sweep.csv byte for byte.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "text_files.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sweep/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using namespace visforce;

const std::string kCli = VISFORCE_CLI;
const std::string kGainA = std::string(VISFORCE_SOURCE_DIR) + "/scenarios/paper_l2_gain_a.yaml";

using visforce::test::quote;
using visforce::test::read_text;
using visforce::test::write_text;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) out.push_back(line);
  return out;
}

// A short sweep: Gain A cut to 0.3 s, two gain sets, three random keys, `runs` draws per point.
std::string small_sweep(int runs, const std::string& extra = "") {
  return "base: " + kGainA + "\nseed: 11\n" +
         "grid:\n  simulation.duration: [0.3]\n  controller.K_p: [[80, 40], [5, 2.5]]\n"
         "random:\n  camera.depth: {uniform: [0.4, 0.6]}\n  arm.masses[0]: {normal: [1.0, 0.1]}\n"
         "  controller.K_Fc[1]: {log_uniform: [0.005, 0.05]}\n"
         "runs: " + std::to_string(runs) + "\n" + extra;
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) {
      if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    root_ = fs::temp_directory_path() / ("visforce_sweep_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(root_);
    fs::create_directories(root_);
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
    std::string cmd = "cd " + quote(root_.string()) + " && " + quote(kCli);
    for (const auto& a : args) {
      cmd += ' ';
      cmd += quote(a);
    }
    cmd += " >";
    cmd += quote((root_ / "stdout.txt").string());
    cmd += " 2>";
    cmd += quote((root_ / "stderr.txt").string());
    const int rc = std::system(cmd.c_str());
    out_ = read_text(root_ / "stdout.txt");
    err_ = read_text(root_ / "stderr.txt");
    return (rc != -1 && WIFEXITED(rc)) ? WEXITSTATUS(rc) : -1;
  }

  std::string out_, err_;

 private:
  fs::path root_;
};

SweepSpec load_text(const fs::path& file) { return load_sweep_file(file.string()); }

// The problems load_sweep_file reports for a sweep file, joined; empty when it is valid.
std::string problems(const fs::path& file) {
  try {
    (void)load_sweep_file(file.string());
  } catch (const ScenarioError& e) {
    std::string all;
    for (const auto& p : e.problems()) all += p + "\n";
    return all;
  }
  return "";
}

// --- the draws -------------------------------------------------------------------------------

TEST(SweepRandom, SameSeedAndIndexGiveTheSameDrawsOthersDiffer) {
  SweepRandom a(7, 3), b(7, 3), c(7, 4), d(8, 3);
  const double x = a.uniform01();
  EXPECT_EQ(x, b.uniform01());
  EXPECT_NE(x, c.uniform01());
  EXPECT_NE(x, d.uniform01());
}

TEST(SweepRandom, DistributionsHaveTheirRangeMeanAndSpread) {
  // 20000 draws, each from its own run index as in a sweep: the standard error of a mean is
  // sd / √20000 ≈ 0.007 sd, so 5 standard errors (0.035 sd) bound the sample mean safely while
  // still catching a wrong formula (e.g. a missing factor 2 or a swapped parameter).
  constexpr int n = 20000;
  double su = 0, sn = 0, sn2 = 0, sl = 0;
  for (int i = 0; i < n; ++i) {
    SweepRandom r(42, static_cast<std::uint64_t>(i));
    const double u = r.draw(SweepDistribution::uniform, 2.0, 4.0);
    ASSERT_GE(u, 2.0);
    ASSERT_LT(u, 4.0);
    su += u;
    const double g = r.draw(SweepDistribution::normal, 1.0, 0.1);
    sn += g;
    sn2 += (g - 1.0) * (g - 1.0);
    const double l = r.draw(SweepDistribution::log_uniform, 0.005, 0.05);
    ASSERT_GE(l, 0.005);
    ASSERT_LT(l, 0.05);
    sl += std::log(l);
  }
  EXPECT_NEAR(su / n, 3.0, 0.035 * (2.0 / std::sqrt(12.0)));
  EXPECT_NEAR(sn / n, 1.0, 0.035 * 0.1);
  // The sample variance of a normal has relative standard error √(2/n) ≈ 0.01: 5 of them.
  EXPECT_NEAR(std::sqrt(sn2 / n), 0.1, 0.05 * 0.1);
  // log of a log-uniform draw is uniform on [ln a, ln b].
  const double la = std::log(0.005), lb = std::log(0.05);
  EXPECT_NEAR(sl / n, 0.5 * (la + lb), 0.035 * (lb - la) / std::sqrt(12.0));
}

// --- the sweep file --------------------------------------------------------------------------

TEST_F(SweepTest, RunsAreGridPointsTimesDrawsLastGridKeyFastest) {
  const SweepSpec spec = load_text(write_sweep(
      "base: " + kGainA + "\ngrid:\n  controller.K_p: [[80, 40], [5, 2.5]]\n  wall.stiffness: [[200, 0], [400, 0], [300, 0]]\n"
      "random:\n  camera.depth: {uniform: [0.4, 0.6]}\nruns: 2\n"));
  EXPECT_EQ(spec.grid_points(), 6u);
  EXPECT_EQ(spec.run_count(), 12u);
  // Run 5 = grid point 2 (K_p first value, stiffness third), draw 1.
  const auto v = sweep_run_values(spec, 5);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], "[80, 40]");
  EXPECT_EQ(v[1], "[300, 0]");
  EXPECT_EQ(v, sweep_run_values(spec, 5));
  EXPECT_NE(v[2], sweep_run_values(spec, 4)[2]);
  const auto cols = sweep_columns(spec);
  ASSERT_GE(cols.size(), 6u);
  EXPECT_EQ(cols[0], "index");
  EXPECT_EQ(cols[1], "controller.K_p");
  EXPECT_EQ(cols[2], "wall.stiffness");
  EXPECT_EQ(cols[3], "camera.depth");
  EXPECT_EQ(cols[4], "status");
  EXPECT_EQ(cols.back(), "message");
  // The base is relative to the sweep file.
  fs::create_directories(root() / "sub");
  fs::copy_file(kGainA, root() / "base.yaml");
  const SweepSpec rel = load_text(write_sweep("base: ../base.yaml\n", "sub/rel.yaml"));
  EXPECT_EQ(rel.run_count(), 1u);
  EXPECT_EQ(fs::canonical(rel.base), fs::canonical(root() / "base.yaml"));
}

TEST_F(SweepTest, InvalidSweepFilesNameTheKey) {
  const std::string base = "base: " + kGainA + "\n";
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> cases = {
      {"seed: 1\n", "base"},
      {"base: nowhere.yaml\n", "nowhere.yaml"},
      {base + "gird:\n  controller.K_p: [[1, 1]]\n", "gird: unknown key"},
      {base + "grid:\n  controller.K_p: [[-5, 2.5]]\n", "controller.K_p[0] = -5"},
      {base + "grid:\n  controller.K_pp: [[5, 2.5]]\n", "controller.K_pp"},
      {base + "grid:\n  arm.masses[5]: [1.0]\n", "arm.masses[5]"},
      {base + "grid:\n  controller.K_p: []\n", "non-empty list"},
      {base + "random:\n  camera.depth: {uniform: [0.6, 0.4]}\n", "random.camera.depth.uniform"},
      {base + "random:\n  camera.depth: {normal: [0.5, -1]}\n", "sd >= 0"},
      {base + "random:\n  camera.depth: {log_uniform: [0, 0.5]}\n", "0 < lo < hi"},
      {base + "random:\n  camera.depth: {gamma: [1, 2]}\n", "unknown distribution"},
      {base + "random:\n  camera.depth: {uniform: [0.4]}\n", "two finite numbers"},
      {base + "random:\n  camera.depth: {uniform: [-0.6, -0.4]}\n", "camera.depth"},
      {base + "random:\n  controller.K_p: {uniform: [1, 2]}\n", "controller.K_p"},
      {base + "grid:\n  camera.depth: [0.5]\nrandom:\n  camera.depth: {uniform: [0.4, 0.6]}\n", "varied twice"},
      {base + "runs: 0\n", "runs = 0"},
      {base + "runs: 5\n", "runs = 5"},
      {base + "seed: -3\n", "seed = -3"},
      {base + "certify: maybe\n", "certify = maybe"},
      // Each value is valid alone, the combination is not: com 0.25 m on a 0.2 m link.
      {base + "grid:\n  arm.lengths: [[0.3, 0.3], [0.2, 0.3]]\n  arm.com: [[0.25, 0.15]]\n", "grid point"},
  };
  for (const Case& c : cases) {
    const std::string p = problems(write_sweep(c.text));
    EXPECT_NE(p.find(c.expect), std::string::npos) << "file:\n" << c.text << "problems:\n" << p;
  }
  EXPECT_EQ(problems(write_sweep(small_sweep(3))), "");
}

TEST_F(SweepTest, InvalidSweepExitsTwoAndRunsNothing) {
  const fs::path f = write_sweep("base: " + kGainA + "\ngrid:\n  controller.K_p: [[5, 2.5], [-1, 1]]\n");
  EXPECT_EQ(run({"sweep", f.string(), "--out", (root() / "out").string()}), 2);
  EXPECT_NE(err_.find("controller.K_p"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(root() / "out"));
  EXPECT_EQ(run({"sweep", write_sweep(small_sweep(2)).string(), "--shard", "4/3"}), 2);
  EXPECT_NE(err_.find("--shard"), std::string::npos) << err_;
}

// --- running ---------------------------------------------------------------------------------

TEST_F(SweepTest, RowsInRunOrderAndIdenticalWhateverTheThreadCount) {
  const fs::path f = write_sweep(small_sweep(6));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "one", "--threads", "1"}), 0) << err_;
  // The run count comes first.
  EXPECT_EQ(out_.rfind("12 runs", 0), 0u) << out_;
  ASSERT_EQ(run({"sweep", f.string(), "--out", "two", "--threads", "2"}), 0) << err_;
  ASSERT_EQ(run({"sweep", f.string(), "--out", "three", "--threads", "3"}), 0) << err_;
  const std::string one = read_text(root() / "one/sweep.csv");
  EXPECT_EQ(one, read_text(root() / "two/sweep.csv"));
  EXPECT_EQ(one, read_text(root() / "three/sweep.csv"));
  const auto rows = lines(one);
  ASSERT_EQ(rows.size(), 13u);
  EXPECT_EQ(rows[0].rfind("index,simulation.duration,controller.K_p,camera.depth,arm.masses[0],controller.K_Fc[1],status,", 0),
            0u)
      << rows[0];
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].rfind(std::to_string(i - 1) + ",0.3,\"[", 0), 0u) << rows[i];
    EXPECT_NE(rows[i].find(",ok,"), std::string::npos) << rows[i];
  }
  // The same row as the library computes for that run.
  const SweepSpec spec = load_sweep_file(f.string());
  EXPECT_EQ(rows[5] + "\n", sweep_row(spec, 4));
}

TEST_F(SweepTest, FailedRunsKeepTheirRows) {
  // A mass drawn around 0.05 kg with sd 0.1 is often negative: those runs are invalid, but keep
  // their rows, with the rule broken in the message.
  const fs::path f = write_sweep("base: " + kGainA +
                                 "\nseed: 3\ngrid:\n  simulation.duration: [0.1]\nrandom:\n"
                                 "  arm.masses[0]: {normal: [0.05, 0.1]}\nruns: 20\n");
  ASSERT_EQ(run({"sweep", f.string(), "--out", "o", "--threads", "2"}), 0) << err_;
  const auto rows = lines(read_text(root() / "o/sweep.csv"));
  ASSERT_EQ(rows.size(), 21u);
  int invalid = 0, fine = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].find(",invalid,") != std::string::npos) {
      ++invalid;
      EXPECT_NE(rows[i].find("arm.masses[0]"), std::string::npos) << rows[i];
    } else if (rows[i].find(",ok,") != std::string::npos || rows[i].find(",assumption_violated,") != std::string::npos) {
      ++fine;
    }
  }
  EXPECT_GT(invalid, 0);
  EXPECT_GT(fine, 0);
  EXPECT_EQ(invalid + fine, 20);
}

TEST_F(SweepTest, CertifyAddsTheCertificatesScalars) {
  const fs::path f = write_sweep(small_sweep(1, "certify: true\n"));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "c"}), 0) << err_;
  const auto rows = lines(read_text(root() / "c/sweep.csv"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_NE(rows[0].find(",certificate.known.region_gamma_min,"), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find(",certificate.unknown.run_status,"), std::string::npos) << rows[0];
  // Every row has as many fields as the header (no value here holds a quoted comma after the
  // varied keys, and the grid's K_p is the only quoted field).
  auto fields = [](const std::string& row) {
    std::size_t n = 1;
    bool quoted = false;
    for (char c : row) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) ++n;
    }
    return n;
  };
  EXPECT_EQ(fields(rows[1]), fields(rows[0]));
  EXPECT_EQ(fields(rows[2]), fields(rows[0]));
}

TEST_F(SweepTest, KilledAndRestartedSweepEqualsAnUninterruptedOne) {
  const fs::path f = write_sweep(small_sweep(150));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "whole", "--threads", "2"}), 0) << err_;
  const std::string whole = read_text(root() / "whole/sweep.csv");
  ASSERT_EQ(lines(whole).size(), 301u);

  const fs::path out = root() / "killed";
  const fs::path journal = out / "sweep.journal";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = (root() / "killed.log").string();
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(kCli.c_str(), kCli.c_str(), "sweep", f.c_str(), "--out", out.c_str(), "--threads", "1",
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Kill it once a few rows are in the journal (polling; the sweep takes far longer than that).
  std::size_t seen = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < give_up) {
    seen = fs::exists(journal) ? lines(read_text(journal)).size() : 0;
    if (seen >= 6) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep finished before it could be killed";
  const std::size_t journal_rows = lines(read_text(journal)).size() - 1;
  EXPECT_GE(journal_rows, 5u);
  EXPECT_LT(journal_rows, 300u);
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));

  ASSERT_EQ(run({"sweep", f.string(), "--out", out.string(), "--threads", "2"}), 0) << err_;
  EXPECT_NE(out_.find("resumed"), std::string::npos) << out_;
  EXPECT_EQ(read_text(out / "sweep.csv"), whole);
  // Started again once more, it runs nothing and writes the same.
  ASSERT_EQ(run({"sweep", f.string(), "--out", out.string()}), 0) << err_;
  EXPECT_NE(out_.find("300 resumed"), std::string::npos) << out_;
  EXPECT_EQ(read_text(out / "sweep.csv"), whole);
}

TEST_F(SweepTest, AnotherSweepsJournalIsRefused) {
  ASSERT_EQ(run({"sweep", write_sweep(small_sweep(2)).string(), "--out", "o"}), 0) << err_;
  EXPECT_EQ(run({"sweep", write_sweep(small_sweep(3), "other.yaml").string(), "--out", "o"}), 2);
  EXPECT_NE(err_.find("another sweep"), std::string::npos) << err_;
}

TEST_F(SweepTest, ThreeShardsMergeIntoTheUnshardedSweep) {
  const fs::path f = write_sweep(small_sweep(7));
  ASSERT_EQ(run({"sweep", f.string(), "--out", "whole"}), 0) << err_;
  std::size_t rows = 0;
  for (int i = 1; i <= 3; ++i) {
    ASSERT_EQ(run({"sweep", f.string(), "--out", "part" + std::to_string(i), "--shard", std::to_string(i) + "/3"}), 0)
        << err_;
    rows += lines(read_text(root() / ("part" + std::to_string(i)) / "sweep.csv")).size() - 1;
  }
  EXPECT_EQ(rows, 14u);  // disjoint and complete
  ASSERT_EQ(run({"sweep-merge", "part3", "part1", "part2", "--out", "merged"}), 0) << err_;
  EXPECT_EQ(read_text(root() / "merged/sweep.csv"), read_text(root() / "whole/sweep.csv"));
  // A missing shard, or one given twice, is bad input.
  EXPECT_EQ(run({"sweep-merge", "part1", "part2", "--out", "bad"}), 2);
  EXPECT_NE(err_.find("shard 3/3 is missing"), std::string::npos) << err_;
  EXPECT_EQ(run({"sweep-merge", "part1", "part1", "part2", "part3", "--out", "bad"}), 2);
}

}  // namespace
