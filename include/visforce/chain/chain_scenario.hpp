#pragma once
// A scenario's loop on a planar chain: the wall, camera, target, disturbance, controller gains and
// output weights of a Scenario, with a URDF arm in place of its closed-form TwoLinkArm.
#include <optional>

#include "visforce/chain/chain_dissipation.hpp"
#include "visforce/chain/chain_loop.hpp"
#include "visforce/chain/chain_simulation.hpp"
#include "visforce/chain/planar_chain.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce {

/// The scenario's loop with `arm` as the plant's and the controller's arm, its controller told
/// `target_velocity` (the scenario's own: none). The joint gains, weights and initial state are
/// arm.urdf's (Scenario::urdf_arm, n entries) or, for a scenario of the closed-form arm, its two:
/// throws std::invalid_argument when `arm` has not as many joints.
ChainClosedLoop make_chain_loop(const Scenario& scenario, const PlanarChain& arm,
                                std::optional<TargetVelocity> target_velocity = std::nullopt);
/// The loop of a scenario whose arm is a URDF arm (arm.urdf), loaded from it.
ChainClosedLoop make_chain_loop(const Scenario& scenario, std::optional<TargetVelocity> target_velocity = std::nullopt);
/// The dissipation inequality's gains, weights and camera of a scenario whose arm is arm.urdf, for `loop`.
ChainDissipationModel chain_dissipation_model(const Scenario& scenario, TargetVelocity loop);
/// Its initial state, (q(0), q̇(0)) of the scenario.
ChainState chain_initial_state(const Scenario& scenario, const ChainClosedLoop& loop);
/// The scenario moved to its equilibrium at q(0), as at_equilibrium does for the two-link arm: q̇(0) =
/// 0, the wall's rest point placed so that the tool's F(0) = (F_dx, 0), the target so that the
/// camera's c_ey(0) = 0, a static target and no disturbance; so x = (ξ, s) = 0 at the start. For a
/// scenario whose arm is arm.urdf.
Scenario chain_at_equilibrium(const Scenario& scenario);
/// The run the scenario describes on the analytic plant: the sampled loop with `sensing` (its
/// torque limits arm.urdf's per-joint ones, or sensing.torque_limit for a scenario of the closed-form
/// arm), else the paper's continuous loop, from chain_initial_state(). `source` is used by the sampled
/// loop only (a rendered camera needs `sensing`).
ChainSimulationResult simulate(const Scenario& scenario, const ChainClosedLoop& loop, FrameSource* source = nullptr);

}  // namespace visforce
