// A full disk, without privileges: the command line under a file-size limit (RLIMIT_FSIZE, SIGXFSZ
// ignored, so a write past it fails with EFBIG as one on a full disk fails with ENOSPC). Every writer
// must then fail with exit 1 and one message naming its file, and leave no file under its final name
// that differs from a complete one, and no temporary file.
#include <gtest/gtest.h>

#include <map>

#include "cli_fixture.hpp"
#include "cli_process.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;

// Every regular file under `dir` (relative path -> content), but sweep.lock, which holds a process id.
std::map<std::string, std::string> files_under(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename() == "sweep.lock") continue;
    files[fs::relative(e.path(), dir).string()] = read_text(e.path());
  }
  return files;
}

// The lines of `err` that begin with "error:" or "internal error:".
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> found;
  for (const std::string& line : split(err, '\n')) {
    if (line.rfind("error:", 0) == 0 || line.rfind("internal error:", 0) == 0) found.push_back(line);
  }
  return found;
}

class FullDiskTest : public CliTest {
 protected:
  // The reference: `args` run without a limit in root/ref (the same relative paths as in work/, so
  // that every file can be compared byte for byte).
  fs::path ref() const { return root() / "ref"; }

  void run_reference(const std::vector<std::string>& args) {
    fs::create_directories(ref());
    const Ended e = wait_for(start_cli(kCli, ref(), root(), args));
    ASSERT_EQ(e.exit_code, 0) << read_text(root() / "stderr.txt");
  }

  Ended run_limited(const std::vector<std::string>& args, rlim_t limit) {
    const Ended e = wait_for(start_cli(kCli, work(), root(), args, {limit, {}}));
    err_ = read_text(root() / "stderr.txt");
    return e;
  }

  // A limit that lets every file of the reference smaller than `target` through and cuts `target`
  // (at half its size when the others allow).
  rlim_t limit_cutting(const std::string& target) const {
    const auto files = files_under(ref());
    const auto it = files.find(target);
    EXPECT_NE(it, files.end()) << target << " is not in the reference";
    if (it == files.end()) return 0;
    std::size_t limit = it->second.size() / 2;
    for (const auto& [name, text] : files) {
      if (text.size() < it->second.size()) limit = std::max(limit, text.size());
    }
    return limit;
  }

  // `args`, run under the limit that cuts `target` (a path under work/ and ref/), fails with exit 1
  // and one message naming `target`; what is left under `dir` is the reference's, file for file, or
  // absent; `target` is absent, or as it was when `dir` held a complete copy before.
  void expect_cut(const std::vector<std::string>& args, const std::string& dir, const std::string& target,
                  bool target_was_complete = false) {
    const rlim_t limit = limit_cutting(target);
    const Ended e = run_limited(args, limit);
    EXPECT_EQ(e.exit_code, 1) << err_;
    const std::vector<std::string> errors = error_lines(err_);
    ASSERT_EQ(errors.size(), 1u) << err_;
    EXPECT_EQ(errors[0], "error: cannot write " + target + ": File too large") << "limit " << limit;
    const auto reference = files_under(ref() / dir);
    for (const auto& [name, text] : files_under(work() / dir)) {
      const auto it = reference.find(name);
      ASSERT_NE(it, reference.end()) << "not written by a complete run: " << name;
      EXPECT_TRUE(it->second == text) << name << " differs from the complete one (" << text.size() << " of "
                                      << it->second.size() << " bytes)";
    }
    EXPECT_EQ(fs::exists(work() / target), target_was_complete) << target;
    expect_no_temporary_files(work());
  }

  // `args` cuts `target` in a fresh `dir`, then in a `dir` holding the complete files, which stay.
  void expect_cut_fresh_and_complete(const std::vector<std::string>& args, const std::string& dir,
                                     const std::string& target) {
    {
      SCOPED_TRACE("a fresh folder");
      expect_cut(args, dir, target);
    }
    fs::remove_all(work() / dir);
    fs::copy(ref() / dir, work() / dir, fs::copy_options::recursive);
    {
      SCOPED_TRACE("a folder with the complete files");
      expect_cut(args, dir, target, true);
    }
  }

  std::string err_;
};

const std::vector<std::string> kShortRun{"run", scenario_path("paper_l2_gain_a"), "--out", "r", "--set",
                                         "simulation.duration=0.5"};

