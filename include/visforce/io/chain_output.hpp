#pragma once
// What a run of a URDF arm (arm.urdf, the chain layer) writes: trajectory.csv with one column per
// joint where the two-link arm has two, and summary.json. Built with VISFORCE_WITH_URDF.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/config.hpp"
#include "visforce/sim/scenario.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_certify.hpp"
#include "visforce/chain/chain_loop.hpp"
#include "visforce/chain/chain_simulation.hpp"

namespace visforce {

/// The columns of a chain's trajectory.csv for n joints, in order: t, q1..qn, dq1..dqn, x, y (the
/// tool), theta, xo, yo, Fx, Fy, fx, fy, cx, cy, s1, s2, xi1..xin, ud1..udn, tau1..taun, V, uv, z, then
/// xc, yc (the camera). For n = 2 the first 27 are the two-link trajectory.csv's (kTrajectoryHeader),
/// with x, y the tool's. A sampled run (`sampled`) adds s1_used, s2_used, frame_age, and an estimated
/// one xo_hat, yo_hat, vxo_hat, vyo_hat, as the two-link arm's (kSampledTrajectoryColumns,
/// kObserverTrajectoryColumns).
std::vector<std::string> chain_trajectory_columns(int n, bool sampled = false, bool estimated = false);
/// One sample's row of that table as numbers, into `row` (resized to its columns): the values the
/// text prints, −0 as +0. The one table of the columns, which the text and Python's arrays both read.
void chain_trajectory_row(const ChainSample& sample, std::vector<double>& row, bool sampled = false,
                          bool estimated = false);
/// trajectory.csv of a chain run: the header, then one row per sample, numbers with 17 significant
/// digits (−0 as 0); with the sampled columns when the run had `sensing`, the observer's when it was
/// the estimated loop.
std::string chain_trajectory_csv(const ChainSimulationResult& result, int n);
/// summary.json of a chain run: the two-link summary's figures (status, final state, extrema, V,
/// the supply and Lemma 1's residual, the L2 energies, counts, events, the resolved scenario), with
/// per-joint lists, `min_manipulability` (√det(J_y J_yᵀ)) for min_abs_det_J, and `arm` (urdf, dof,
/// joints), and `sensing` and `observer` as the two-link summary's when the run had them.
nlohmann::ordered_json chain_run_summary(const Scenario& scenario, const ChainClosedLoop& loop,
                                         const ChainSimulationResult& result);

/// certificate.json of a URDF arm's `visforce certify`: the two-link certificate's fields for each
/// loop (min_manipulability_* for min_abs_det_J_*, configurations as lists of n), the joint-limit
/// sample it scanned, and `not_covered`: what the two-link certificate has that this does not yet.
nlohmann::ordered_json chain_certificate_json(const ChainCertificate& certificate);
/// A short table a person reads at a glance, with the verdict's line.
std::string chain_certificate_table(const ChainCertificate& certificate);

}  // namespace visforce
#endif
