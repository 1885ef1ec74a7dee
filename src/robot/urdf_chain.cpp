#include "robot/urdf_chain.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <console_bridge/console.h>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>
#include <urdf_model/joint.h>
#include <urdf_model/link.h>
#include <urdf_model/model.h>
#include <urdf_model/pose.h>
#include <urdf_parser/urdf_parser.h>

namespace visforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const UrdfFile& file, const std::string& what) {
  throw std::invalid_argument(file.name + ": " + what);
}

// urdfdom reports why a file does not parse through console_bridge, which prints to stderr; while a
// file is parsed its errors are kept instead, for the exception's message. The handler is global:
// one parse at a time.
class KeepErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

KDL::Frame to_kdl(const urdf::Pose& pose) {
  const auto& r = pose.rotation;
  const auto& p = pose.position;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w), KDL::Vector(p.x, p.y, p.z));
}

// The link's own inertia about its frame: URDF gives the tensor about the centre of mass in the
// inertial frame (origin xyz rpy in the link frame); KDL's Frame * RigidBodyInertia moves and turns
// it into the link frame.
KDL::RigidBodyInertia link_inertia(const urdf::Link& link) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& in = *link.inertial;
  const KDL::RotationalInertia about_com(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
  return to_kdl(in.origin) * KDL::RigidBodyInertia(in.mass, KDL::Vector::Zero(), about_com);
}

// The link's inertia with that of every link fixed to it (recursively), except the child `skip` (the
// chain's next link), all about the link's frame.
KDL::RigidBodyInertia lumped_inertia(const urdf::Link& link, const std::string& skip) {
  KDL::RigidBodyInertia total = link_inertia(link);
  for (const auto& joint : link.child_joints) {
    if (joint->type != urdf::Joint::FIXED || joint->child_link_name == skip) continue;
    for (const auto& child : link.child_links) {
      if (child->name == joint->child_link_name) {
        total = total + to_kdl(joint->parent_to_joint_origin_transform) * lumped_inertia(*child, "");
      }
    }
  }
  return total;
}

urdf::LinkConstSharedPtr find_link(const UrdfFile& file, const std::string& key, const std::string& name) {
  urdf::LinkConstSharedPtr link = file.model->getLink(name);
  if (!link) {
    std::vector<urdf::LinkSharedPtr> links;
    file.model->getLinks(links);
    std::vector<std::string> names;
    for (const auto& l : links) names.push_back(l->name);
    std::sort(names.begin(), names.end());
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    fail(file, key + " link '" + name + "' is not in the URDF (its links: " + list + ")");
  }
  return link;
}

// The segment of one joint of the chain, and its limits when it moves.
KDL::Segment segment_of(const UrdfFile& file, const urdf::Joint& joint, const urdf::Link& child,
                        const std::string& next_link) {
  const std::string name = "joint '" + joint.name + "' (" + joint_type_name(joint.type) + ", link '" +
                           joint.parent_link_name + "' to '" + joint.child_link_name + "')";
  if (joint.mimic) {
    fail(file, name + " mimics joint '" + joint.mimic->joint_name +
                   "': mimic joints are not supported (revolute, continuous, prismatic and fixed are)");
  }
  const KDL::Frame origin = to_kdl(joint.parent_to_joint_origin_transform);
  const KDL::RigidBodyInertia inertia = lumped_inertia(child, next_link);
  if (joint.type == urdf::Joint::FIXED) return KDL::Segment(child.name, KDL::Joint(joint.name, KDL::Joint::Fixed), origin, inertia);
  if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS &&
      joint.type != urdf::Joint::PRISMATIC) {
    fail(file, name + ": " + joint_type_name(joint.type) +
                   " joints are not supported (revolute, continuous, prismatic and fixed are)");
  }
  KDL::Vector axis(joint.axis.x, joint.axis.y, joint.axis.z);
  const double norm = axis.Norm();
  if (!(norm > 0) || !std::isfinite(norm)) fail(file, name + ": its axis has no direction");
  axis = axis / norm;
  // The child's frame is origin * (the motion along the axis given in the joint frame); KDL's joint
  // moves about (or along) the same axis expressed in the parent frame, through the origin's point.
  const KDL::Joint::JointType type = joint.type == urdf::Joint::PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
  return KDL::Segment(child.name, KDL::Joint(joint.name, origin.p, origin.M * axis, type), origin, inertia);
}