TEST_F(FullDiskTest, TrajectoryCsv) {
  run_reference(kShortRun);
  expect_cut_fresh_and_complete(kShortRun, "r", "r/trajectory.csv");
}

TEST_F(FullDiskTest, SummaryJson) {
  // Few samples: trajectory.csv, written first, is smaller than summary.json and gets through.
  const std::vector<std::string> args{"run", scenario_path("paper_l2_gain_a"), "--out", "r", "--set",
                                      "simulation.duration=0.02", "--set", "simulation.output_rate=100"};
  run_reference(args);
  ASSERT_LT(fs::file_size(ref() / "r/trajectory.csv"), fs::file_size(ref() / "r/summary.json"));
  expect_cut_fresh_and_complete(args, "r", "r/summary.json");
}

const std::vector<std::string> kCertify{"certify", scenario_path("paper_l2_gain_a"), "--out", "c", "--no-worst-case",
                                        "--set", "analysis.region.n=[11,11]"};

TEST_F(FullDiskTest, CertificateJson) {
  run_reference(kCertify);
  ASSERT_LT(fs::file_size(ref() / "c/certificate.json"), fs::file_size(ref() / "c/gamma_map_known.csv"));
  expect_cut_fresh_and_complete(kCertify, "c", "c/certificate.json");
}

TEST_F(FullDiskTest, GammaMap) {
  // A larger grid: the maps are larger than the certificate, which gets through.
  std::vector<std::string> args = kCertify;
  args.back() = "analysis.region.n=[61,131]";
  run_reference(args);
  ASSERT_GT(fs::file_size(ref() / "c/gamma_map_known.csv"), fs::file_size(ref() / "c/certificate.json"));
  expect_cut_fresh_and_complete(args, "c", "c/gamma_map_known.csv");
}

const std::vector<std::string> kMargins{"margins", scenario_path("camera_30hz"), "--out", "m", "--set",
                                        "analysis.margins.n_rates=3", "--set", "analysis.margins.n_latencies=4"};

TEST_F(FullDiskTest, MarginsFiles) {
  run_reference(kMargins);
  // Whichever of the two is the larger is cut; the smaller gets through or is not reached.
  const bool map_larger = fs::file_size(ref() / "m/margins_map.csv") > fs::file_size(ref() / "m/margins.json");
  expect_cut_fresh_and_complete(kMargins, "m", map_larger ? "m/margins_map.csv" : "m/margins.json");
}

// A sweep of 2 x `runs` short runs, its file in root/.
std::string write_small_sweep(const fs::path& root, int runs) {
  const fs::path file = root / "s.yaml";
  write_text(file, "base: " + scenario_path("paper_l2_gain_a") + "\nseed: 11\n" +
                       "grid:\n  simulation.duration: [0.1]\n  controller.K_p: [[80, 40], [5, 2.5]]\n"
                       "random:\n  camera.depth: {uniform: [0.4, 0.6]}\n"
                       "runs: " + std::to_string(runs) + "\n");
  return file.string();
}

std::vector<std::string> sweep_args(const std::string& file) { return {"sweep", file, "--out", "s", "--threads", "2"}; }

// Every line of `journal` whole (a failed append was taken back off) and a line of `reference`.
void expect_whole_lines_of(const std::string& journal, const std::string& reference) {
  ASSERT_FALSE(journal.empty());
  EXPECT_EQ(journal.back(), '\n') << "a line cut short";
  const auto lines = split(reference, '\n');
  const std::set<std::string> known(lines.begin(), lines.end());
  for (const std::string& line : split(journal.substr(0, journal.size() - 1), '\n')) {
    EXPECT_TRUE(known.count(line)) << "not a line of the complete journal: " << line;
  }
}

TEST_F(FullDiskTest, SweepJournal) {
  const std::string file = write_small_sweep(root(), 10);
  run_reference(sweep_args(file));
  const std::string journal = read_text(ref() / "s/sweep.journal");
  // A limit in the middle of the journal's rows: an append fails part-way through one.
  const rlim_t limit = journal.size() / 2;
  const Ended e = run_limited(sweep_args(file), limit);
  EXPECT_EQ(e.exit_code, 1) << err_;
  const std::vector<std::string> errors = error_lines(err_);
  ASSERT_EQ(errors.size(), 1u) << err_;
  EXPECT_EQ(errors[0], "error: cannot write s/sweep.journal: File too large");
  EXPECT_FALSE(fs::exists(work() / "s/sweep.csv"));
  EXPECT_FALSE(fs::exists(work() / "s/sweep.json"));
  expect_no_temporary_files(work());
  const std::string cut = read_text(work() / "s/sweep.journal");
  EXPECT_LE(cut.size(), limit);
  expect_whole_lines_of(cut, journal);
  // Started again with room, it resumes and writes the sweep.csv of the uninterrupted sweep.
  ASSERT_EQ(wait_for(start_cli(kCli, work(), root(), sweep_args(file))).exit_code, 0) << read_text(root() / "stderr.txt");
  EXPECT_EQ(read_text(work() / "s/sweep.csv"), read_text(ref() / "s/sweep.csv"));
}

