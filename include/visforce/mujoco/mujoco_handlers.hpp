#pragma once
// MuJoCo's process-wide error and warning handlers, installed only while visforce calls MuJoCo
// (the plant here, the renderer in the vision layer).
namespace visforce::mujoco_detail {

/// While one exists (on any thread), MuJoCo's warnings are collected per thread (take_mujoco_warnings)
/// and its errors become std::runtime_error; MuJoCo then never prints, writes MUJOCO_LOG.TXT or exits.
/// The handlers found when the first scope opens are restored when the last one closes, so that a
/// host program's own handlers survive.
class HandlerScope {
 public:
  HandlerScope();
  ~HandlerScope();
  HandlerScope(const HandlerScope&) = delete;
  HandlerScope& operator=(const HandlerScope&) = delete;
};

}  // namespace visforce::mujoco_detail
