#pragma once
// Which plant a scenario runs on, and the MuJoCo plant's own settings. No MuJoCo header is needed
// here: the scenario format knows these keys whether or not a run uses MuJoCo.
#include <array>

#include "visforce/core/enum_names.hpp"

namespace visforce {

/// `simulation.plant`: visforce's closed-form arm and wall (analytic), or the same arm and wall
/// built as a MuJoCo model and simulated by MuJoCo, with a real unilateral contact (mujoco).
enum class SimulationPlant { analytic, mujoco };

/// `simulation.mujoco_integrator`: MuJoCo's semi-implicit Euler, or its fixed-step RK4.
enum class MujocoIntegrator { euler, rk4 };

/// `simulation.mujoco_timestep` and `simulation.mujoco_integrator`. Without `sensing` the controller
/// runs once per MuJoCo step (its torque is held over the step), so the time step is also the
/// control period; with it, once per sensing.control_rate period, a whole number of steps.
/// The defaults are justified in docs/mujoco-plant.md.
struct MujocoOptions {
  double timestep = 1e-4;  ///< [s]
  MujocoIntegrator integrator = MujocoIntegrator::euler;
};

/// `simulation.plant` and `simulation.mujoco_integrator`.
inline constexpr std::array<EnumName<SimulationPlant>, 2> kSimulationPlantNames{{
    {SimulationPlant::analytic, "analytic"}, {SimulationPlant::mujoco, "mujoco"}}};
constexpr const auto& enum_names(SimulationPlant) { return kSimulationPlantNames; }
inline constexpr std::array<EnumName<MujocoIntegrator>, 2> kMujocoIntegratorNames{{
    {MujocoIntegrator::euler, "euler"}, {MujocoIntegrator::rk4, "rk4"}}};
constexpr const auto& enum_names(MujocoIntegrator) { return kMujocoIntegratorNames; }

}  // namespace visforce
