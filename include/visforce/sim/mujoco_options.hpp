#pragma once
// Which plant a scenario runs on, and the MuJoCo plant's own settings. No MuJoCo header is needed
// here: the scenario format knows these keys whether or not a run uses MuJoCo.

namespace visforce {

/// `simulation.plant`: visforce's closed-form arm and wall (analytic), or the same arm and wall
/// built as a MuJoCo model and simulated by MuJoCo, with a real unilateral contact (mujoco).
enum class SimulationPlant { analytic, mujoco };

/// `simulation.mujoco_integrator`: MuJoCo's semi-implicit Euler, or its fixed-step RK4.
enum class MujocoIntegrator { euler, rk4 };

/// `simulation.mujoco_timestep` and `simulation.mujoco_integrator`. The controller runs once per
/// MuJoCo step (its torque is held over the step), so the time step is also the control period.
/// The defaults are justified in docs/mujoco-plant.md.
struct MujocoOptions {
  double timestep = 1e-4;  ///< [s]
  MujocoIntegrator integrator = MujocoIntegrator::euler;
};

inline const char* to_string(SimulationPlant k) { return k == SimulationPlant::mujoco ? "mujoco" : "analytic"; }
inline const char* to_string(MujocoIntegrator i) { return i == MujocoIntegrator::rk4 ? "rk4" : "euler"; }

}  // namespace visforce
