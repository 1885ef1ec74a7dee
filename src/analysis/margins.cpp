// The margins of the sampled loop: the latencies and the control rate at which ρ(Φ) reaches 1, and
// the map of ρ over camera rates and latencies.
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <utility>

#include <tbb/parallel_for.h>

#include "analysis/progress_counter.hpp"
#include "core/format.hpp"
#include "core/tsan.hpp"
#include "visforce/analysis/chain_margins.hpp"
#include "visforce/analysis/margins.hpp"
#include "visforce/analysis/spatial_margins.hpp"

namespace visforce {
namespace {

template <class Lin>
bool stable(const Lin& lin, const SensingOptions& s) {
  return monodromy(lin, s).rho < 1.0;
}

// Every crossing t_k − t_j in [0, max_latency]: where some frame's arrival meets a tick, so that the
// frame in use changes just above it. Within one period of ticks, every frame j <= its tick.
std::vector<double> crossings(const SensingOptions& s, double max_latency) {
  const SamplingPeriod p = sampling_period(s);
  std::vector<double> out;
  for (std::uint64_t k = 0; k < p.ticks; ++k) {
    const double tk = static_cast<double>(k) / s.control_rate;
    for (long j = static_cast<long>(std::floor(tk * s.camera.rate + 1e-9));; --j) {
      const double d = tk - static_cast<double>(j) / s.camera.rate;
      if (d > max_latency + kScheduleTolerance) break;
      if (d >= -kScheduleTolerance) out.push_back(std::max(0.0, d));
    }
  }
  std::sort(out.begin(), out.end());
  // Crossings closer than the schedule's tolerance are one.
  std::vector<double> distinct;
  for (const double d : out) {
    if (distinct.empty() || d - distinct.back() > kScheduleTolerance) distinct.push_back(d);
  }
  return distinct;
}

template <class Lin>
Margin camera_delay_margin_of(const Lin& lin, const SensingOptions& sensing, double max_latency) {
  SensingOptions s = sensing;
  // ρ is constant on each (L_{i−1}, L_i]: evaluated at L_i, which belongs to that interval.
  std::optional<double> last_stable;
  for (const double L : crossings(sensing, max_latency)) {
    s.camera.latency = L;
    if (!stable(lin, s)) {
      if (!last_stable) return {std::nullopt, "unstable without camera latency"};
      return {last_stable, ""};
    }
    last_stable = L;
  }
  return {std::nullopt, "stable for every camera latency up to " + format_short(max_latency) + " s"};
}

template <class Lin>
Margin force_delay_margin_of(const Lin& lin, const SensingOptions& sensing, double max_latency) {
  SensingOptions s = sensing;
  const double period = 1.0 / sensing.control_rate;
  std::optional<double> last_stable;
  for (std::uint64_t k = 0; static_cast<double>(k) * period <= max_latency + kScheduleTolerance; ++k) {
    s.force_sensor.latency = static_cast<double>(k) * period;
    if (!stable(lin, s)) {
      if (!last_stable) return {std::nullopt, "unstable without force sensor latency"};
      return {last_stable, ""};
    }
    last_stable = s.force_sensor.latency;
  }
  return {std::nullopt, "stable for every force sensor latency up to " + format_short(max_latency) + " s"};
}

template <class Lin>
Margin control_rate_margin_of(const Lin& lin, const SensingOptions& sensing, std::vector<double> rates) {
  std::sort(rates.begin(), rates.end(), std::greater<>());
  std::optional<double> lowest;
  std::string reason = "no control rate given";
  for (const double r : rates) {
    SensingOptions s = sensing;
    s.control_rate = r;
    // The force sensor's latency in the scenario's own periods must stay a whole number of them.
    if (!sensing_problems(s).empty()) {
      reason = "the force sensor's latency is not a whole number of periods at " + format_short(r) + " Hz";
      break;
    }
    try {
      if (!stable(lin, s)) {
        reason = lowest ? "" : "unstable at the highest control rate, " + format_short(r) + " Hz";
        break;
      }
    } catch (const std::invalid_argument& e) {
      reason = e.what();
      break;
    }
    lowest = r;
  }
  if (lowest) return {lowest, ""};
  return {std::nullopt, reason};
}

template <class Lin>
MarginsMap margins_map_of(const Lin& lin, const SensingOptions& sensing, const MarginsOptions& o,
                          const ProgressCallback& progress) {
  MarginsMap map;
  // Log-spaced rates rounded to whole Hz, so that each has a period with a 1 kHz-like controller.
  std::set<double> rates;
  for (int i = 0; i < o.n_rates; ++i) {
    const double f = o.n_rates == 1 ? 0.0 : static_cast<double>(i) / (o.n_rates - 1);
    rates.insert(std::round(o.rates[0] * std::pow(o.rates[1] / o.rates[0], f)));
  }
  map.rates.assign(rates.begin(), rates.end());
  for (int i = 0; i < o.n_latencies; ++i) map.latencies.push_back(JointRegion::lerp(o.latencies, i, o.n_latencies));
  const std::size_t nl = map.latencies.size();
  map.rho.assign(map.rates.size() * nl, std::nan(""));
  analysis_detail::ProgressCounter counter(progress, map.rho.size());
  const auto cell = [&](std::size_t i) {
    SensingOptions s = sensing;
    s.camera.rate = map.rates[i / nl];
    s.camera.latency = map.latencies[i % nl];
    try {
      map.rho[i] = monodromy(lin, s).rho;
    } catch (const std::invalid_argument&) {
      // No common period: the cell stays NaN (written empty).
    }
    counter.tick();
  };
  detail::tsan_ordered_loop(cell, [&](const auto& task) { tbb::parallel_for(std::size_t{0}, map.rho.size(), task); });
  return map;
}

}  // namespace

Margin camera_delay_margin(const SampledLinearisation& lin, const SensingOptions& sensing, double max_latency) {
  return camera_delay_margin_of(lin, sensing, max_latency);
}
Margin force_delay_margin(const SampledLinearisation& lin, const SensingOptions& sensing, double max_latency) {
  return force_delay_margin_of(lin, sensing, max_latency);
}
Margin control_rate_margin(const SampledLinearisation& lin, const SensingOptions& sensing, std::vector<double> rates) {
  return control_rate_margin_of(lin, sensing, std::move(rates));
}
MarginsMap margins_map(const SampledLinearisation& lin, const SensingOptions& sensing, const MarginsOptions& o,
                       const ProgressCallback& progress) {
  return margins_map_of(lin, sensing, o, progress);
}

#if VISFORCE_HAS_URDF
Margin camera_delay_margin(const ChainSampledLinearisation& lin, const SensingOptions& sensing, double max_latency) {
  return camera_delay_margin_of(lin, sensing, max_latency);
}
Margin force_delay_margin(const ChainSampledLinearisation& lin, const SensingOptions& sensing, double max_latency) {
  return force_delay_margin_of(lin, sensing, max_latency);
}
Margin control_rate_margin(const ChainSampledLinearisation& lin, const SensingOptions& sensing, std::vector<double> rates) {
  return control_rate_margin_of(lin, sensing, std::move(rates));
}
MarginsMap margins_map(const ChainSampledLinearisation& lin, const SensingOptions& sensing, const MarginsOptions& o,
                       const ProgressCallback& progress) {
  return margins_map_of(lin, sensing, o, progress);
}

Margin camera_delay_margin(const SpatialSampledLinearisation& lin, const SensingOptions& sensing, double max_latency) {
  return camera_delay_margin_of(lin, sensing, max_latency);
}
Margin force_delay_margin(const SpatialSampledLinearisation& lin, const SensingOptions& sensing, double max_latency) {
  return force_delay_margin_of(lin, sensing, max_latency);
}
Margin control_rate_margin(const SpatialSampledLinearisation& lin, const SensingOptions& sensing, std::vector<double> rates) {
  return control_rate_margin_of(lin, sensing, std::move(rates));
}
MarginsMap margins_map(const SpatialSampledLinearisation& lin, const SensingOptions& sensing, const MarginsOptions& o,
                       const ProgressCallback& progress) {
  return margins_map_of(lin, sensing, o, progress);
}
#endif

namespace {

template <class Sc>
void check_margins_scenario(const Sc& sc) {
  if (!sc.sensing) {
    throw std::invalid_argument("sensing: missing: the margins are those of the sampled loop (add a sensing section)");
  }
  if (sc.plant_kind != SimulationPlant::analytic) {
    throw std::invalid_argument(std::string("simulation.plant = ") + to_string(sc.plant_kind) +
                                ": the margins are of the analytic model's linearisation (use the analytic plant)");
  }
}

template <class Sc, class Lin>
BasicMarginsReport<Lin> report_of(const Sc& sc, Lin lin, std::vector<std::complex<double>> continuous,
                                  const ProgressCallback& progress) {
  const MarginsOptions o = sc.margins.value_or(MarginsOptions{});
  BasicMarginsReport<Lin> r;
  r.linearisation = std::move(lin);
  r.at_operating_point = monodromy(r.linearisation, *sc.sensing);
  r.continuous = std::move(continuous);
  r.camera = camera_delay_margin(r.linearisation, *sc.sensing, o.max_latency);
  r.force_sensor = force_delay_margin(r.linearisation, *sc.sensing, o.max_latency);
  r.control_rate = control_rate_margin(r.linearisation, *sc.sensing, o.control_rates);
  r.map = margins_map(r.linearisation, *sc.sensing, o, progress);
  return r;
}

}  // namespace

MarginsReport margins(const Scenario& sc, const ProgressCallback& progress) {
  check_margins_scenario(sc);
  SampledLinearisation lin = linearise_sampled_loop(sc);
  return report_of(sc, std::move(lin), continuous_eigenvalues(sc), progress);
}

#if VISFORCE_HAS_URDF
ChainMarginsReport chain_margins(const Scenario& sc, const ProgressCallback& progress) {
  check_margins_scenario(sc);
  ChainSampledLinearisation lin = linearise_chain_sampled_loop(sc);
  return report_of(sc, std::move(lin), chain_continuous_eigenvalues(sc), progress);
}

SpatialMarginsReport spatial_margins(const SpatialScenario& sc, const ProgressCallback& progress) {
  check_margins_scenario(sc);
  // The linearisation has no observer states: the estimated loop's margins would be another loop's.
  if (sc.controller.target_velocity == TargetVelocity::estimated) {
    throw std::invalid_argument(
        "controller.target_velocity = estimated: the three-dimensional margins are of the known and unknown loops "
        "(the linearisation does not hold the observer's states yet)");
  }
  SpatialSampledLinearisation lin = linearise_spatial_sampled_loop(sc);
  return report_of(sc, std::move(lin), spatial_continuous_eigenvalues(sc), progress);
}
#endif

}  // namespace visforce
