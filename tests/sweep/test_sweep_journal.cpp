// The sweep journal and the descriptor it holds: rows read back on resume, a row cut short by a
// kill dropped, another sweep's journal refused, and no descriptor left open on any way out.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>

#include "sweep/journal.hpp"
#include "sweep/unique_fd.hpp"
#include "text_files.hpp"

namespace {

namespace fs = std::filesystem;
using visforce::SweepShard;
using visforce::SweepSpec;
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
  std::map<std::size_t, std::string> done;
  {
    Journal j = Journal::open(path, spec, shard, done);
    EXPECT_TRUE(done.empty());
    j.append("3,b\n");
    j.append("1,a\n");
    j.sync();
  }
  const std::string header = "# visforce sweep journal 0123456789abcdef shard 2/2 runs 6\n";
  ASSERT_EQ(read_text(path), header + "3,b\n1,a\n");
  // A kill in the middle of a write: the last row is cut short.
  write_text(path, header + "3,b\n1,a\n4,not this shard\n5,cut sho");
  {
    Journal j = Journal::open(path, spec, shard, done);
    const std::map<std::size_t, std::string> expect = {{1, "1,a\n"}, {3, "3,b\n"}};
    EXPECT_EQ(done, expect);
    j.append("5,c\n");
  }
  EXPECT_EQ(read_text(path), header + "3,b\n1,a\n4,not this shard\n5,c\n");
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
