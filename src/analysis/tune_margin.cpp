// The sampled loop's side of `tune`: the delay margin's surrogate, the trade-off and tradeoff.csv.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "analysis/tune_sampled.hpp"
#include "core/format.hpp"

namespace visforce::tune_detail {

namespace {

template <class Linearisation>
double worst_log_rho_of(const Linearisation& lin, const SensingOptions& sensing, double target_latency) {
  SensingOptions s = sensing;
  // ρ is constant between crossings, which at 1 kHz / 30 Hz lie 1/3 ms apart: a quarter frame is
  // coarser, so a narrow unstable interval can slip through; the exact margin of the result is
  // computed afterwards and reported instead.
  const int n = std::max(1, static_cast<int>(std::ceil(4.0 * target_latency * sensing.camera.rate)));
  double worst = std::log(monodromy(lin, s).rho);
  for (int i = 0; i <= n; ++i) {
    s.camera.latency = target_latency * i / n;
    worst = std::max(worst, std::log(monodromy(lin, s).rho));
  }
  // A loop far beyond instability tells the search nothing more; the bound keeps the objective finite.
  return std::min(worst, 50.0);
}

}  // namespace

double worst_log_rho(const SampledLinearisation& lin, const SensingOptions& sensing, double target_latency) {
  return worst_log_rho_of(lin, sensing, target_latency);
}

#if VISFORCE_HAS_URDF
double worst_log_rho(const ChainSampledLinearisation& lin, const SensingOptions& sensing, double target_latency) {
  return worst_log_rho_of(lin, sensing, target_latency);
}
#endif

double margin_length(const Margin& m, double max_latency) {
  if (m.value) return *m.value;
  return m.reason.rfind("unstable", 0) == 0 ? 0.0 : max_latency;
}

std::vector<std::size_t> pareto(const std::vector<double>& a, const std::vector<double>& b, std::size_t at_most) {
  std::vector<std::size_t> order(a.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return a[i] < a[j] || (a[i] == a[j] && b[i] < b[j]); });
  std::vector<std::size_t> front;
  double best = INFINITY;
  for (const std::size_t i : order) {
    if (b[i] < best) {
      front.push_back(i);
      best = b[i];
    }
  }
  if (front.size() <= at_most || at_most < 2) return front;
  std::vector<std::size_t> thin;
  for (std::size_t k = 0; k < at_most; ++k) thin.push_back(front[k * (front.size() - 1) / (at_most - 1)]);
  thin.erase(std::unique(thin.begin(), thin.end()), thin.end());
  return thin;
}

void mark_frontier(std::vector<TunePoint>& points, double max_latency) {
  std::sort(points.begin(), points.end(), [](const TunePoint& p, const TunePoint& q) { return p.gamma < q.gamma; });
  for (TunePoint& p : points) {
    const double m = margin_length(p.delay_margin, max_latency);
    p.frontier = std::none_of(points.begin(), points.end(), [&](const TunePoint& q) {
      return &q != &p && q.gamma <= p.gamma && margin_length(q.delay_margin, max_latency) > m;
    });
  }
}

}  // namespace visforce::tune_detail

namespace visforce {

std::string tradeoff_csv(const TuneResult& r) {
  const Eigen::Index n = r.K_xi.size();
  std::string out;
  for (const char* gain : {"K_xi", "K_p"}) {
    for (Eigen::Index i = 1; i <= n; ++i) out += gain + std::to_string(i) + ",";
  }
  out += "K_Fc1,K_Fc2,gamma,rho,delay_margin,frontier\n";
  for (const TunePoint& p : r.tradeoff) {
    for (const Eigen::VectorXd* gain : {&p.K_xi, &p.K_p}) {
      for (const double v : *gain) out += format_shortest(v) + ",";
    }
    for (const double v : {p.K_Fc[0], p.K_Fc[1], p.gamma, p.rho}) out += format_shortest(v) + ",";
    out += (p.delay_margin.value ? format_shortest(*p.delay_margin.value) : std::string()) + "," +
           (p.frontier ? "1" : "0") + "\n";
  }
  return out;
}

}  // namespace visforce
