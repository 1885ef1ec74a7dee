// analysis: the output weights and γ of Theorem 2, the region `certify` checks and the family of
// the worst-case search.
#include <cmath>
#include <string>

#include "io/scenario_sections.hpp"

namespace visforce::scenario_io {
namespace {

// A range [lo, hi] with lo <= hi at `key`.
void read_range(Section& s, const std::string& key, std::array<double, 2>& out, bool positive_lo) {
  if (auto v = s.pair(key)) {
    if ((*v)[0] > (*v)[1]) {
      s.problem(key, show_pair(*v), "is empty: must satisfy lo <= hi");
    } else if (positive_lo && !((*v)[0] > 0)) {
      s.problem(key + "[0]", format_shortest((*v)[0]), "must be > 0");
    }
    out = *v;
  }
}

// analysis.region: the joint-space grid of `certify`. Its singular ends are left out by min_det,
// which defaults to analysis.singular_det.
bool read_region(Section& analysis, Scenario& sc) {
  Section s(analysis.get("region"), analysis.key_path("region"), analysis.problems(), {"q1", "q2", "n", "min_det"},
            false);
  JointRegion& r = sc.region;
  read_range(s, "q1", r.q1, false);
  const bool q2_given = s.has("q2");
  read_range(s, "q2", r.q2, false);
  if (auto v = s.pair("n")) {
    for (int i = 0; i < 2; ++i) {
      const double n = (*v)[i];
      if (n != std::floor(n) || n < 1 || n > 100000) {
        s.problem("n[" + std::to_string(i) + "]", format_shortest(n), "must be a whole number of points in [1, 100000]");
      } else {
        r.n[i] = static_cast<int>(n);
      }
    }
    if (static_cast<double>(r.n[0]) * r.n[1] > 1e8) s.problem("n", show(s.get("n")), "more than 1e8 points");
  }
  r.min_det = s.number("min_det", sc.simulation.singular_det);
  require(s, "min_det", r.min_det, r.min_det >= 0, "must be >= 0");
  s.finish();
  return q2_given;
}

// analysis.worst_case: the family of disturbances of the lower-bound search.
void read_worst_case(Section& analysis, WorstCaseOptions& o) {
  Section s(analysis.get("worst_case"), analysis.key_path("worst_case"), analysis.problems(),
            {"frequency_range", "frequencies", "target_amplitude", "force_amplitude", "cycles", "min_duration"}, false);
  read_range(s, "frequency_range", o.frequency_range, true);
  o.frequencies = whole_number(s, "frequencies", o.frequencies, 1, 10000);
  o.target_amplitude = s.number("target_amplitude", o.target_amplitude);
  require(s, "target_amplitude", o.target_amplitude, o.target_amplitude > 0, "must be > 0");
  o.force_amplitude = s.number("force_amplitude", o.force_amplitude);
  require(s, "force_amplitude", o.force_amplitude, o.force_amplitude > 0, "must be > 0");
  o.cycles = s.number("cycles", o.cycles);
  require(s, "cycles", o.cycles, o.cycles > 0, "must be > 0");
  o.min_duration = s.number("min_duration", o.min_duration);
  require(s, "min_duration", o.min_duration, o.min_duration > 0, "must be > 0");
  s.finish();
}

// analysis.margins: the map and the ranges of `visforce margins`; kept only when given, so that a
// scenario without it dumps as before.
void read_margins(Section& analysis, Scenario& sc) {
  Section s(analysis.get("margins"), analysis.key_path("margins"), analysis.problems(),
            {"rates", "n_rates", "latencies", "n_latencies", "max_latency", "control_rates"}, false);
  if (!s.present()) return;
  MarginsOptions o;
  read_range(s, "rates", o.rates, true);
  o.n_rates = whole_number(s, "n_rates", o.n_rates, 1, 1000);
  read_range(s, "latencies", o.latencies, false);
  if (o.latencies[0] < 0) s.problem("latencies[0]", format_shortest(o.latencies[0]), "must be >= 0");
  o.n_latencies = whole_number(s, "n_latencies", o.n_latencies, 1, 1000);
  o.max_latency = s.number("max_latency", o.max_latency);
  require(s, "max_latency", o.max_latency, o.max_latency > 0 && o.max_latency <= 10, "must be in (0, 10] s");
  const YAML::Node rates = s.get("control_rates");
  if (rates.IsDefined() && !rates.IsNull()) {
    if (!rates.IsSequence() || rates.size() == 0) {
      s.problem("control_rates", show(rates), "must be a non-empty list of rates in Hz");
    } else {
      o.control_rates.clear();
      for (std::size_t i = 0; i < rates.size(); ++i) {
        const std::string key = "control_rates[" + std::to_string(i) + "]";
        double v = 0;
        if (!rates[i].IsScalar() || !YAML::convert<double>::decode(rates[i], v) || !std::isfinite(v) || !(v > 0)) {
          s.problems().push_back(s.key_path(key) + " = " + show(rates[i]) + ": must be a finite rate > 0 Hz");
        } else {
          o.control_rates.push_back(v);
        }
      }
    }
  }
  s.finish();
  sc.margins = o;
}

}  // namespace

bool read_analysis(Section& top, Scenario& sc) {
  Section s(top.get("analysis"), "analysis", top.problems(),
            {"eps_xi", "eps_s", "gamma", "rho_max", "singular_det", "region", "worst_case", "margins"}, false);
  if (auto v = s.pair("eps_xi")) { require_each(s, "eps_xi", *v, positive, "must be > 0"); sc.weights.eps_xi = vec(*v); }
  if (auto v = s.pair("eps_s")) { require_each(s, "eps_s", *v, positive, "must be > 0"); sc.weights.eps_s = vec(*v); }
  if (auto v = s.number("gamma")) {
    require(s, "gamma", *v, *v > 0, "must be > 0");
    sc.gamma = *v;
  }
  // Kept only when given, like analysis.margins, so that a scenario without it dumps as before.
  if (auto v = s.number("rho_max")) {
    require(s, "rho_max", *v, *v > 0 && *v < 1, "must be in (0, 1): the sampled loop's spectral radius bound of tune");
    sc.rho_max = *v;
  }
  sc.simulation.singular_det = s.number("singular_det", sc.simulation.singular_det);
  report_option_problems(s, sc.simulation, {"singular_det"});
  const bool q2_given = read_region(s, sc);
  read_worst_case(s, sc.worst_case);
  read_margins(s, sc);
  s.finish();
  return q2_given;
}

}  // namespace visforce::scenario_io
