#pragma once
// A failure of the machine to read or write a file (a full disk, a file-size limit, a missing
// permission): the command line reports it as "error: cannot write PATH: reason" with exit 1.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace visforce {

class FileError : public std::runtime_error {
 public:
  /// "cannot `action` `path`: strerror(`error`)"; `path` is the file meant, never a temporary name.
  FileError(const std::string& action, const std::filesystem::path& path, int error);
  /// "cannot `action` `path`: `reason`".
  FileError(const std::string& action, const std::filesystem::path& path, const std::string& reason);

  const std::filesystem::path& path() const noexcept { return path_; }
  /// The errno of the failure; 0 when it was given as a reason (a child's message).
  int error() const noexcept { return error_; }

 private:
  std::filesystem::path path_;
  int error_ = 0;
};

}  // namespace visforce
