// The sweep journal and the descriptor it holds: rows read back on resume, a row cut short by a
// kill dropped, another sweep's journal and any line that is not a row of this shard refused, and
// no descriptor left open on any way out; the folder's lock.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

#include "sweep/journal.hpp"
#include "sweep/lock.hpp"
#include "sweep/unique_fd.hpp"
#include "text_files.hpp"

namespace {

namespace fs = std::filesystem;
using visforce::SweepShard;
using visforce::SweepSpec;
using visforce::sweep_detail::FolderLock;
using visforce::sweep_detail::Journal;
using visforce::sweep_detail::UniqueFd;
using visforce::test::read_text;
using visforce::test::write_text;

bool is_open(int fd) { return ::fcntl(fd, F_GETFD) != -1 || errno != EBADF; }

// The descriptors this process holds.
std::size_t open_descriptors() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("visforce_journal_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

SweepSpec spec_of(const std::string& identity, std::size_t runs) {
  SweepSpec s;
  s.identity = identity;
  s.runs_per_point = runs;  // no grid: run_count() = runs
  return s;
}

// A row of `spec` for run `index`: its index, empty fields, and `tag` as the message.
std::string row(const SweepSpec& spec, std::size_t index, const std::string& tag) {
  return std::to_string(index) + std::string(visforce::sweep_columns(spec).size() - 1, ',') + tag + "\n";
}

TEST(UniqueFd, ClosesOnDestructionAndOnReassignmentMovesLeaveNothingBehind) {
  int raw = -1;
  {
    UniqueFd a(::open("/dev/null", O_RDONLY | O_CLOEXEC));
    raw = a.get();
    ASSERT_TRUE(a);
    UniqueFd b(std::move(a));
    EXPECT_FALSE(a);  // NOLINT(bugprone-use-after-move): the moved-from state is the point
    EXPECT_EQ(b.get(), raw);
    EXPECT_TRUE(is_open(raw));
  }
  EXPECT_FALSE(is_open(raw));

  UniqueFd c(::open("/dev/null", O_RDONLY | O_CLOEXEC)), d(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  const int first = c.get(), second = d.get();
  c = std::move(d);
  EXPECT_FALSE(is_open(first));
  EXPECT_EQ(c.get(), second);
  EXPECT_TRUE(is_open(second));
  c.reset();
  EXPECT_FALSE(c);
  EXPECT_FALSE(is_open(second));
}

TEST(Journal, ReadsBackTheShardsRowsAndDropsARowCutShort) {
  const fs::path dir = scratch("resume");
  fs::create_directories(dir);
  const fs::path path = dir / "sweep.journal";
  const SweepSpec spec = spec_of("0123456789abcdef", 6);
  const SweepShard shard{2, 2};  // runs 1, 3, 5
  const std::string r1 = row(spec, 1, "a"), r3 = row(spec, 3, "\"b, with a comma\""), r5 = row(spec, 5, "c");
  std::map<std::size_t, std::string> done;
  {
    Journal j = Journal::open(path, spec, shard, done);
    EXPECT_TRUE(done.empty());
    j.append(r3);
    j.append(r1);
    j.sync();
  }
  const std::string header = "# visforce sweep journal 0123456789abcdef shard 2/2 runs 6\n";
  ASSERT_EQ(read_text(path), header + r3 + r1);
  // A kill in the middle of a write: the last row is cut short, and is dropped to be run again.
  write_text(path, header + r3 + r1 + r5.substr(0, 7));
  {
    Journal j = Journal::open(path, spec, shard, done);
    const std::map<std::size_t, std::string> expect = {{1, r1}, {3, r3}};
    EXPECT_EQ(done, expect);
    j.append(r5);
  }
  EXPECT_EQ(read_text(path), header + r3 + r1 + r5);
  fs::remove_all(dir);
}

// Each line that is not a row of this shard stops the start with the file, its line and the reason,
// and nothing of the journal is taken (nor changed: a refused journal is left as it was).
TEST(Journal, ALineThatIsNotARowOfThisShardIsRefusedNamingItsLine) {
  const fs::path dir = scratch("refused");
  fs::create_directories(dir);
  const fs::path path = dir / "sweep.journal";
  const SweepSpec spec = spec_of("0123456789abcdef", 6);
  const SweepShard shard{2, 2};  // runs 1, 3, 5
  const std::string header = "# visforce sweep journal 0123456789abcdef shard 2/2 runs 6\n";
  const std::string good = row(spec, 1, "a");
  struct Case {
    std::string line, words;
  };
  const std::vector<Case> cases = {
      {"garbage here\n", "not a row"},
      {"\n", "not a row"},
      {row(spec, 4, "x"), "not in shard 2/2"},
      {row(spec, 7, "x"), "outside the sweep's 6 runs"},
      {"3,too,few\n", "3 fields, where this sweep's rows have"},
      {row(spec, 3, "x").insert(2, ","), "fields, where this sweep's rows have"},
      {row(spec, 3, "\"never closed"), "a quote is not closed"},
      {good, "run 1 again (first on line 2)"},
  };
  for (const Case& c : cases) {
    const std::string text = header + good + c.line + row(spec, 5, "after");
    write_text(path, text);
    std::map<std::size_t, std::string> done;
    try {
      (void)Journal::open(path, spec, shard, done);
      ADD_FAILURE() << "accepted: " << c.line;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.string() + ":3: "), std::string::npos) << what;
      EXPECT_NE(what.find(c.words), std::string::npos) << what;
    }
    EXPECT_TRUE(done.empty() || done.size() == 1u);  // at most the good line before it, never merged
    EXPECT_EQ(read_text(path), text);
  }
  fs::remove_all(dir);
}

TEST(FolderLock, ASecondLockOnTheFolderIsRefusedNamingTheHoldersProcess) {
  const fs::path dir = scratch("lock");
  fs::create_directories(dir);
  {
    const FolderLock first(dir);
    EXPECT_EQ(read_text(dir / "sweep.lock"), std::to_string(::getpid()) + "\n");
    // flock belongs to the open file: a second open, even in this process, is refused at once.
    try {
      const FolderLock second(dir);
      ADD_FAILURE() << "a second lock was taken";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("in use by another visforce sweep (process " + std::to_string(::getpid())), std::string::npos)
          << what;
    }
  }
  // Released with its holder: the folder can be locked again.
  EXPECT_NO_THROW(FolderLock again(dir));
  fs::remove_all(dir);
}

TEST(Journal, AnotherSweepsJournalIsRefusedAndNothingStaysOpen) {
  const fs::path dir = scratch("other");
  fs::create_directories(dir);
  const fs::path path = dir / "sweep.journal";
  write_text(path, "# visforce sweep journal ffffffffffffffff shard 1/1 runs 6\n0,x\n");
  std::map<std::size_t, std::string> done;
  const std::size_t before = open_descriptors();
  EXPECT_THROW((void)Journal::open(path, spec_of("0123456789abcdef", 6), SweepShard{}, done), std::invalid_argument);
  EXPECT_EQ(open_descriptors(), before);
  // A journal that cannot be opened (its path is a folder) is an error, and nothing stays open.
  EXPECT_THROW((void)Journal::open(dir, spec_of("0123456789abcdef", 6), SweepShard{}, done), std::runtime_error);
  EXPECT_EQ(open_descriptors(), before);
  EXPECT_TRUE(done.empty());
  fs::remove_all(dir);
}

}  // namespace