TEST_F(FullDiskTest, SweepJournalHeader) {
  // Not even the header fits: the next start writes it afresh, not "another sweep's journal".
  const std::string file = write_small_sweep(root(), 1);
  run_reference(sweep_args(file));
  // One byte short of the header; the limit holds for stderr too, which the message must fit.
  const std::string journal = read_text(ref() / "s/sweep.journal");
  const std::size_t header = journal.find('\n') + 1;
  const std::string message = "error: cannot write s/sweep.journal: File too large";
  ASSERT_GT(header, message.size() + 1);
  const Ended e = run_limited(sweep_args(file), header - 1);
  EXPECT_EQ(e.exit_code, 1) << err_;
  EXPECT_NE(err_.find(message), std::string::npos) << err_;
  EXPECT_LT(read_text(work() / "s/sweep.journal").size(), header);
  ASSERT_EQ(wait_for(start_cli(kCli, work(), root(), sweep_args(file))).exit_code, 0) << read_text(root() / "stderr.txt");
  EXPECT_EQ(read_text(work() / "s/sweep.csv"), read_text(ref() / "s/sweep.csv"));
}

TEST_F(FullDiskTest, SweepCsv) {
  const std::string file = write_small_sweep(root(), 5);
  run_reference(sweep_args(file));
  // sweep.csv, its header longer than the journal's, is the largest file: the journal gets through.
  ASSERT_LT(fs::file_size(ref() / "s/sweep.journal"), fs::file_size(ref() / "s/sweep.csv"));
  // The journal's rows come in the order the runs end: its content is compared line by line.
  const rlim_t limit = limit_cutting("s/sweep.csv");
  const Ended e = run_limited(sweep_args(file), limit);
  EXPECT_EQ(e.exit_code, 1) << err_;
  const std::vector<std::string> errors = error_lines(err_);
  ASSERT_EQ(errors.size(), 1u) << err_;
  EXPECT_EQ(errors[0], "error: cannot write s/sweep.csv: File too large");
  EXPECT_FALSE(fs::exists(work() / "s/sweep.csv"));
  expect_no_temporary_files(work());
  expect_whole_lines_of(read_text(work() / "s/sweep.journal"), read_text(ref() / "s/sweep.journal"));
  ASSERT_EQ(wait_for(start_cli(kCli, work(), root(), sweep_args(file))).exit_code, 0) << read_text(root() / "stderr.txt");
  EXPECT_EQ(read_text(work() / "s/sweep.csv"), read_text(ref() / "s/sweep.csv"));
}

// The figures and the report read an existing run folder: made in both work/ and ref/ first.
class FiguresFullDiskTest : public FullDiskTest {
 protected:
  void SetUp() override {
    FullDiskTest::SetUp();
    run_reference(kShortRun);
    ASSERT_EQ(wait_for(start_cli(kCli, work(), root(), kShortRun)).exit_code, 0);
  }
};

TEST_F(FiguresFullDiskTest, Figure) {
  const std::vector<std::string> args{"plot", "r", "--out", "f", "--figures", "xi", "--format", "png"};
  run_reference(args);
  expect_cut_fresh_and_complete(args, "f", "f/fig4_xi.png");
}

TEST_F(FiguresFullDiskTest, Report) {
  // A folder with one run in it, in work/ and ref/ alike.
  for (const fs::path& base : {work(), ref()}) {
    fs::create_directories(base / "d");
    fs::copy(base / "r", base / "d/r", fs::copy_options::recursive);
  }
  const std::vector<std::string> args{"report", "d"};
  run_reference(args);
  const bool html_larger = fs::file_size(ref() / "d/report.html") > fs::file_size(ref() / "d/report.md");
  expect_cut_fresh_and_complete(args, "d", html_larger ? "d/report.html" : "d/report.md");
}

}  // namespace
