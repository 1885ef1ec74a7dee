#pragma once
// Parts of a resolved scenario's tree that the planar and the three-dimensional scenarios share.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "visforce/core/target.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/sim/analysis_settings.hpp"
#include "visforce/sim/mujoco_options.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce::scenario_io {

/// target: motion, position and the motion's own keys (not the appearance).
nlohmann::ordered_json target_motion_json(const TargetMotion& motion);
/// simulation: every key, in the file format's order.
nlohmann::ordered_json simulation_json(const SimulationOptions& options, SimulationPlant plant, const MujocoOptions& mujoco);

/// analysis.margins.
nlohmann::ordered_json margins_options_json(const MarginsOptions& margins);
/// The resolved `sensing` section, torque_limit one entry per joint (the two-link arm's pair).
/// controller.observer as the dump writes it; `with_rate` for the continuous loop's frames.
nlohmann::ordered_json observer_json(const ObserverParameters& observer, bool with_rate);
nlohmann::ordered_json sensing_json(const SensingOptions& sensing, const Eigen::VectorXd& torque_limit);

}  // namespace visforce::scenario_io
