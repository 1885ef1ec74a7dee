// Output paths: a scenario `name` is a plain name (it names out/<name>), `--out` is used as given,
// and every command writes only the fixed names inside the folder it was given: a symlink planted
// at a temporary name is not followed, and one at a final name is replaced, not written through.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"
#include "cli_process.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;

std::vector<std::string> short_run(const std::string& out) {
  return {"run", scenario_path("paper_l2_gain_a"), "--out", out, "--set", "simulation.duration=0.2"};
}

// A name that could climb out of out/ or hide is refused (exit 2) naming the key, the value and the
// rule, before anything is written; given in the file or by --set alike.
TEST_F(CliTest, AScenarioNameIsAPlainName) {
  const std::string text = read_text(scenario_path("paper_l2_gain_a"));
  const std::string line = "\nname: paper_l2_gain_a\n";
  ASSERT_NE(text.find(line), std::string::npos);
  for (const std::string name : {"..", ".", "../escape", "a/b", "/tmp/abs", ".hidden", "-dash", "with space", ""}) {
    SCOPED_TRACE("name = \"" + name + "\"");
    std::string changed = text;
    changed.replace(changed.find(line), line.size(), "\nname: \"" + name + "\"\n");
    write_text(root() / "named.yaml", changed);
    const CliResult r = run({"run", (root() / "named.yaml").string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("name"), std::string::npos) << r.err;
    if (!name.empty()) {
      EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    }
    EXPECT_NE(r.err.find("must be letters, digits, '_', '.' or '-'"), std::string::npos) << r.err;
    EXPECT_TRUE(listing().empty());
  }
  const CliResult r = run({"run", scenario_path("paper_l2_gain_a"), "--set", "name=../escape"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("../escape"), std::string::npos) << r.err;
  EXPECT_TRUE(listing().empty());
  EXPECT_FALSE(fs::exists(root() / "escape"));
}

// A plain name names the folder out/<name> under the current folder, and only the fixed files are
// written in it.
TEST_F(CliTest, APlainNameNamesTheFolderUnderOut) {
  const CliResult r =
      run({"run", scenario_path("paper_l2_gain_a"), "--set", "name=Gain_A-2.v1", "--set", "simulation.duration=0.2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(listing(), (std::set<std::string>{"out", "out/Gain_A-2.v1", "out/Gain_A-2.v1/summary.json",
                                              "out/Gain_A-2.v1/trajectory.csv"}));
}

// --out is the user's explicit choice, used as given: outside the working folder through "..", or
// through a symlink to a folder elsewhere; the files written there are the fixed ones.
TEST_F(CliTest, OutIsUsedAsGiven) {
  ASSERT_EQ(run(short_run("../elsewhere")).status, 0);
  EXPECT_TRUE(listing().empty());
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(root() / "elsewhere")) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"summary.json", "trajectory.csv"}));

  fs::create_directories(root() / "target");
  fs::create_directory_symlink(root() / "target", work() / "link");
  ASSERT_EQ(run(short_run("link")).status, 0);
  EXPECT_TRUE(fs::is_regular_file(root() / "target/trajectory.csv"));
  EXPECT_TRUE(fs::is_symlink(work() / "link"));
}

// A symlink at a final name is replaced by the file (the rename), its target left alone.
TEST_F(CliTest, ASymlinkAtAFinalNameIsReplacedNotFollowed) {
  write_text(root() / "victim", "keep");
  fs::create_directories(work() / "r");
  fs::create_symlink(root() / "victim", work() / "r/summary.json");
  fs::create_symlink(root() / "absent", work() / "r/trajectory.csv");
  ASSERT_EQ(run(short_run("r")).status, 0);
  EXPECT_EQ(read_text(root() / "victim"), "keep");
  EXPECT_FALSE(fs::exists(root() / "absent"));
  EXPECT_FALSE(fs::is_symlink(work() / "r/summary.json"));
  EXPECT_FALSE(fs::is_symlink(work() / "r/trajectory.csv"));
  EXPECT_EQ(read_summary(work() / "r/summary.json").value("scenario", ""), "paper_l2_gain_a");
}

