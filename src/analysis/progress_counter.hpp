#pragma once
// Counts the finished units of a parallel loop and reports each, one call at a time.
#include <cstddef>
#include <mutex>

#include "visforce/analysis/progress.hpp"

namespace visforce::analysis_detail {

class ProgressCounter {
 public:
  ProgressCounter(const ProgressCallback& callback, std::size_t total) : callback_(callback), total_(total) {}

  /// One unit finished; thread-safe.
  void tick() {
    if (!callback_) return;
    const std::lock_guard lock(mutex_);
    ++done_;
    callback_(WorkProgress{done_, total_});
  }

 private:
  const ProgressCallback& callback_;
  std::size_t total_;
  std::size_t done_ = 0;
  std::mutex mutex_;
};

}  // namespace visforce::analysis_detail
