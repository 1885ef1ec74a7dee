// The MuJoCo plant and its closed loop with the PassivityController.
#include "visforce/mujoco/mujoco_plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "core/format.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/io/output.hpp"
#include "visforce/core/storage.hpp"

namespace visforce {
namespace {

// --- MuJoCo's warnings and errors -------------------------------------------------------------

thread_local std::vector<std::string> t_warnings;

void on_warning(const char* message) { t_warnings.emplace_back(message ? message : "(no message)"); }

[[noreturn]] void on_error(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + (message ? message : "(no message)"));
}

// MuJoCo's default handlers print and append to MUJOCO_LOG.TXT in the working directory (and the
// error handler exits the process). Ours collect warnings per thread and throw on errors.
void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = &on_warning;
    mju_user_error = &on_error;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

// Compiles MJCF text through MuJoCo's virtual file system: nothing is written to disk.
ModelPtr compile(const std::string& xml) {
  install_handlers();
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

int id_of(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("MuJoCo model: no element named ") + name);
  return id;
}

}  // namespace

std::vector<std::string> take_mujoco_warnings() {
  std::vector<std::string> out;
  out.swap(t_warnings);
  return out;
}

// --- the model ---------------------------------------------------------------------------------

MujocoModel::MujocoModel(const Scenario& sc) : x0_(sc.plant.wall.rest_point[0]) {
  if (sc.plant.wall.stiffness[1] != 0.0) {
    throw std::invalid_argument("wall.stiffness[1] = " + format_short(sc.plant.wall.stiffness[1]) +
                                ": must be 0 for the MuJoCo model (its frictionless contact has no tangential "
                                "stiffness k_ey)");
  }
  take_mujoco_warnings();
  // Â depends only on the arm (and qpos0), not on S: compile once to read it, then with S.
  const double k_ex = sc.plant.wall.stiffness[0];
  {
    ModelPtr probe = compile(mjcf_text(sc, k_ex));
    A_ = probe->body_invweight0[2 * id_of(probe.get(), mjOBJ_BODY, "link2")];
  }
  S_ = k_ex * (1.0 - kMujocoImpedance) * A_;
  xml_ = mjcf_text(sc, S_);
  m_ = compile(xml_).release();
  d_ = mj_makeData(m_);
  if (!d_) {
    mj_deleteModel(m_);
    throw std::runtime_error("MuJoCo: cannot allocate the plant's data");
  }
  tip_body_ = id_of(m_, mjOBJ_BODY, "link2");
  tip_geom_ = id_of(m_, mjOBJ_GEOM, "tip");
  wall_geom_ = id_of(m_, mjOBJ_GEOM, "wall");
  site_ = id_of(m_, mjOBJ_SITE, "end_effector");
  mocap_ = m_->body_mocapid[id_of(m_, mjOBJ_BODY, "target")];
  load_warnings_ = take_mujoco_warnings();
}

MujocoModel::~MujocoModel() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MujocoModel::set_state(const Vec2& q, const Vec2& dq) {
  d_->qpos[0] = q[0];
  d_->qpos[1] = q[1];
  d_->qvel[0] = dq[0];
  d_->qvel[1] = dq[1];
}

Vec2 MujocoModel::q() const { return Vec2(d_->qpos[0], d_->qpos[1]); }
Vec2 MujocoModel::dq() const { return Vec2(d_->qvel[0], d_->qvel[1]); }

Vec2 MujocoModel::end_effector() const {
  const mjtNum* p = d_->site_xpos + 3 * site_;
  return Vec2(p[0], p[1]);
}

double MujocoModel::end_effector_angle() const {
  // site_xmat is the row-major rotation of the site frame: R(θ) in its top-left block.
  const mjtNum* R = d_->site_xmat + 9 * site_;
  return std::atan2(R[3], R[0]);
}

Vec2 MujocoModel::contact_force() const {
  Vec2 F = Vec2::Zero();
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    const bool tip_is_2 = c.geom2 == tip_geom_ && c.geom1 == wall_geom_;
    const bool tip_is_1 = c.geom1 == tip_geom_ && c.geom2 == wall_geom_;
    if (!tip_is_1 && !tip_is_2) continue;
    mjtNum f[6];
    mj_contactForce(m_, d_, i, f);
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

bool MujocoModel::has_contact() const {
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    if ((c.geom1 == tip_geom_ && c.geom2 == wall_geom_) || (c.geom2 == tip_geom_ && c.geom1 == wall_geom_)) return true;
  }
  return false;
}

