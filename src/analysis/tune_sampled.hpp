#pragma once
// What `tune` asks of the sampled loop: the surrogate of the delay margin that NLopt sees, and the
// trade-off between γ and the exact margin over the points the search evaluated.
#include <vector>

#include "visforce/analysis/tune.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/analysis/chain_margins.hpp"
#endif

namespace visforce::tune_detail {

/// The largest ln ρ over latencies in [0, target] a quarter frame apart and the scenario's own
/// latency: below 0 the loop is stable on that grid. Smooth where one latency stays the worst,
/// unlike the exact margin, which jumps from crossing to crossing.
double worst_log_rho(const SampledLinearisation& lin, const SensingOptions& sensing, double target_latency);
#if VISFORCE_HAS_URDF
double worst_log_rho(const ChainSampledLinearisation& lin, const SensingOptions& sensing, double target_latency);
#endif

/// The margin as a length for ordering: its value, 0 when unstable without latency, max_latency
/// when stable up to it.
double margin_length(const Margin& m, double max_latency);

/// Indices of the points no other point beats in both a (lower) and b (lower), by increasing a,
/// thinned evenly to at most `at_most`.
std::vector<std::size_t> pareto(const std::vector<double>& a, const std::vector<double>& b, std::size_t at_most);

/// Marks each point's `frontier` (no other with a lower or equal γ and a longer margin) and sorts by γ.
void mark_frontier(std::vector<TunePoint>& points, double max_latency);

}  // namespace visforce::tune_detail
