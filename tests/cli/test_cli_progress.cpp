// The progress line of long work: drawn on stderr ("\r"-rewritten, ended by a newline) when it is a
// terminal, absent when it is a file, absent with --quiet; the results the same either way.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"
#include "cli_pty.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;

const std::vector<std::string> kProgressMap{"--set", "analysis.margins.n_rates=3", "--set", "analysis.margins.n_latencies=4"};

std::vector<std::string> progress_margins_args(const std::string& out, bool quiet = false) {
  std::vector<std::string> a{"margins", scenario_path("camera_30hz"), "--out", out};
  a.insert(a.end(), kProgressMap.begin(), kProgressMap.end());
  if (quiet) a.push_back("--quiet");
  return a;
}

TEST_F(CliTest, ProgressLineOnATerminal) {
  const TerminalResult t = run_on_terminal(kCli, work(), progress_margins_args("tty"));
  ASSERT_EQ(t.status, 0) << t.text;
  // 3 x 4 = 12 cells: the last line drawn is the full count, then the newline ("\r\n" on a terminal).
  EXPECT_NE(t.text.find("\rmargins: map: 12/12 cells"), std::string::npos) << t.text;
  EXPECT_NE(t.text.find("12/12 cells\r\n"), std::string::npos) << t.text;
  // The same files as without a terminal: the line is the terminal's only.
  ASSERT_EQ(run(progress_margins_args("file")).status, 0);
  for (const char* f : {"margins.json", "margins_map.csv"}) {
    EXPECT_EQ(read_text(work() / "tty" / f), read_text(work() / "file" / f)) << f;
  }
}

TEST_F(CliTest, NoProgressLineWithQuietOnATerminal) {
  const TerminalResult t = run_on_terminal(kCli, work(), progress_margins_args("tty", true));
  ASSERT_EQ(t.status, 0) << t.text;
  EXPECT_EQ(t.text.find("cells"), std::string::npos) << t.text;
  EXPECT_EQ(t.text.find('\r' + std::string("m")), std::string::npos) << t.text;
  // Before the command too.
  std::vector<std::string> before = progress_margins_args("tty2");
  before.insert(before.begin(), "--quiet");
  const TerminalResult b = run_on_terminal(kCli, work(), before);
  ASSERT_EQ(b.status, 0) << b.text;
  EXPECT_EQ(b.text.find("cells"), std::string::npos) << b.text;
}

// stderr to a file: no progress line, byte for byte what --quiet writes, for each command that has one.
TEST_F(CliTest, NoProgressLineWhenStderrIsAFile) {
  const CliResult plain = run(progress_margins_args("a"));
  const CliResult quiet = run(progress_margins_args("b", true));
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.err, quiet.err);
  EXPECT_EQ(plain.err.find('\r'), std::string::npos);

  write_text(work() / "s.yaml", "base: " + scenario_path("paper_l2_gain_a") + "\ngrid:\n  simulation.duration: [0.1, 0.2]\n");
  const CliResult sweep = run({"sweep", "s.yaml", "--out", "sw", "--threads", "2"});
  ASSERT_EQ(sweep.status, 0) << sweep.err;
  EXPECT_EQ(sweep.err, "") << "no progress on a file, not even every few seconds";

  // 2 frequencies x 3 channels = 12 probes of 2 s each (the default family's 0.01 Hz probes last 300 s).
  const std::vector<std::string> certify{
      "certify", scenario_path("paper_l2_gain_a"), "--out", "c", "--set", "simulation.duration=1", "--set",
      "analysis.region.n=[5,5]", "--set", "analysis.worst_case={frequency_range: [1, 10], frequencies: 2, cycles: 1}"};
  const CliResult c = run(certify);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(c.err, "");
  const TerminalResult t = run_on_terminal(kCli, work(), certify);
  EXPECT_NE(t.text.find("certify: worst-case search: 12/12 probes\r\n"), std::string::npos) << t.text;
}

// tune counts its evaluations; the last line is the count tune.json reports, of itself.
TEST_F(CliTest, TuneProgressEndsAtItsEvaluations) {
  const std::vector<std::string> args{"tune", scenario_path("paper_l2_gain_a"), "--out", "t", "--set", "analysis.region.n=[5,5]"};
  const TerminalResult t = run_on_terminal(kCli, work(), args);
  ASSERT_EQ(t.status, 0) << t.text;
  const auto j = nlohmann::json::parse(read_text(work() / "t" / "tune.json"));
  const std::string n = std::to_string(j.at("evaluations").get<long long>());
  EXPECT_NE(t.text.find("\rtune: " + n + "/" + n + " evaluations"), std::string::npos) << t.text;
  const CliResult file = run(args);
  ASSERT_EQ(file.status, 0) << file.err;
  EXPECT_EQ(file.err.find("evaluations"), std::string::npos) << file.err;
}

}  // namespace