Mat2 MujocoModel::mass_matrix() const {
  mjtNum M[4];
  mj_fullM(m_, M, d_->qM);
  Mat2 out;
  out << M[0], M[1], M[2], M[3];
  return out;
}

Mat2 MujocoModel::jacobian() const {
  mjtNum jacp[6];
  mj_jacSite(m_, d_, jacp, nullptr, site_);
  Mat2 J;
  J << jacp[0], jacp[1], jacp[2], jacp[3];
  return J;
}

std::string export_mjcf(const Scenario& sc) { return MujocoModel(sc).xml(); }

// --- the closed loop on MuJoCo -----------------------------------------------------------------

namespace {

// Every quantity of the loop at the state MuJoCo's last mj_forward saw, with the controller's
// torque for it. Mirrors ClosedLoop::evaluate, with the plant's quantities taken from MuJoCo.
void measure(const Scenario& sc, const MujocoModel& P, const Camera& camera, const PassivityController& controller,
             double t, LoopSample& o) {
  const PlantParameters& pp = sc.plant;
  o.t = t;
  o.q = P.q();
  o.dq = P.dq();
  o.p_wc = P.end_effector();
  o.theta = P.end_effector_angle();
  const Mat2 J = P.jacobian();
  o.det_J = J.determinant();
  o.p_wo = pp.target.position_at(t);
  o.dp_wo = pp.target.velocity_at(t);
  o.d = pp.disturbance.at(t);
  o.F = P.contact_force();
  // 1e-12 m: below the rounding of MuJoCo's kinematic chain (a tip placed exactly on the surface
  // reads x0 - x = -6e-17 m), far below any penetration the contact produces.
  o.in_contact = P.has_contact() || P.wall_surface() - o.p_wc[0] >= -1e-12;
  o.f = camera.image(o.theta, o.p_wc, o.p_wo);
  o.c = Camera::virtual_image(o.theta, o.f);
  o.in_image = camera.in_image(o.f);

  ControllerOutput co;
  controller.update(Measurement{t, o.q, o.dq, o.F, o.f}, co);
  o.s = co.s;
  o.xi = co.xi;
  o.u_xi = co.u_xi;
  o.u_d = co.u_d;
  o.tau = co.tau;

  const Vec2& K_Fc = controller.parameters().K_Fc;
  o.V = storage_function(P.mass_matrix(), o.xi, o.s, K_Fc, pp.wall.stiffness[0], camera.scale());
  o.uv = supply_rate(J, K_Fc, o.xi, o.s, o.u_xi, o.u_d);
  o.z_norm = controlled_output(sc.weights.eps_xi, sc.weights.eps_s, o.xi, o.s).norm();
  o.w_norm2 = disturbance_vector(o.d, o.dp_wo).squaredNorm();
}

bool sample_finite(const LoopSample& s) {
  return s.q.allFinite() && s.dq.allFinite() && s.tau.allFinite() && s.s.allFinite() && s.xi.allFinite() &&
         std::isfinite(s.V) && std::isfinite(s.uv) && std::isfinite(s.z_norm);
}

// The events of the analysis' assumptions, as simulate() reports them for the analytic plant.
class Watcher {
 public:
  Watcher(const SimulationOptions& o, double x0, SimulationResult& r) : o_(o), x0_(x0), r_(r) {}

  void watch(const LoopSample& s) {
    flag(std::abs(s.det_J) < o_.singular_det, singular_, s.t, "jacobian_near_singular", [&] {
      return "|det J_p| = " + format_short(std::abs(s.det_J)) + " m^2 < " + format_short(o_.singular_det) +
             " (Assumption 1)";
    });
    flag(!s.in_contact, lost_, s.t, "contact_lost", [&] {
      return "penetration x0 - x = " + format_short(x0_ - s.p_wc[0]) +
             " m < 0: MuJoCo's unilateral contact no longer touches the end-effector";
    });
    flag(!s.in_image, outside_, s.t, "target_outside_image", [&] {
      return "f = (" + format_short(s.f[0]) + ", " + format_short(s.f[1]) + ") px lies outside the image";
    });
  }

