#pragma once
// The margins tests' runs off the equilibrium and helpers (test_margins.cpp, test_margins_estimated.cpp,
// test_chain_margins.cpp).
#include "visforce/analysis/margins.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace visforce::test {

/// The scenario with its target at rest at p_wo* and started off x* by δq1.
inline Scenario perturbed(const Scenario& base, double latency, double dq1, double duration) {
  Scenario sc = base;
  const Equilibrium e = equilibrium(base);
  sc.plant.target = TargetMotion{};
  sc.plant.target.position = e.p_wo;
  sc.controller.target = sc.plant.target;
  sc.q0 = e.q + Vec2(dq1, 0.0);
  sc.dq0 = Vec2::Zero();
  sc.simulation.duration = duration;
  sc.sensing->camera.latency = latency;
  return sc;
}

/// The energy of |q − q*|² over the window (t − window, t]. Over whole periods of the sampling
/// pattern and many turns of the dominant complex pair it grows as ρ^(2t/P): the pattern's shape
/// within a period and the pair's phase average out, which a maximum over the window does not do
/// (that ripples by a few per cent between windows).
inline double energy(const SimulationResult& r, const Vec2& q_star, double t, double window) {
  double e = 0;
  for (const LoopSample& s : r.samples) {
    if (s.t > t - window + 1e-9 && s.t <= t + 1e-9) e += (s.q - q_star).squaredNorm();
  }
  return e;
}

/// The largest |entry| of a matrix.
inline double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

}  // namespace visforce::test
