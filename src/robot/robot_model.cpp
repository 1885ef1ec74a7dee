#include "visforce/robot/robot_model.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntarrayvel.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/segment.hpp>

#include "core/format.hpp"
#include "robot/urdf_chain.hpp"

namespace visforce {
namespace {

constexpr std::array<RobotFrame, 2> kFrames{RobotFrame::tool, RobotFrame::camera};

KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

}  // namespace

namespace {

// A frame's Jacobian (or its derivative) on its own chain, whose joints are the first of q, as the
// whole chain's: the joints after the frame's link do not move it.
const Eigen::Matrix<double, 6, Eigen::Dynamic>& widen(const KDL::Jacobian& frame,
                                                      Eigen::Matrix<double, 6, Eigen::Dynamic>& out) {
  const auto nf = static_cast<Eigen::Index>(frame.columns());
  out.leftCols(nf) = frame.data;
  out.rightCols(out.cols() - nf).setZero();
  return out;
}

}  // namespace

struct RobotModel::Impl {
  RobotDescription description;
  UrdfChain chain;                  // base → tip: the dynamics
  std::array<UrdfChain, 2> frames;  // base → each named frame's link (kFrames' order): its kinematics
};

// KDL's solvers keep references to their chains, which live in the model's Impl; `model` keeps that
// alive as long as the data.
struct RobotData::Solvers {
  // One named frame's solvers, on the chain base → its link, whose joints are the first nf of q.
  struct Frame {
    explicit Frame(const KDL::Chain& chain)
        : nf(static_cast<int>(chain.getNrOfJoints())),
          fk(chain),
          jac(chain),
          jac_dot(chain),
          q(nf),
          qv(nf),
          J(nf),
          dJ(nf) {
      jac_dot.setRepresentation(KDL::ChainJntToJacDotSolver::HYBRID);
    }
    int nf;
    KDL::ChainFkSolverPos_recursive fk;
    KDL::ChainJntToJacSolver jac;
    KDL::ChainJntToJacDotSolver jac_dot;
    KDL::JntArray q;
    KDL::JntArrayVel qv;
    KDL::Jacobian J, dJ;
    KDL::Frame pose;
    KDL::Twist twist;
  };

  Solvers(std::shared_ptr<const void> model, const KDL::Chain& chain, const std::array<const KDL::Chain*, 2>& frames,
          const Eigen::Vector3d& gravity)
      : model(std::move(model)),
        dynamics(chain, to_kdl(gravity)),
        rne(chain, KDL::Vector::Zero()),
        q(chain.getNrOfJoints()),
        x(chain.getNrOfJoints()),
        zero(chain.getNrOfJoints()),
        tau(chain.getNrOfJoints()),
        h_plus(chain.getNrOfJoints()),
        H(chain.getNrOfJoints()),
        f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero()),
        tool(*frames[0]),
        camera(*frames[1]) {
    zero.data.setZero();
  }

  Frame& frame(RobotFrame f) { return f == RobotFrame::tool ? tool : camera; }

  std::shared_ptr<const void> model;
  KDL::ChainDynParam dynamics;  // M(q) and g(q), with the description's gravity
  KDL::ChainIdSolver_RNE rne;   // the bias h(x), without gravity
  KDL::JntArray q, x, zero, tau;
  Eigen::VectorXd h_plus;
  KDL::JntSpaceInertiaMatrix H;
  KDL::Wrenches f_ext;
  Frame tool, camera;
};

RobotData::RobotData(std::unique_ptr<Solvers> solvers, int n)
    : M(Eigen::MatrixXd::Zero(n, n)),
      C(Eigen::MatrixXd::Zero(n, n)),
      Cv(Eigen::VectorXd::Zero(n)),
      h(Eigen::VectorXd::Zero(n)),
      g(Eigen::VectorXd::Zero(n)),
      J(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, n)),
      dJdq(Eigen::Matrix<double, 6, 1>::Zero()),
      dJ(Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, n)),
      solvers_(std::move(solvers)) {}
RobotData::RobotData(RobotData&&) noexcept = default;
RobotData& RobotData::operator=(RobotData&&) noexcept = default;
RobotData::~RobotData() = default;

