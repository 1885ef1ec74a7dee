#pragma once
// A scenario: one closed-loop experiment as plain data (the plant, the controller, the initial
// state, how to simulate it and what to certify). io/scenario_file.hpp reads and writes it.
#include <optional>
#include <string>

#include "visforce/sim/analysis_settings.hpp"
#include "visforce/sim/closed_loop.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/sim/mujoco_options.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/sim/simulation.hpp"
#include "visforce/sim/vision_options.hpp"

namespace visforce {

/// A fully resolved scenario: every default filled in.
struct Scenario {
  std::string name;
  PlantParameters plant;
  ControllerParameters controller;  ///< the controller's own model is a copy of the plant's
  Vec2 q0{0.0, 0.0};
  Vec2 dq0{0.0, 0.0};
  SimulationOptions simulation;
  OutputWeights weights;
  std::optional<double> gamma;  ///< γ of Theorem 2, when the scenario states one
  bool has_disturbance = false;
  JointRegion region;          ///< analysis.region: where `certify` checks Theorem 2
  WorstCaseOptions worst_case; ///< analysis.worst_case: the family of the lower-bound search
  SimulationPlant plant_kind = SimulationPlant::analytic;  ///< simulation.plant
  MujocoOptions mujoco;        ///< simulation.mujoco_*: used when plant_kind is mujoco
  std::optional<SensingOptions> sensing;  ///< absent: the paper's continuous loop
  VisionOptions vision;  ///< camera.source and the rendered camera's settings (sampled loops only)
  std::optional<MarginsOptions> margins;  ///< analysis.margins, when the file gives it (else defaults)
  std::optional<double> rho_max;  ///< analysis.rho_max, when the file gives it (else kDefaultRhoMax)
};

/// The simulation a scenario describes, ready to run.
ClosedLoop make_closed_loop(const Scenario& scenario);
LoopState initial_state(const Scenario& scenario);

}  // namespace visforce
