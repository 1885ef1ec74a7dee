#pragma once
// sweep.lock, private to the sweep layer: one sweep at a time in an output folder.
#include <filesystem>

#include "sweep/unique_fd.hpp"

namespace visforce::sweep_detail {

/// An advisory lock (flock) on `folder`/sweep.lock, held while the object lives, with the holder's
/// process id written in the file. The kernel drops it when the process ends however it ends, so a
/// killed sweep never leaves its folder locked; the file itself stays.
class FolderLock {
 public:
  /// Takes the lock at once or throws std::invalid_argument naming the folder and the process id of
  /// the sweep that holds it; std::runtime_error when the file cannot be opened or written.
  explicit FolderLock(const std::filesystem::path& folder);

 private:
  UniqueFd fd_;
};

}  // namespace visforce::sweep_detail
