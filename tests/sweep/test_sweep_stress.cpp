// A 2,000-run sweep on 2 threads killed with SIGKILL at 20 random moments and resumed each time:
// the journal never holds a run twice nor a row other than the uninterrupted sweep's, and the
// resumed sweep ends with the uninterrupted sweep.csv, byte for byte.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "sweep_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using visforce::test::lines;
using visforce::test::read_text;
using visforce::test::start_sweep;
using visforce::test::SweepTest;

const fs::path kStressSweep = fs::path(VISFORCE_SOURCE_DIR) / "tests/sweep/data/stress.yaml";
constexpr std::size_t kRuns = 2000;
constexpr int kKills = 20;
constexpr int kThreads = 2;

// sweep.csv's rows by run index.
std::map<std::size_t, std::string> rows_by_index(const std::string& csv) {
  std::map<std::size_t, std::string> rows;
  const std::vector<std::string> all = lines(csv);
  for (std::size_t i = 1; i < all.size(); ++i) rows.emplace(std::stoul(all[i]), all[i]);
  return rows;
}

struct JournalCheck {
  std::size_t rows = 0;    // complete rows
  bool truncated = false;  // a last line without its newline: a row cut short by the kill
};

// Reads the journal as a resume would: the header, then one complete line per run. Every complete
// line must be the uninterrupted sweep's row of its index, and no index may come twice.
JournalCheck check_journal(const fs::path& path, const std::map<std::size_t, std::string>& reference,
                           const std::string& when) {
  JournalCheck c;
  if (!fs::exists(path)) return c;  // killed before it opened the journal
  const std::string text = read_text(path);
  std::set<std::size_t> seen;
  std::size_t pos = 0, line_number = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      c.truncated = true;
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_number;
    if (line_number == 1) {
      EXPECT_EQ(line.rfind("# visforce sweep journal ", 0), 0u) << when << ": " << line;
      continue;
    }
    const std::size_t comma = line.find(',');
    std::size_t index = 0;
    try {
      index = std::stoul(line.substr(0, comma));
    } catch (const std::exception&) {
      ADD_FAILURE() << when << ": line " << line_number << " has no run index: " << line;
      continue;
    }
    EXPECT_TRUE(seen.insert(index).second) << when << ": run " << index << " twice (line " << line_number << ")";
    const auto it = reference.find(index);
    if (it == reference.end()) {
      ADD_FAILURE() << when << ": line " << line_number << ": run " << index << " is not in the sweep";
    } else {
      EXPECT_EQ(line, it->second) << when << ": line " << line_number;
    }
    ++c.rows;
  }
  return c;
}

