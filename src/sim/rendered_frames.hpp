#pragma once
// The frames a FrameSource gives a sampled loop, whatever the arm and the plant: each captured from
// the true state at t_j and kept for camera.csv. The list is filled in place from records made when
// the run starts (a chain's q sized there), so that no frame allocates; frames beyond it are
// captured all the same, and not kept.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "visforce/sim/frame_source.hpp"

namespace visforce::sim_detail {

template <class Record>
class RenderedFrames {
 public:
  /// `blank`: a record with q of the arm's size; `frames` gets `capacity` of them until finish().
  RenderedFrames(FrameSource& source, std::vector<Record>& frames, std::size_t capacity, const Record& blank)
      : source_(source), frames_(frames), spare_(blank) {
    frames_.assign(capacity, blank);
  }

  /// Frame j at t_j from the true joint angles q, the image's rotation θ, the target's p_wo and the
  /// model's image f at t_j.
  const Record& capture(std::uint64_t j, double t, const Eigen::Ref<const Eigen::VectorXd>& q, double theta,
                        const Vec2& p_wo, const Vec2& f_model) noexcept {
    Record& fr = kept_ < frames_.size() ? frames_[kept_++] : spare_;
    fr.j = j;
    fr.t = t;
    fr.q = q;
    if constexpr (requires { fr.theta; }) fr.theta = theta;
    fr.p_wo = p_wo;
    fr.f_model = f_model;
    fr.capture = source_.capture(fr.j, fr.t, fr.q, fr.p_wo, fr.f_model);
    return fr;
  }

  /// The list down to the frames captured.
  void finish() { frames_.erase(frames_.begin() + static_cast<std::ptrdiff_t>(kept_), frames_.end()); }

 private:
  FrameSource& source_;
  std::vector<Record>& frames_;
  Record spare_;
  std::size_t kept_ = 0;
};

}  // namespace visforce::sim_detail