  void fail(double t, const char* kind, std::string detail) {
    r_.events.push_back({t, kind, std::move(detail)});
    r_.status = RunStatus::failed;
  }

  void note(double t, const char* kind, std::string detail) {
    r_.events.push_back({t, kind, std::move(detail)});
    if (r_.status == RunStatus::ok) r_.status = RunStatus::assumption_violated;
  }

 private:
  template <class Detail>
  void flag(bool now_bad, bool& was_bad, double t, const char* kind, Detail detail) {
    if (now_bad && !was_bad) note(t, kind, detail());
    was_bad = now_bad;
  }

  const SimulationOptions& o_;
  double x0_;
  SimulationResult& r_;
  bool singular_ = false, lost_ = false, outside_ = false;
};

// Breakpoints of the target motion and the disturbance, and the duration, sorted.
std::vector<double> segment_ends(const Scenario& sc) {
  std::vector<double> ends;
  sc.plant.target.breakpoints(sc.simulation.duration, ends);
  sc.plant.disturbance.breakpoints(sc.simulation.duration, ends);
  ends.push_back(sc.simulation.duration);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  return ends;
}

}  // namespace

SimulationResult simulate_mujoco(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                 MujocoRunInfo* info_out) {
  install_handlers();
  take_mujoco_warnings();
  MujocoRunInfo info;
  SimulationResult r;
  const SimulationOptions& o = sc.simulation;
  Watcher watcher(o, P.wall_surface(), r);
  const Camera camera(sc.plant.camera);
  mjModel* m = P.model();
  mjData* d = P.data();
  const std::size_t n = output_sample_count(o);
  r.samples.reserve(n);
  for (const std::string& w : P.warnings()) watcher.note(0.0, "mujoco_warning", w);

  mj_resetData(m, d);
  P.set_state(sc.q0, sc.dq0);
  d->time = 0.0;
  mj_forward(m, d);

  const double h = sc.mujoco.timestep;
  const double eps = 1e-12 * std::max(1.0, o.duration);
  const std::vector<double> ends = segment_ends(sc);
  std::size_t k = 0;  // next output sample
  auto sample_time = [&](std::size_t i) { return static_cast<double>(i) / o.output_rate; };
  double t = 0.0;
  LoopSample s, prev;
  LoopState integrals{};  // [4], [5], [6] as in LoopState
  bool have_prev = false, failed = false;
  std::array<int, mjNWARNING> seen{};

  for (const double b : ends) {
    while (!failed) {
      measure(sc, P, camera, controller, t, s);
      if (!sample_finite(s)) {
        watcher.fail(t, "non_finite", "a state, torque, error or storage value became non-finite");
        failed = true;
        break;
      }
      if (have_prev) {
        const double dt = t - prev.t;
        integrals[4] += 0.5 * dt * (prev.uv + s.uv);
        integrals[5] += 0.5 * dt * (prev.z_norm * prev.z_norm + s.z_norm * s.z_norm);
        integrals[6] += 0.5 * dt * (prev.w_norm2 + s.w_norm2);
      }
      prev = s;
      have_prev = true;
      const bool on_sample = k < n && t >= sample_time(k) - eps;
      if (t >= b - eps) {
        // The end of this segment: its sample (if any) is recorded at the start of the next one,
        // where the target and the disturbance take their new values; at the end of the run, here.
        if (b == ends.back() && on_sample) {
          s.ddq = Vec2(d->qacc[0], d->qacc[1]);
          watcher.watch(s);
          r.samples.push_back(s);
          ++k;
        }
        break;
      }

      // Actuation: motor torques τ, the disturbance d at the end-effector point, the target marker.
      d->ctrl[0] = s.tau[0];
      d->ctrl[1] = s.tau[1];
      mju_zero(d->qfrc_applied, m->nv);
      if (s.d[0] != 0.0 || s.d[1] != 0.0) {
        const mjtNum force[3] = {s.d[0], s.d[1], 0.0}, torque[3] = {0.0, 0.0, 0.0};
        mj_applyFT(m, d, force, torque, d->site_xpos + 3 * P.end_effector_site(), P.tip_body(), d->qfrc_applied);
      }
      d->mocap_pos[3 * P.target_mocap() + 0] = s.p_wo[0];
      d->mocap_pos[3 * P.target_mocap() + 1] = s.p_wo[1];

      // The step: to the next sample or breakpoint when nearer than h, without slivers.
      const double stop = std::min(b, k < n ? sample_time(k + (on_sample ? 1 : 0)) : b);
      double next = t + h;
      if (next >= stop - 1e-6 * h) next = stop;
      m->opt.timestep = next - t;
      for (int i = 0; i < mjNWARNING; ++i) d->warning[i].number = 0;
      const double time_before = d->time;
      mj_step(m, d);
      ++r.steps;

      if (on_sample) {
        s.ddq = Vec2(d->qacc[0], d->qacc[1]);  // the acceleration of this step, at t
        watcher.watch(s);
        r.samples.push_back(s);
        ++k;
      }
      const std::vector<std::string> messages = take_mujoco_warnings();
      bool reset = d->time < time_before;
      for (int i = 0; i < mjNWARNING; ++i) {
        const int count = d->warning[i].number;
        if (count <= 0) continue;
        const std::string text = mju_warningText(i, d->warning[i].lastinfo);
        info.warnings[text] += static_cast<std::uint64_t>(count);
        if (i == mjWARN_BADQPOS || i == mjWARN_BADQVEL || i == mjWARN_BADQACC) reset = true;
        if (!seen[i]++) watcher.note(next, "mujoco_warning", text);
      }
      for (const std::string& msg : messages) {
        if (info.warnings.count(msg) == 0) {
          info.warnings[msg] += 1;
          watcher.note(next, "mujoco_warning", msg);
        }
      }
      if (reset) {
        info.state_reset = true;
        watcher.fail(next, "mujoco_state_reset",
                     "mj_step reset the state after a non-finite or huge position, velocity or acceleration");
        failed = true;
        break;
      }
      t = next;
      mj_forward(m, d);  // contact and kinematics at the new state, for its measurement
      if (r.steps >= o.max_steps) {
        watcher.fail(t, "integrator_failure", "more than " + std::to_string(o.max_steps) + " steps");
        failed = true;
        break;
      }
    }
    if (failed) break;
  }
  m->opt.timestep = h;

  info.final_sample = failed && !r.samples.empty() ? r.samples.back() : s;
  r.final_time = info.final_sample.t;
  const LoopSample& f = info.final_sample;
  r.final_state = {f.q[0], f.q[1], f.dq[0], f.dq[1], integrals[4], integrals[5], integrals[6]};
  r.rhs_evaluations = r.steps;  // one controller update and one MuJoCo step each
  if (info_out) *info_out = std::move(info);
  return r;
}