RobotModel::RobotModel(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
RobotModel::RobotModel(const RobotModel&) = default;
RobotModel& RobotModel::operator=(const RobotModel&) = default;
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::from_urdf(const RobotDescription& d) {
  auto impl = std::make_shared<Impl>();
  impl->description = d;
  const UrdfFile file = read_urdf(d.urdf);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(d.gravity[i])) {
      throw std::invalid_argument(file.name + ": gravity[" + std::to_string(i) + "] = " + format_shortest(d.gravity[i]) +
                                  ": must be finite");
    }
  }
  impl->chain = urdf_chain(file, d.base, d.tip);
  // An unnamed frame is the tip's.
  impl->frames[0] = urdf_frame_chain(file, impl->chain, "tool", d.tool.empty() ? d.tip : d.tool);
  impl->frames[1] = urdf_frame_chain(file, impl->chain, "camera", d.camera.empty() ? d.tip : d.camera);
  // A frame's offset from its link: one more fixed segment on its chain (no joint: q is unchanged).
  const auto append = [&](UrdfChain& c, const Eigen::Isometry3d& T, const char* key) {
    const Eigen::Matrix3d R = T.linear();
    if (!T.matrix().allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
        std::abs(R.determinant() - 1.0) > 1e-9) {
      throw std::invalid_argument(file.name + ": " + key + "_offset: must be a rigid transform (finite, its rotation orthonormal to 1e-9)");
    }
    if (T.matrix() == Eigen::Matrix4d::Identity()) return;
    KDL::Rotation r(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
    c.chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                    KDL::Frame(r, KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()))));
  };
  append(impl->frames[0], d.tool_offset, "tool");
  append(impl->frames[1], d.camera_offset, "camera");
  if (d.tool.empty()) impl->description.tool = d.tip;
  if (d.camera.empty()) impl->description.camera = d.tip;
  return RobotModel(std::move(impl));
}

int RobotModel::dof() const { return static_cast<int>(impl_->chain.joint_names.size()); }
const RobotDescription& RobotModel::description() const { return impl_->description; }
const std::vector<std::string>& RobotModel::joint_names() const { return impl_->chain.joint_names; }
const std::vector<JointLimits>& RobotModel::limits() const { return impl_->chain.limits; }

std::vector<Eigen::Vector3d> RobotModel::link_origins(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  assert(q.size() == dof());
  const KDL::Chain& chain = impl_->chain.chain;
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray qq(chain.getNrOfJoints());
  qq.data = q;
  std::vector<Eigen::Vector3d> out{Eigen::Vector3d::Zero()};
  const auto add = [&](const KDL::Frame& f) {
    const Eigen::Vector3d p(f.p.x(), f.p.y(), f.p.z());
    // 1e-12 m: far below any link's length, far above the rounding of a zero offset (exactly 0).
    if ((p - out.back()).norm() > 1e-12) out.push_back(p);
  };
  KDL::Frame f;
  for (unsigned k = 1; k <= chain.getNrOfSegments(); ++k) {
    fk.JntToCart(qq, f, static_cast<int>(k));
    add(f);
  }
  const KDL::Chain& tool = impl_->frames[0].chain;
  KDL::ChainFkSolverPos_recursive tool_fk(tool);
  KDL::JntArray qt(tool.getNrOfJoints());
  qt.data = q.head(tool.getNrOfJoints());
  tool_fk.JntToCart(qt, f);
  add(f);
  return out;
}

RobotData RobotModel::make_data() const {
  auto solvers = std::make_unique<RobotData::Solvers>(
      impl_, impl_->chain.chain, std::array<const KDL::Chain*, 2>{&impl_->frames[0].chain, &impl_->frames[1].chain},
      impl_->description.gravity);
  return RobotData(std::move(solvers), dof());
}

const Eigen::MatrixXd& RobotModel::mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& q, RobotData& d) const {
  auto& s = *d.solvers_;
  assert(q.size() == dof());
  s.q.data = q;
  [[maybe_unused]] const int status = s.dynamics.JntToMass(s.q, s.H);
  assert(status == 0);
  d.M = s.H.data;
  return d.M;
}

const Eigen::VectorXd& RobotModel::bias(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& x, RobotData& d) const {
  auto& s = *d.solvers_;
  assert(q.size() == dof() && x.size() == dof());
  s.q.data = q;
  s.x.data = x;
  [[maybe_unused]] const int status = s.rne.CartToJnt(s.q, s.x, s.zero, s.f_ext, s.tau);
  assert(status == 0);
  d.h = s.tau.data;
  return d.h;
}

