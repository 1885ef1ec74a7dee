// The scenario's plant as a compiled MuJoCo model.
#include <cmath>
#include <cstring>
#include <functional>
#include <memory>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "core/format.hpp"
#include "mujoco/model_parts.hpp"
#include "visforce/mujoco/mujoco_handlers.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/mujoco/mujoco_chain_plant.hpp"
#endif

namespace visforce {
namespace {

using ModelPtr = mujoco_detail::MjModelPtr;

// Compiles MJCF text through MuJoCo's virtual file system: nothing is written to disk.
ModelPtr compile(const std::string& xml) {
  struct VfsDeleter {
    void operator()(mjVFS* v) const {
      mj_deleteVFS(v);
      delete v;
    }
  };
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);  // about 2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "visforce_plant.xml";
  // One byte more than the text, for a terminating zero: the parser always finds the text's end.
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size()) + 1) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the model in its virtual file system");
  }
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  static_cast<char*>(vfs->filedata[i])[xml.size()] = '\0';
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  if (!m) throw std::runtime_error(std::string("MuJoCo cannot compile the plant's model: ") + error);
  return ModelPtr(m);
}

}  // namespace

mjModel* compile_mjcf(const std::string& xml) { return compile(xml).release(); }

int mujoco_detail::id_of(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("MuJoCo model: no element named ") + name);
  return id;
}

using mujoco_detail::id_of;

void MujocoScene::ModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }
void MujocoScene::DataDeleter::operator()(mjData_* d) const { mj_deleteData(d); }

MujocoScene::MujocoScene(const WallParameters& wall) : x0_(wall.rest_point[0]) {
  if (wall.stiffness[1] != 0.0) {
    throw std::invalid_argument("wall.stiffness[1] = " + format_short(wall.stiffness[1]) +
                                ": must be 0 for the MuJoCo model (its frictionless contact has no tangential "
                                "stiffness k_ey)");
  }
}

void MujocoScene::build(const std::function<std::string(double)>& mjcf, double k_ex, const std::string& tip_body) {
  const mujoco_detail::HandlerScope handlers;
  take_mujoco_warnings();
  // Â depends only on the arm (and qpos0), not on S: compile once to read it, then with S.
  {
    ModelPtr probe = compile(mjcf(k_ex));
    A_ = probe->body_invweight0[2 * id_of(probe.get(), mjOBJ_BODY, tip_body.c_str())];
  }
  S_ = k_ex * (1.0 - kMujocoImpedance) * A_;
  xml_ = mjcf(S_);
  m_.reset(compile(xml_).release());
  d_.reset(mj_makeData(m_.get()));
  if (!d_) throw std::runtime_error("MuJoCo: cannot allocate the plant's data");
  tip_body_ = id_of(m_.get(), mjOBJ_BODY, tip_body.c_str());
  tip_geom_ = id_of(m_.get(), mjOBJ_GEOM, "tip");
  wall_geom_ = id_of(m_.get(), mjOBJ_GEOM, "wall");
  site_ = id_of(m_.get(), mjOBJ_SITE, "end_effector");
  mocap_ = m_->body_mocapid[id_of(m_.get(), mjOBJ_BODY, "target")];
  load_warnings_ = take_mujoco_warnings();
}

MujocoModel::MujocoModel(const Scenario& sc) : MujocoScene(sc.plant.wall) {
  build([&sc](double S) { return mjcf_text(sc, S); }, sc.plant.wall.stiffness[0], "link2");
}

void MujocoModel::set_state(const Vec2& q, const Vec2& dq) {
  mjData* d = data();
  d->qpos[0] = q[0];
  d->qpos[1] = q[1];
  d->qvel[0] = dq[0];
  d->qvel[1] = dq[1];
}

Vec2 MujocoModel::q() const { return Vec2(data()->qpos[0], data()->qpos[1]); }
Vec2 MujocoModel::dq() const { return Vec2(data()->qvel[0], data()->qvel[1]); }

Vec2 MujocoModel::end_effector() const {
  const mjtNum* p = data()->site_xpos + 3 * end_effector_site();
  return Vec2(p[0], p[1]);
}

double MujocoModel::end_effector_angle() const {
  // site_xmat is the row-major rotation of the site frame: R(θ) in its top-left block.
  const mjtNum* R = data()->site_xmat + 9 * end_effector_site();
  return std::atan2(R[3], R[0]);
}

Vec2 MujocoScene::contact_force() const {
  Vec2 F = Vec2::Zero();
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const bool tip_is_2 = c.geom2 == tip_geom_ && c.geom1 == wall_geom_;
    const bool tip_is_1 = c.geom1 == tip_geom_ && c.geom2 == wall_geom_;
    if (!tip_is_1 && !tip_is_2) continue;
    mjtNum f[6];
    mj_contactForce(m_.get(), d_.get(), i, f);
    // f is in the contact frame, whose rows are the normal (from geom1 to geom2) and two tangents;
    // a positive normal force pushes geom2 along the normal.
    const double sign = tip_is_2 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k) {
      F[0] += sign * f[k] * c.frame[3 * k + 0];
      F[1] += sign * f[k] * c.frame[3 * k + 1];
    }
  }
  return F;
}

bool MujocoScene::has_contact() const {
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if ((c.geom1 == tip_geom_ && c.geom2 == wall_geom_) || (c.geom2 == tip_geom_ && c.geom1 == wall_geom_)) return true;
  }
  return false;
}

Mat2 MujocoModel::mass_matrix() const {
  mjtNum M[4];
  mj_fullM(model(), M, data()->qM);
  Mat2 out;
  out << M[0], M[1], M[2], M[3];
  return out;
}

Mat2 MujocoModel::jacobian() const {
  mjtNum jacp[6];
  mj_jacSite(model(), data(), jacp, nullptr, end_effector_site());
  Mat2 J;
  J << jacp[0], jacp[1], jacp[2], jacp[3];
  return J;
}

std::string export_mjcf(const Scenario& sc) {
#if VISFORCE_HAS_URDF
  if (sc.urdf_arm) return MujocoChainModel(sc).xml();
#endif
  return MujocoModel(sc).xml();
}

}  // namespace visforce
