#pragma once
// sweep.journal, private to the sweep layer: every finished row appended at once, so that a sweep
// killed at any moment and started again runs only what is missing.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "sweep/unique_fd.hpp"
#include "visforce/sweep/sweep_run.hpp"

namespace visforce::sweep_detail {

class Journal {
 public:
  /// Opens (creating or checking) the journal at `path`, puts the finished rows of this shard read
  /// back from it into `done` (by run index) and drops a partly written last line, which is run
  /// again. Throws std::invalid_argument, naming the file and the line, when it belongs to another
  /// sweep or shard, or when a complete line is not a row of this shard (not a row, a run outside
  /// the sweep or the shard, the wrong number of fields, a run twice): such a journal was changed by
  /// something else, and its rows are not merged. FileError when it cannot be opened, read,
  /// written or truncated.
  static Journal open(const std::filesystem::path& path, const SweepSpec& spec, const SweepShard& shard,
                      std::map<std::size_t, std::string>& done);

  /// Appends one row in one write: a kill leaves at most the last row cut short, which the next
  /// start drops and runs again; a failed write (a full disk) takes the part written back off and
  /// throws FileError naming the journal. Flushed to the disk every few seconds.
  void append(std::string_view row);
  /// Flushes what was appended to the disk.
  void sync();

 private:
  Journal(std::filesystem::path path, UniqueFd fd);

  std::filesystem::path path_;
  UniqueFd fd_;
  std::size_t size_ = 0;  // the bytes of whole lines in the file
  std::chrono::steady_clock::time_point last_sync_;
};

}  // namespace visforce::sweep_detail
