#pragma once
// What the plants' models share inside the mujoco layer.
#include <memory>

#include <mujoco/mujoco.h>

namespace visforce::mujoco_detail {

/// The id of the named element of `type` (mjOBJ_BODY, ...); throws std::runtime_error naming it when
/// the model has none.
int id_of(const mjModel* m, int type, const char* name);

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;

}  // namespace visforce::mujoco_detail