// Waits until the sweep started as `pid` holds the folder (sweep.lock names it): from then on it
// reads the journal, runs and writes. False when the process ended first.
bool wait_until_it_holds(const fs::path& out, pid_t pid) {
  const std::string holder = std::to_string(pid) + "\n";
  while (!(fs::exists(out / "sweep.lock") && read_text(out / "sweep.lock") == holder)) {
    siginfo_t info{};  // left unreaped (WNOWAIT): the caller waits for it
    if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0 || info.si_pid != 0) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

TEST_F(SweepTest, TwentyKillsAndResumesEndWithTheUninterruptedSweep) {
  const auto wall_start = std::chrono::steady_clock::now();
  // The uninterrupted sweep: the expected sweep.csv, and how long a sweep takes on this machine
  // once it holds its folder (the process's start-up, loading its libraries and checking the sweep
  // file, is not counted: twenty of them would take as long as the runs).
  const pid_t whole_pid = start_sweep(kStressSweep, root() / "whole", root() / "whole.log", kThreads);
  ASSERT_GT(whole_pid, 0);
  ASSERT_TRUE(wait_until_it_holds(root() / "whole", whole_pid)) << read_text(root() / "whole.log");
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  ASSERT_EQ(::waitpid(whole_pid, &status, 0), whole_pid);
  const double expected = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(root() / "whole.log");
  const std::string whole = read_text(root() / "whole/sweep.csv");
  const std::map<std::size_t, std::string> reference = rows_by_index(whole);
  ASSERT_EQ(reference.size(), kRuns);
  ASSERT_EQ(reference.rbegin()->first, kRuns - 1);

  // Twenty moments within the sweep's duration, as times of holding the folder summed over the
  // processes: process k is killed the k-th moment minus the one before after it holds the folder.
  // Each restart reads the journal again and loses the runs in flight, so the sweep is still
  // unfinished at the last kill, usually.
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> moment(0.0, expected);
  std::vector<double> moments(kKills);
  for (double& m : moments) m = moment(rng);
  std::sort(moments.begin(), moments.end());

  const fs::path out = root() / "killed";
  const fs::path journal = out / "sweep.journal";
  int at_start_up = 0, mid_sweep = 0, after_the_end = 0, truncated = 0;
  std::size_t rows_before = 0;
  std::uintmax_t journal_size = 0;
  double previous = 0;
  for (int k = 0; k < kKills; ++k) {
    const std::string when = "kill " + std::to_string(k + 1) + " at " + std::to_string(moments[k]) + " s";
    const fs::path log = root() / ("killed_" + std::to_string(k + 1) + ".log");
    const pid_t pid = start_sweep(kStressSweep, out, log, kThreads);
    ASSERT_GT(pid, 0);
    if (wait_until_it_holds(out, pid)) {
      std::this_thread::sleep_for(std::chrono::duration<double>(moments[k] - previous));
    }
    previous = moments[k];
    ::kill(pid, SIGKILL);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    if (WIFEXITED(status)) {
      // Finished before its moment came: it must have finished well.
      ASSERT_EQ(WEXITSTATUS(status), 0) << when << ": " << read_text(log);
    } else {
      ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << when << ": " << read_text(log);
    }
    const JournalCheck c = check_journal(journal, reference, when);
    ASSERT_FALSE(HasFailure()) << when;
    if (WIFEXITED(status) || rows_before == kRuns) {
      ++after_the_end;  // exited before its moment came, or had nothing left to run
    } else if (c.rows == rows_before) {
      ++at_start_up;  // before its first row reached the journal (reading it, or the runs in flight)
    } else {
      ++mid_sweep;
    }
    // A row cut short by this kill (not one left by an earlier kill that this start never reached).
    const std::uintmax_t size = fs::exists(journal) ? fs::file_size(journal) : 0;
    if (c.truncated && size != journal_size) ++truncated;
    journal_size = size;
    // A resume drops a row cut short and runs it again, so the complete rows never go back.
    EXPECT_GE(c.rows, rows_before) << when;
    rows_before = c.rows;
  }

  // The last start runs what is left, and writes the uninterrupted sweep.csv.
  const fs::path log = root() / "resumed.log";
  const pid_t pid = start_sweep(kStressSweep, out, log, kThreads);
  ASSERT_GT(pid, 0);
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(log);
  EXPECT_EQ(read_text(out / "sweep.csv"), whole);
  EXPECT_EQ(check_journal(journal, reference, "at the end").rows, kRuns);
  // At least one kill fell among the runs, or the test tested nothing.
  EXPECT_GT(mid_sweep, 0);

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::cout << "stress: uninterrupted sweep " << expected << " s; " << kKills << " kills: " << mid_sweep
            << " among the runs, " << at_start_up << " before a process's first row, " << after_the_end
            << " after the sweep had ended; " << truncated << " truncated rows run again; " << rows_before
            << " of " << kRuns << " rows in the journal at the last kill; " << wall << " s in all\n";
  RecordProperty("uninterrupted_seconds", std::to_string(expected));
  RecordProperty("kills_mid_sweep", mid_sweep);
  RecordProperty("kills_at_start_up", at_start_up);
  RecordProperty("kills_after_the_end", after_the_end);
  RecordProperty("truncated_rows_run_again", truncated);
}

}  // namespace
