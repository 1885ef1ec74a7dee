#include "visforce/analysis/spatial_region_search.hpp"

#if VISFORCE_HAS_URDF
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <nlopt.hpp>

#include "core/format.hpp"
#include "visforce/chain/chain_certificate.hpp"
#include "visforce/core/l2_gain.hpp"

namespace visforce {
namespace {

// The objective NLopt calls, and the least value any call saw.
struct RegionObjective {
  const SpatialDissipationModel& m;
  const WallTask& task;
  double gamma;
  WallTaskData data;
  RobotData robot;
  Eigen::VectorXd q;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_q;

  double operator()(const std::vector<double>& x) {
    for (std::size_t i = 0; i < x.size(); ++i) q[static_cast<Eigen::Index>(i)] = x[i];
    task.evaluate(q, Eigen::VectorXd::Zero(q.size()), task.parameters().target_plane.point, data);
    const Eigen::MatrixXd& M = task.model().mass_matrix(q, robot);
    const double v = smallest_eigenvalue(spatial_theorem2_P(m, data.J_y, data.J_tool.topRows<3>(), M, gamma));
    ++evaluations;
    if (v < best) {
      best = v;
      best_q = q;
    }
    return v;
  }
};

double call(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  return (*static_cast<RegionObjective*>(data))(x);
}

}  // namespace

double spatial_P_min_eigenvalue(const SpatialDissipationModel& m, const WallTask& task, const Eigen::VectorXd& q,
                                double gamma) {
  RegionObjective f{m, task, gamma, task.make_data(), task.model().make_data(), Eigen::VectorXd::Zero(task.dof()), 0,
                    std::numeric_limits<double>::infinity(), Eigen::VectorXd()};
  return f(std::vector<double>(q.begin(), q.end()));
}

SpatialRegionSearchResult search_spatial_region(const SpatialDissipationModel& m, const WallTask& task, double gamma,
                                                const SpatialRegionSearchOptions& o) {
  const int n = task.dof();
  if (o.lower.size() != n || o.upper.size() != n) {
    throw std::invalid_argument("the region's box: lower and upper must have one entry per joint (" + std::to_string(n) + ")");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(std::isfinite(o.lower[i]) && std::isfinite(o.upper[i]) && o.lower[i] <= o.upper[i])) {
      throw std::invalid_argument("the region's box, joint " + std::to_string(i + 1) + " = [" + format_shortest(o.lower[i]) +
                                  ", " + format_shortest(o.upper[i]) + "]: must be finite with lower <= upper");
    }
  }
  if (!(gamma > 0)) throw std::invalid_argument("gamma = " + format_shortest(gamma) + ": must be > 0");
  if (o.starts == 0) throw std::invalid_argument("starts = 0: must be at least 1");
  if (o.evaluations_per_start <= 0) {
    throw std::invalid_argument("evaluations_per_start = " + std::to_string(o.evaluations_per_start) + ": must be at least 1");
  }

  RegionObjective f{m, task, gamma, task.make_data(), task.model().make_data(), Eigen::VectorXd::Zero(n), 0,
                    std::numeric_limits<double>::infinity(), Eigen::VectorXd()};
  SpatialRegionSearchResult r;
  r.gamma = gamma;
  const std::vector<double> lo(o.lower.begin(), o.lower.end()), hi(o.upper.begin(), o.upper.end());
  for (const Eigen::VectorXd& start : box_samples(o.lower, o.upper, o.starts, o.seed)) {
    std::vector<double> x(start.begin(), start.end());
    const double before = f.best;
    f.best = std::numeric_limits<double>::infinity();
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(call, &f);
    opt.set_maxeval(o.evaluations_per_start);
    opt.set_xtol_rel(1e-8);
    double value = 0;
    try {
      opt.optimize(x, value);
    } catch (const std::runtime_error&) {
      // nlopt::roundoff_limited and NLopt's failures: the least value evaluated is kept below.
    }
    r.start_minima.push_back(f.best);
    if (f.best < 0) ++r.violating_starts;
    if (f.best < before) {
      r.worst_q = f.best_q;
    } else {
      f.best = before;
    }
  }
  r.min_eigenvalue = f.best;
  r.evaluations = f.evaluations;
  return r;
}

}  // namespace visforce
#endif