const Eigen::VectorXd& RobotModel::coriolis_times(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                  const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                  const Eigen::Ref<const Eigen::VectorXd>& v, RobotData& d) const {
  auto& s = *d.solvers_;
  assert(q.size() == dof() && dq.size() == dof() && v.size() == dof());
  s.q.data = q;
  s.x.data = dq + v;
  [[maybe_unused]] int status = s.rne.CartToJnt(s.q, s.x, s.zero, s.f_ext, s.tau);
  assert(status == 0);
  s.h_plus = s.tau.data;
  s.x.data = dq - v;
  status = s.rne.CartToJnt(s.q, s.x, s.zero, s.f_ext, s.tau);
  assert(status == 0);
  d.Cv = 0.25 * (s.h_plus - s.tau.data);
  return d.Cv;
}

const Eigen::MatrixXd& RobotModel::coriolis(const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Ref<const Eigen::VectorXd>& dq, RobotData& d) const {
  auto& s = *d.solvers_;
  assert(q.size() == dof() && dq.size() == dof());
  s.q.data = q;
  for (int i = 0; i < dof(); ++i) {
    s.x.data = dq;
    s.x.data[i] += 1.0;
    [[maybe_unused]] int status = s.rne.CartToJnt(s.q, s.x, s.zero, s.f_ext, s.tau);
    assert(status == 0);
    s.h_plus = s.tau.data;
    s.x.data[i] -= 2.0;
    status = s.rne.CartToJnt(s.q, s.x, s.zero, s.f_ext, s.tau);
    assert(status == 0);
    d.C.col(i) = 0.25 * (s.h_plus - s.tau.data);
  }
  return d.C;
}

const Eigen::VectorXd& RobotModel::gravity(const Eigen::Ref<const Eigen::VectorXd>& q, RobotData& d) const {
  auto& s = *d.solvers_;
  assert(q.size() == dof());
  s.q.data = q;
  [[maybe_unused]] const int status = s.dynamics.JntToGravity(s.q, s.tau);
  assert(status == 0);
  d.g = s.tau.data;
  return d.g;
}

const FramePose& RobotModel::frame_pose(RobotFrame frame, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        RobotData& d) const {
  auto& f = d.solvers_->frame(frame);
  assert(q.size() == dof());
  f.q.data = q.head(f.nf);
  [[maybe_unused]] const int status = f.fk.JntToCart(f.q, f.pose);
  assert(status == 0);
  for (int i = 0; i < 3; ++i) {
    d.pose.p[i] = f.pose.p[i];
    for (int j = 0; j < 3; ++j) d.pose.R(i, j) = f.pose.M(i, j);
  }
  return d.pose;
}

const Eigen::Matrix<double, 6, Eigen::Dynamic>& RobotModel::jacobian(RobotFrame frame,
                                                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                                                     RobotData& d) const {
  auto& f = d.solvers_->frame(frame);
  assert(q.size() == dof());
  f.q.data = q.head(f.nf);
  [[maybe_unused]] const int status = f.jac.JntToJac(f.q, f.J);
  assert(status == 0);
  return widen(f.J, d.J);
}

const Eigen::Matrix<double, 6, 1>& RobotModel::jacobian_derivative_times_velocity(
    RobotFrame frame, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
    RobotData& d) const {
  auto& f = d.solvers_->frame(frame);
  assert(q.size() == dof() && dq.size() == dof());
  f.qv.q.data = q.head(f.nf);
  f.qv.qdot.data = dq.head(f.nf);
  [[maybe_unused]] const int status = f.jac_dot.JntToJacDot(f.qv, f.twist);
  assert(status == 0);
  for (int i = 0; i < 3; ++i) {
    d.dJdq[i] = f.twist.vel[i];
    d.dJdq[3 + i] = f.twist.rot[i];
  }
  return d.dJdq;
}

const Eigen::Matrix<double, 6, Eigen::Dynamic>& RobotModel::jacobian_derivative(RobotFrame frame,
                                                                                const Eigen::Ref<const Eigen::VectorXd>& q,
                                                                                const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                                                RobotData& d) const {
  auto& f = d.solvers_->frame(frame);
  assert(q.size() == dof() && dq.size() == dof());
  f.qv.q.data = q.head(f.nf);
  f.qv.qdot.data = dq.head(f.nf);
  [[maybe_unused]] const int status = f.jac_dot.JntToJacDot(f.qv, f.dJ);
  assert(status == 0);
  return widen(f.dJ, d.dJ);
}

}  // namespace visforce