JointLimits limits_of(const urdf::Joint& joint) {
  JointLimits l{-kInf, kInf, kInf, kInf};
  if (joint.limits) {
    l.velocity = joint.limits->velocity;
    l.effort = joint.limits->effort;
    if (joint.type != urdf::Joint::CONTINUOUS) {
      l.lower = joint.limits->lower;
      l.upper = joint.limits->upper;
    }
  }
  return l;
}

}  // namespace

// A URDF of primitive shapes and meshes by reference is a few hundred kB at most.
constexpr std::uintmax_t kMaxUrdfBytes = std::uintmax_t{64} << 20;

UrdfFile read_urdf(const std::filesystem::path& path) {
  UrdfFile file{path.string(), nullptr};
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) fail(file, "cannot read the URDF file (missing or unreadable)");
  // Read whole below: a device or a pipe (/dev/zero) would never end, a huge file would fill memory.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(file, "is not a regular file");
  if (std::filesystem::file_size(path, ec) > kMaxUrdfBytes) {
    fail(file, "is larger than " + std::to_string(kMaxUrdfBytes >> 20) + " MiB, more than any arm's URDF");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) fail(file, "cannot read the URDF file");
  std::lock_guard<std::mutex> lock(parse_mutex());
  KeepErrors errors;
  console_bridge::useOutputHandler(&errors);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    fail(file, "urdfdom cannot parse it" + (errors.text().empty() ? std::string() : ": " + errors.text()));
  }
  file.model = model;
  return file;
}

UrdfChain urdf_chain(const UrdfFile& file, const std::string& base, const std::string& tip) {
  find_link(file, "base", base);
  urdf::LinkConstSharedPtr link = find_link(file, "tip", tip);
  // From tip up to base: each link's parent joint, collected in reverse.
  std::vector<urdf::LinkConstSharedPtr> path;
  while (link->name != base) {
    path.push_back(link);
    urdf::LinkConstSharedPtr parent = link->getParent();
    if (!parent) {
      fail(file, "base link '" + base + "' is not an ancestor of tip link '" + tip + "' (the path from '" + tip +
                     "' up to the root link '" + link->name + "' does not pass it)");
    }
    link = parent;
  }
  std::reverse(path.begin(), path.end());
  UrdfChain out;
  out.links.push_back(base);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const urdf::Joint& joint = *path[i]->parent_joint;
    const std::string next = i + 1 < path.size() ? path[i + 1]->name : std::string();
    out.chain.addSegment(segment_of(file, joint, *path[i], next));
    out.links.push_back(path[i]->name);
    if (joint.type != urdf::Joint::FIXED) {
      out.joint_names.push_back(joint.name);
      out.limits.push_back(limits_of(joint));
    }
  }
  return out;
}

UrdfChain urdf_frame_chain(const UrdfFile& file, const UrdfChain& chain, const std::string& key,
                           const std::string& name) {
  urdf::LinkConstSharedPtr link = find_link(file, key, name);
  // Up through fixed joints to the first link of the chain.
  while (std::find(chain.links.begin(), chain.links.end(), link->name) == chain.links.end()) {
    const urdf::LinkConstSharedPtr parent = link->getParent();
    if (!parent || link->parent_joint->type != urdf::Joint::FIXED) {
      const std::string why = parent ? "joint '" + link->parent_joint->name + "' (" +
                                           joint_type_name(link->parent_joint->type) + ") moves it off the chain"
                                     : "the root link '" + link->name + "' is reached first";
      fail(file, key + " link '" + name + "' is neither a link of the chain '" + chain.links.front() + "' .. '" +
                     chain.links.back() + "' nor fixed to one: " + why);
    }
    link = parent;
  }
  return urdf_chain(file, chain.links.front(), name);
}

}  // namespace visforce
