#pragma once
// The progress= keyword of visforce.tune, certify, margins and run_many: progress(done, total),
// called with the GIL held, from one thread at a time, after each unit of work.
#include <cstddef>
#include <optional>
#include <utility>

#include <pybind11/pybind11.h>

namespace visforce::python {

class PythonProgress {
 public:
  explicit PythonProgress(const pybind11::object& callback) : callback_(callback) {}
  bool given() const { return !callback_.is_none(); }

  /// Called with the GIL released; its first exception is kept and later calls skipped.
  void operator()(std::size_t done, std::size_t total) {
    pybind11::gil_scoped_acquire hold;
    if (error_) return;
    try {
      callback_(done, total);
    } catch (pybind11::error_already_set& e) {
      error_.emplace(std::move(e));
    }
  }

  /// The callback's first exception, raised once the work has finished (the GIL held).
  void raise_if_failed() {
    if (error_) throw std::move(*error_);
  }

 private:
  const pybind11::object& callback_;
  std::optional<pybind11::error_already_set> error_;
};

}  // namespace visforce::python
