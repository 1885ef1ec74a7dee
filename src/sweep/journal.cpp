#include "sweep/journal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <utility>

#include "sweep/text.hpp"
#include "visforce/io/file_error.hpp"

namespace visforce::sweep_detail {
namespace fs = std::filesystem;
namespace {

std::string journal_header(const SweepSpec& spec, const SweepShard& shard) {
  return "# visforce sweep journal " + spec.identity + " shard " + std::to_string(shard.index) + "/" +
         std::to_string(shard.count) + " runs " + std::to_string(spec.run_count()) + "\n";
}

}  // namespace

Journal::Journal(fs::path path, UniqueFd fd)
    : path_(std::move(path)), fd_(std::move(fd)), last_sync_(std::chrono::steady_clock::now()) {}

Journal Journal::open(const fs::path& path, const SweepSpec& spec, const SweepShard& shard,
                      std::map<std::size_t, std::string>& done) {
  Journal journal(path, UniqueFd(::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC | O_NOFOLLOW, 0644)));
  if (!journal.fd_) throw FileError("open", path, errno);
  const int fd = journal.fd_.get();
  std::string text;
  {
    char buf[1 << 16];
    ssize_t n;
    while ((n = ::pread(fd, buf, sizeof buf, static_cast<off_t>(text.size()))) > 0) text.append(buf, n);
    if (n < 0) throw FileError("read", path, errno);
  }
  const std::string header = journal_header(spec, shard);
  // Empty, or a header cut short (the disk was full when it was written): written afresh.
  if (text.size() < header.size() && header.compare(0, text.size(), text) == 0) {
    if (!text.empty() && ::ftruncate(fd, 0) != 0) throw FileError("truncate", path, errno);
    journal.size_ = 0;
    journal.append(header);
    return journal;
  }
  if (text.compare(0, header.size(), header) != 0) {
    throw std::invalid_argument(path.string() +
                                " belongs to another sweep (a different sweep file, base scenario or shard): "
                                "remove the folder or choose another --out");
  }
  // Every complete line must be a row of this shard, once: a line that is not one means the file
  // was changed by something other than visforce, and its rows are not merged on trust.
  const std::size_t fields = sweep_columns(spec).size();
  std::map<std::size_t, std::size_t> line_of;  // run index -> its line in the file
  std::size_t pos = header.size(), complete = header.size(), line_number = 1;
  auto refuse = [&](std::string_view line, const std::string& why) {
    std::string shown(line.substr(0, 60));
    if (line.size() > 60) shown += "...";
    throw std::invalid_argument(path.string() + ":" + std::to_string(line_number) + ": " + why + ": \"" + shown +
                                "\"; the journal was not written by this sweep as it stands: remove the line (or the "
                                "folder, to start again)");
  };
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) break;  // a row cut short by a kill: run it again
    ++line_number;
    const std::string_view line(text.data() + pos, nl - pos);
    std::size_t index = 0;
    if (!row_index(line, index)) refuse(line, "not a row (a row starts with its run index)");
    if (index >= spec.run_count()) {
      refuse(line, "run " + std::to_string(index) + " is outside the sweep's " + std::to_string(spec.run_count()) + " runs");
    }
    if (!shard.contains(index)) {
      refuse(line, "run " + std::to_string(index) + " is not in shard " + std::to_string(shard.index) + "/" +
                       std::to_string(shard.count));
    }
    if (const std::size_t n = csv_field_count(line); n != fields) {
      refuse(line, n == 0 ? std::string("not a CSV row (a quote is not closed)")
                          : std::to_string(n) + " fields, where this sweep's rows have " + std::to_string(fields));
    }
    if (const auto [it, fresh] = line_of.emplace(index, line_number); !fresh) {
      refuse(line, "run " + std::to_string(index) + " again (first on line " + std::to_string(it->second) + ")");
    }
    done.emplace(index, std::string(line) + "\n");
    pos = nl + 1;
    complete = pos;
  }
  if (complete < text.size() && ::ftruncate(fd, static_cast<off_t>(complete)) != 0) {
    throw FileError("truncate", path, errno);
  }
  journal.size_ = complete;
  return journal;
}

void Journal::append(std::string_view row) {
  // One write() on a local file system; a short one (a full disk) continues, and a failure cuts the
  // file back to its last whole line. Should that fail too, the part written is a last line cut
  // short, which the next start drops.
  std::string_view rest = row;
  while (!rest.empty()) {
    const ssize_t n = ::write(fd_.get(), rest.data(), rest.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      [[maybe_unused]] const int cut = ::ftruncate(fd_.get(), static_cast<off_t>(size_));
      throw FileError("write", path_, error);
    }
    rest.remove_prefix(static_cast<std::size_t>(n));
  }
  size_ += row.size();
  const auto now = std::chrono::steady_clock::now();
  if (now - last_sync_ > std::chrono::seconds(2)) {
    sync();
    last_sync_ = now;
  }
}

void Journal::sync() {
  // A file system that reports a failed write late (NFS) reports it here.
  if (::fdatasync(fd_.get()) != 0 && errno != EINVAL) throw FileError("write", path_, errno);
}

}  // namespace visforce::sweep_detail