SimulationResult simulate_mujoco(const Scenario& sc, MujocoRunInfo* info) {
  MujocoModel plant(sc);
  const PassivityController controller(sc.controller);
  return simulate_mujoco(sc, plant, controller, info);
}

// --- comparison and summary --------------------------------------------------------------------

PlantDifference compare_runs(const SimulationResult& a, const SimulationResult& b) {
  PlantDifference out;
  out.samples = std::min(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < out.samples; ++i) {
    const LoopSample &x = a.samples[i], &y = b.samples[i];
    out.max_abs_dq = std::max(out.max_abs_dq, (x.q - y.q).cwiseAbs().maxCoeff());
    out.max_abs_ddq = std::max(out.max_abs_ddq, (x.dq - y.dq).cwiseAbs().maxCoeff());
    out.max_abs_ds = out.max_abs_ds.cwiseMax((x.s - y.s).cwiseAbs());
    out.max_abs_dp_wc = std::max(out.max_abs_dp_wc, (x.p_wc - y.p_wc).norm());
    if (i + 1 == out.samples) {
      out.final_abs_ds = (x.s - y.s).cwiseAbs();
      out.final_abs_dq = (x.q - y.q).cwiseAbs().maxCoeff();
    }
  }
  return out;
}

double first_contact_lost(const SimulationResult& r) {
  for (const Event& e : r.events) {
    if (e.kind == "contact_lost") return e.t;
  }
  return -1.0;
}

