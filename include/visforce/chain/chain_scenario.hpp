#pragma once
// A scenario's loop on a planar chain: the wall, camera, target, disturbance, controller gains and
// output weights of a Scenario, with a URDF arm in place of its closed-form TwoLinkArm.
#include "visforce/chain/chain_loop.hpp"
#include "visforce/chain/planar_chain.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce {

/// The scenario's loop with `arm` as the plant's and the controller's arm (the scenario's `arm`
/// section is not used). Its joint-space gains and weights have two entries: throws
/// std::invalid_argument when `arm` has another number of joints.
ChainClosedLoop make_chain_loop(const Scenario& scenario, const PlanarChain& arm);
/// Its initial state, (q(0), q̇(0)) of the scenario.
ChainState chain_initial_state(const Scenario& scenario, const ChainClosedLoop& loop);

}  // namespace visforce