// A symlink planted at the very temporary name the command will use (its process id known just
// before it starts) is not followed: the temporary file is created anew (O_EXCL | O_NOFOLLOW).
TEST_F(CliTest, ASymlinkAtATemporaryNameIsNotFollowed) {
  write_text(root() / "victim", "keep");
  fs::create_directories(work() / "r");
  ChildOptions o;
  const std::string dir = (work() / "r").string(), victim = (root() / "victim").string(),
                    absent = (root() / "absent").string();
  o.before_exec = [&] {
    const std::string pid = std::to_string(::getpid());
    if (::symlink(victim.c_str(), (dir + "/summary.json.tmp." + pid).c_str()) != 0 ||
        ::symlink(absent.c_str(), (dir + "/trajectory.csv.tmp." + pid).c_str()) != 0) {
      ::_exit(125);
    }
  };
  const Ended e = wait_for(start_cli(kCli, work(), root(), short_run("r"), o));
  ASSERT_EQ(e.exit_code, 0) << read_text(root() / "stderr.txt");
  EXPECT_EQ(read_text(root() / "victim"), "keep");
  EXPECT_FALSE(fs::exists(root() / "absent"));
  EXPECT_FALSE(fs::is_symlink(work() / "r/summary.json"));
  expect_valid_trajectory(read_text(work() / "r/trajectory.csv"), 201, 1000);
  expect_no_temporary_files(work());
}

// The same for a figure: gnuplot draws to a pipe, and the figure is written as every file is.
TEST_F(CliTest, ASymlinkAtAFigureTemporaryNameIsNotFollowed) {
  ASSERT_EQ(run(short_run("r")).status, 0);
  write_text(root() / "victim", "keep");
  fs::create_directories(work() / "f");
  ChildOptions o;
  const std::string dir = (work() / "f").string(), victim = (root() / "victim").string();
  o.before_exec = [&] {
    if (::symlink(victim.c_str(), (dir + "/fig4_xi.png.tmp." + std::to_string(::getpid())).c_str()) != 0) ::_exit(125);
  };
  const Ended e =
      wait_for(start_cli(kCli, work(), root(), {"plot", "r", "--out", "f", "--figures", "xi", "--format", "png"}, o));
  ASSERT_EQ(e.exit_code, 0) << read_text(root() / "stderr.txt");
  EXPECT_EQ(read_text(root() / "victim"), "keep");
  EXPECT_EQ(read_text(work() / "f/fig4_xi.png").substr(1, 3), "PNG");
  expect_no_temporary_files(work());
}

// A sweep's journal and lock are opened, not renamed into place: a symlink at either is refused
// (exit 1 naming it), never appended to.
TEST_F(CliTest, ASweepDoesNotFollowASymlinkAtItsJournalOrLock) {
  write_text(root() / "s.yaml", "base: " + scenario_path("paper_l2_gain_a") +
                                    "\ngrid:\n  simulation.duration: [0.1]\n  controller.K_p: [[80, 40]]\n");
  write_text(root() / "victim", "keep");
  for (const std::string name : {"sweep.journal", "sweep.lock"}) {
    SCOPED_TRACE(name);
    fs::remove_all(work() / "s");
    fs::create_directories(work() / "s");
    fs::create_symlink(root() / "victim", work() / "s" / name);
    const CliResult r = run({"sweep", (root() / "s.yaml").string(), "--out", "s"});
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("error: cannot open s/" + name + ": Too many levels of symbolic links"), std::string::npos)
        << r.err;
    EXPECT_EQ(read_text(root() / "victim"), "keep");
    EXPECT_FALSE(fs::exists(work() / "s/sweep.csv"));
  }
}

}  // namespace
