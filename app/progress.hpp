#pragma once
// The progress line of long work on stderr: "tune: 120/400 evaluations", rewritten in place ("\r")
// at most ten times a second and ended with a newline, only when stderr is a terminal and --quiet
// is not given. Nothing otherwise: a log file or a pipe reads the same with or without it.
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <iostream>
#include <string>

namespace visforce::cli {

/// --quiet, a global option of every command.
inline bool quiet = false;

class ProgressLine {
 public:
  /// `what` starts the line ("tune"), `unit` follows the count ("evaluations").
  ProgressLine(std::string what, std::string unit)
      : what_(std::move(what)), unit_(std::move(unit)), shown_(!quiet && ::isatty(STDERR_FILENO) == 1) {}
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool shown() const { return shown_; }

  /// done of total, with `extra` after the count; the last (done == total) is always drawn.
  void update(std::size_t done, std::size_t total, const std::string& extra = "") {
    if (!shown_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done != total && drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    drawn_ = true;
    std::string line = "\r" + what_ + ": " + std::to_string(done) + "/" + std::to_string(total) + " " + unit_ + extra;
    // Blank what a longer line before left.
    const std::size_t length = line.size();
    if (length < width_) line.append(width_ - length, ' ');
    width_ = length;
    std::cerr << line << std::flush;
  }

  /// Ends the line with a newline, once, if one was drawn.
  void finish() {
    if (drawn_ && !finished_) std::cerr << "\n" << std::flush;
    finished_ = true;
  }

 private:
  std::string what_, unit_;
  bool shown_;
  bool drawn_ = false, finished_ = false;
  std::size_t width_ = 0;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace visforce::cli
