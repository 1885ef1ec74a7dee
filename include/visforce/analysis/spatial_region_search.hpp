#pragma once
// Theorem 2's certificate of the three-dimensional loop over a box of joint space
// (docs/three-d.md): in seven dimensions a grid is out of reach, so a seeded multi-start search
// minimises λ_min(P(q; γ)) over the box (NLopt's Subplex from each start). A negative minimum is a
// configuration where P(γ) ⪰ 0 fails; none found says only that the search did not find one.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "visforce/config.hpp"

#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_dissipation.hpp"
#include "visforce/spatial/wall_task.hpp"

namespace visforce {

struct SpatialRegionSearchOptions {
  Eigen::VectorXd lower, upper;     ///< the joint box [rad or m], one entry per joint
  std::size_t starts = 32;          ///< seeded uniform starts in the box
  int evaluations_per_start = 300;  ///< Subplex's budget from each
  std::uint64_t seed = 27;
};

struct SpatialRegionSearchResult {
  double gamma = 0;                 ///< the γ of P(γ) searched
  double min_eigenvalue = 0;        ///< the least λ_min(P(q; γ)) evaluated
  Eigen::VectorXd worst_q;          ///< where
  std::vector<double> start_minima; ///< each start's least value, in the starts' order
  std::size_t violating_starts = 0; ///< starts whose least value is < 0
  int evaluations = 0;
  /// P(γ) ⪰ 0 fails somewhere in the box: at worst_q.
  bool found_violation() const { return min_eigenvalue < 0; }
};

/// λ_min(P(q; γ)) at q: the task's J_y and J_t,v and the model's M(q) there.
double spatial_P_min_eigenvalue(const SpatialDissipationModel& m, const WallTask& task, const Eigen::VectorXd& q,
                                double gamma);

/// Throws std::invalid_argument naming the option when the box has not n entries, is not finite
/// or has lower > upper, when γ is not > 0, or when starts or evaluations_per_start is 0. γ = +∞
/// searches λ_min(Q − ½εᵀε): whether some γ holds at every q of the box.
SpatialRegionSearchResult search_spatial_region(const SpatialDissipationModel& m, const WallTask& task, double gamma,
                                                const SpatialRegionSearchOptions& options);

}  // namespace visforce
#endif
