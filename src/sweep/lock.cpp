#include "sweep/lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>

#include "visforce/io/file_error.hpp"

namespace visforce::sweep_detail {

FolderLock::FolderLock(const std::filesystem::path& folder) {
  const std::filesystem::path path = folder / "sweep.lock";
  fd_.reset(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644));
  if (!fd_) throw FileError("open", path, errno);
  int status;
  while ((status = ::flock(fd_.get(), LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
  }
  if (status != 0) {
    if (errno != EWOULDBLOCK) throw FileError("lock", path, errno);
    // The holder wrote its process id when it took the lock.
    char text[32] = {};
    const ssize_t n = ::pread(fd_.get(), text, sizeof text - 1, 0);
    std::string holder = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    throw std::invalid_argument(folder.string() + " is in use by another visforce sweep (process " +
                                (holder.empty() ? std::string("unknown") : holder) +
                                ", holding " + path.string() + "): wait for it to end, or choose another --out");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_.get(), 0) != 0 || ::pwrite(fd_.get(), pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    throw FileError("write", path, errno);
  }
}

}  // namespace visforce::sweep_detail
