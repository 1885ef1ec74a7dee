#pragma once
// One reader per section of a scenario file. Each reads into a default-constructed Scenario: a key
// that is absent keeps the default of the option struct it belongs to, never one of the reader's.
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "io/section.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce::scenario_io {

/// name: letters, digits, '_', '.', '-' (it names the output folder); required (`has_base`: the
/// message says a base's name is not inherited).
void read_name(Section& top, std::string& name, bool has_base);
/// arm: the closed form's keys, or urdf and its links (read_urdf_arm); `directory` is the scenario
/// file's folder, for a relative urdf (none: the current folder's).
void read_arm(Section& top, Scenario& sc, const std::optional<std::filesystem::path>& directory);
/// arm.urdf given as `urdf`: the chain loaded and checked (planar, its links), into sc.urdf_arm.
void read_urdf_arm(Section& s, Scenario& sc, const std::filesystem::path& urdf,
                   const std::optional<std::filesystem::path>& directory);
/// arm.urdf's file (relative: to `directory`, else the current folder), base, tip, tool, camera and
/// gravity (a vector in Σ_w, or its magnitude along `down`, with `down_rule` for a negative one);
/// nullopt when one of them has a problem.
std::optional<RobotDescription> read_robot_description(Section& s, const std::filesystem::path& urdf,
                                                       const std::optional<std::filesystem::path>& directory,
                                                       const Eigen::Vector3d& down, const char* down_rule);
/// The robot layer's refusal `e` of the arm `r` as a problem of the key of arm it is about.
void report_urdf_problem(Section& s, const RobotDescription& r, const std::invalid_argument& e);
/// initial.q and dq of a URDF arm: q(0) where √det(J_y J_yᵀ) >= analysis.singular_det.
void read_urdf_initial(Section& s, Scenario& sc);
/// sensing.torque_limit of a URDF arm: one limit per joint (.inf: none), or `urdf`, the URDF's
/// effort limits (none where the URDF gives none); absent, no limit.
void read_urdf_torque_limit(Section& s, Scenario& sc);
/// analysis.region's joints and samples: a URDF arm's box of configurations certify samples (its
/// q1, q2 and n are refused); refused without arm.urdf.
void read_urdf_region(Section& s, Scenario& sc);
/// A key with one entry per joint of the URDF arm (its dof).
std::optional<Eigen::VectorXd> joint_list(Section& s, const std::string& key, const UrdfArm& arm, bool required,
                                          std::initializer_list<Rule> rules = {}, bool allow_infinity = false);
/// camera, with the rendered camera's keys (source, distortion, assumed_distortion).
void read_camera(Section& top, CameraParameters& c, VisionOptions& v);
void read_wall(Section& top, WallParameters& w);      // wall
/// simulation; after the wall, which the MuJoCo plant constrains.
void read_simulation(Section& top, Scenario& sc);
/// target and disturbance; after simulation: their default intervals span the duration.
/// What controller.observer is judged against, and where it is read into.
struct ObserverLoop {
  TargetVelocity target_velocity;
  ImageSource image;
  ObserverParameters& observer;
};
/// controller.observer: used by target_velocity: estimated alone; each number finite and > 0;
/// initial_acceleration_std only with the ca model, rate only without `sensing`: a key that would
/// change nothing is refused, as a misspelt one is; image: predicted needs estimated. `sampled` says
/// whether the scenario has a `sensing` section, which is read after this one: the caller asks the
/// tree. `spatial`: the three-dimensional loop's, which refuses depth and rate.
void read_observer(Section& controller, ObserverLoop loop, bool target_velocity_read, bool sampled, bool spatial);

void read_target(Section& top, Scenario& sc);
void read_disturbance(Section& top, Scenario& sc);
/// [t0, t1) at `interval` (0 <= t0 < t1); all of [0, duration] when absent.
void read_interval(Section& s, double duration, std::array<double, 2>& out);
/// controller, with its observer (`urdf`: the URDF arm's joint gains go there); before sensing, so it asks the tree whether `sensing` is there
/// (observer.rate is refused with it).
void read_controller(Section& top, ControllerParameters& c, UrdfArm* urdf);
/// analysis. Returns whether analysis.region.q2 was given: its default needs q(0), read later.
bool read_analysis(Section& top, Scenario& sc);
/// sensing; after simulation, whose duration bounds the number of frames and ticks.
void read_sensing(Section& top, Scenario& sc);
/// analysis.margins into sc.margins, only when given (`analysis` is the analysis section).
void read_margins(Section& analysis, Scenario& sc);
/// camera.source: rendered: the rules that need `sensing` (read before), and camera.image_size's
/// default, kDefaultRenderedImageSize. Nothing for the model camera.
void read_rendered_camera(Section& top, Scenario& sc);
/// The rendered camera's image sides [px]: MuJoCo's offscreen buffer is that size.
inline constexpr double kMinRenderedImageSide = 16, kMaxRenderedImageSide = 4096;
/// initial; after analysis, whose singular_det bounds |det J_p| at q(0).
void read_initial(Section& top, Scenario& sc);

/// The problems of `o` (SimulationOptions' own rules) among `fields`, each under the key of `s`
/// of the same name.
void report_option_problems(Section& s, const SimulationOptions& o, std::initializer_list<const char*> fields);

}  // namespace visforce::scenario_io
