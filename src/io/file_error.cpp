#include "visforce/io/file_error.hpp"

#include <cstring>

namespace visforce {

FileError::FileError(const std::string& action, const std::filesystem::path& path, int error)
    : FileError(action, path, std::string(std::strerror(error))) {
  error_ = error;
}

FileError::FileError(const std::string& action, const std::filesystem::path& path, const std::string& reason)
    : std::runtime_error("cannot " + action + " " + path.string() + ": " + reason), path_(path) {}

}  // namespace visforce
