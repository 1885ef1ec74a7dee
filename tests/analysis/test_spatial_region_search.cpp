// Theorem 2's certificate of the three-dimensional loop over a joint box (spatial_region_search.hpp):
// the multi-start search against seeded random sampling of the same box, a box around the Panda's
// wrist singularity where P(γ) ⪰ 0 must fail for every γ, determinism, and its validation.
#include "visforce/analysis/spatial_region_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "visforce/config.hpp"

#if VISFORCE_HAS_URDF
#include "spatial/spatial_fixtures.hpp"
#include "visforce/chain/chain_certificate.hpp"

namespace visforce {
namespace {

SpatialDissipationModel model(TargetVelocity loop) {
  const SpatialController c(WallTask(test::panda_urdf(), test::table()), test::gains(loop));
  Vector6d eps_s;
  eps_s << 1e-3, 1e-3, 1e-3, 0.1, 0.1, 0.1;
  return SpatialDissipationModel::from(c, {Eigen::VectorXd::Constant(7, 0.5), eps_s});
}

// ±0.15 rad about the ready pose: the neighbourhood the fixture's runs move in.
SpatialRegionSearchOptions box(double half_width = 0.15) {
  SpatialRegionSearchOptions o;
  o.lower = test::ready().array() - half_width;
  o.upper = test::ready().array() + half_width;
  o.starts = 8;
  o.evaluations_per_start = 150;
  return o;
}

TEST(SpatialRegionSearch, FindsNoHigherMinimumThanSeededRandomSamplingOfTheBox) {
  const WallTask task(test::panda_urdf(), test::table());
  for (const TargetVelocity loop : {TargetVelocity::known, TargetVelocity::unknown}) {
    const SpatialDissipationModel m = model(loop);
    // γ = 1: where P(γ) is indefinite over part of the box (the search and the sampling compete there).
    const SpatialRegionSearchResult r = search_spatial_region(m, task, 1.0, box());
    double sampled = INFINITY;
    for (const Eigen::VectorXd& q : box_samples(box().lower, box().upper, 400, 271)) {
      sampled = std::min(sampled, spatial_P_min_eigenvalue(m, task, q, 1.0));
    }
    // The search's minimum is one of its evaluations; it must beat (or equal) 400 random ones, which
    // it would not if its objective or its bounds were wrong.
    EXPECT_LE(r.min_eigenvalue, sampled) << to_string(loop);
    EXPECT_EQ(r.start_minima.size(), 8u);
    EXPECT_EQ(r.min_eigenvalue, *std::min_element(r.start_minima.begin(), r.start_minima.end()));
    EXPECT_NEAR(spatial_P_min_eigenvalue(m, task, r.worst_q, 1.0), r.min_eigenvalue, 0.0);
    for (Eigen::Index i = 0; i < 7; ++i) {
      EXPECT_GE(r.worst_q[i], box().lower[i]);
      EXPECT_LE(r.worst_q[i], box().upper[i]);
    }
    EXPECT_LE(r.evaluations, 8 * 150);
  }
}

TEST(SpatialRegionSearch, FindsAViolationThatOnlyASmallCornerOfTheBoxHas) {
  // At a γ too large to matter (1e6), P ⪰ 0 is Q − ½εᵀε ⪰ 0. With the other joints ±0.05 rad about
  // the ready pose and q4 ∈ [0, 0.6], it fails only where q4 is near 0 (measured: 41 of 1000 seeded
  // samples, the least −4.9e-8). Every start lies at q4 > 0.12; the search must descend to the
  // corner and go below the sampling's least value.
  const WallTask task(test::panda_urdf(), test::table());
  SpatialRegionSearchOptions o = box(0.05);
  o.lower[3] = 0.0;
  o.upper[3] = 0.6;
  const SpatialDissipationModel m = model(TargetVelocity::known);
  double sampled = INFINITY;
  int negative = 0;
  for (const Eigen::VectorXd& q : box_samples(o.lower, o.upper, 1000, 5)) {
    const double v = spatial_P_min_eigenvalue(m, task, q, 1e6);
    sampled = std::min(sampled, v);
    negative += v < 0;
  }
  ASSERT_LT(negative, 100);  // the violation is a small part of the box
  ASSERT_LT(sampled, 0.0);
  const SpatialRegionSearchResult r = search_spatial_region(m, task, 1e6, o);
  EXPECT_TRUE(r.found_violation());
  EXPECT_LE(r.min_eigenvalue, sampled);
  EXPECT_LT(r.worst_q[3], 0.05) << r.worst_q.transpose();
  for (const Eigen::VectorXd& start : box_samples(o.lower, o.upper, o.starts, o.seed)) EXPECT_GT(start[3], 0.1);
  EXPECT_GT(r.violating_starts, 0u);
}

TEST(SpatialRegionSearch, TheSameSeedGivesTheSameResult) {
  const WallTask task(test::panda_urdf(), test::table());
  const SpatialDissipationModel m = model(TargetVelocity::known);
  const SpatialRegionSearchResult a = search_spatial_region(m, task, 1.0, box());
  const SpatialRegionSearchResult b = search_spatial_region(m, task, 1.0, box());
  EXPECT_EQ(a.min_eigenvalue, b.min_eigenvalue);
  EXPECT_EQ(a.worst_q, b.worst_q);
  EXPECT_EQ(a.start_minima, b.start_minima);
}

TEST(SpatialRegionSearch, RefusesABadBoxOrGammaNamingTheRule) {
  const WallTask task(test::panda_urdf(), test::table());
  const SpatialDissipationModel m = model(TargetVelocity::known);
  SpatialRegionSearchOptions o = box();
  o.lower[2] = o.upper[2] + 1.0;
  try {
    search_spatial_region(m, task, 1.0, o);
    ADD_FAILURE() << "no refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lower <= upper"), std::string::npos) << e.what();
  }
  EXPECT_THROW(search_spatial_region(m, task, 0.0, box()), std::invalid_argument);
  o = box();
  o.starts = 0;
  EXPECT_THROW(search_spatial_region(m, task, 1.0, o), std::invalid_argument);
}

}  // namespace
}  // namespace visforce
#endif