nlohmann::ordered_json mujoco_run_summary(const Scenario& sc, const MujocoModel& P, const SimulationResult& r,
                                          const MujocoRunInfo& info, const SimulationResult& analytic) {
  using J = nlohmann::ordered_json;
  auto pair = [](const Vec2& v) { return J{v[0], v[1]}; };
  const ClosedLoop loop = make_closed_loop(sc);
  J j = run_summary(sc, loop, r);
  // run_summary evaluates the final state on the analytic model; a MuJoCo run's final values are
  // MuJoCo's own.
  const LoopSample& f = info.final_sample;
  j["final"] = {{"t", r.final_time}, {"q", pair(f.q)}, {"s", pair(f.s)}, {"xi", pair(f.xi)}};
  const double V0 = r.samples.empty() ? f.V : r.samples.front().V;
  j["V_final"] = f.V;
  j["passivity_residual"] = f.V - V0 - r.final_state[4];
  j["rhs_evaluations"] = r.rhs_evaluations;

  J mj;
  mj["version"] = mj_versionString();
  mj["timestep"] = sc.mujoco.timestep;
  mj["integrator"] = to_string(sc.mujoco.integrator);
  mj["contact"] = to_string(ContactModel::unilateral);  // MuJoCo's contact only pushes
  mj["scenario_wall_contact"] = to_string(sc.plant.wall.contact);
  mj["tip_radius"] = kMujocoTipRadius;
  mj["solimp_d"] = kMujocoImpedance;
  mj["solref"] = {-P.solref_stiffness(), 0.0};
  mj["body_invweight0_tip"] = P.inverse_weight();
  J warnings = J::object();
  for (const auto& [text, count] : info.warnings) warnings[text] = count;
  mj["warnings"] = warnings;
  mj["state_reset"] = info.state_reset;

  const PlantDifference dif = compare_runs(r, analytic);
  J cmp;
  cmp["analytic_status"] = to_string(analytic.status);
  cmp["analytic_wall_contact"] = mj["scenario_wall_contact"];
  cmp["samples_compared"] = dif.samples;
  cmp["max_abs_dq"] = dif.max_abs_dq;
  cmp["max_abs_ddq"] = dif.max_abs_ddq;
  cmp["max_abs_ds"] = pair(dif.max_abs_ds);
  cmp["max_abs_dp_wc"] = dif.max_abs_dp_wc;
  cmp["final_abs_dq"] = dif.final_abs_dq;
  cmp["final_abs_ds"] = pair(dif.final_abs_ds);
  double min_Fx_analytic = INFINITY;
  for (const LoopSample& s : analytic.samples) min_Fx_analytic = std::min(min_Fx_analytic, s.F[0]);
  cmp["analytic_min_Fx"] = analytic.samples.empty() ? J() : J(min_Fx_analytic);
  const double lost_mj = first_contact_lost(r), lost_an = first_contact_lost(analytic);
  cmp["contact_lost_t"] = lost_mj >= 0 ? J(lost_mj) : J();
  cmp["analytic_contact_lost_t"] = lost_an >= 0 ? J(lost_an) : J();

  // Insert after "events", before the resolved scenario, so the file reads top-down.
  J out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "resolved_scenario") {
      out["plant"] = to_string(SimulationPlant::mujoco);
      out["mujoco"] = mj;
      out["comparison_with_analytic"] = cmp;
    }
    out[it.key()] = it.value();
  }
  return out;
}

MujocoRun run_on_mujoco(const Scenario& sc) {
  MujocoRun run;
  MujocoModel plant(sc);
  const PassivityController controller(sc.controller);
  MujocoRunInfo info;
  run.result = simulate_mujoco(sc, plant, controller, &info);
  const ClosedLoop loop = make_closed_loop(sc);
  run.analytic = simulate(loop, initial_state(sc), sc.simulation);
  run.summary = mujoco_run_summary(sc, plant, run.result, info, run.analytic);
  return run;
}

}  // namespace visforce
