// analysis: the output weights and γ of Theorem 2, the region `certify` checks and the family of
// the worst-case search.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "io/scenario_sections.hpp"

namespace visforce::scenario_io {
namespace {

// A range [lo, hi] with lo <= hi at `key`; `d` when absent (out's own value unless told otherwise).
void read_range(Section& s, const std::string& key, std::array<double, 2>& out, bool positive_lo,
                const std::optional<Default>& d = std::nullopt) {
  const std::string empty = s.rule(key, "is empty: must satisfy lo <= hi");
  const std::string positive = positive_lo ? s.rule(key, "[0] must be > 0") : "";
  if (auto v = s.pair(key, d ? *d : Default(out))) {
    if ((*v)[0] > (*v)[1]) {
      s.problem(key, show_pair(*v), empty);
    } else if (positive_lo && !((*v)[0] > 0)) {
      s.problem(key + "[0]", format_shortest((*v)[0]), positive.substr(4));
    }
    out = *v;
  }
}

// analysis.region: the joint-space grid of `certify`. Its singular ends are left out by min_det,
// which defaults to analysis.singular_det.
bool read_region(Section& analysis, Scenario& sc) {
  Section s(analysis.get("region"), analysis.key_path("region"), analysis.problems(),
            {{"q1", "rad", "the range of q1"},
             {"q2", "rad", "the range of q2"},
             {"n", kNoUnit, "the grid's points along q1 and q2, ends included"},
             {"min_det", "m^2", "points with |det J_p| below it are left out"},
             {"joints", "rad", "with arm.urdf: one [lo, hi] range per joint (lo <= hi), the box certify samples"},
             {"samples", kNoUnit,
              "with arm.urdf: how many configurations certify draws from that box (seeded; a whole number in [1, 1e7])"}},
            false);
  JointRegion& r = sc.region;
  // A URDF arm's region is a seeded sample of its joints' limits (chain/chain_certify.hpp).
  if (sc.urdf_arm) {
    for (const char* key : {"q1", "q2", "n"}) {
      if (s.has(key)) {
        s.problem(key, show(s.get(key)),
                  "not with arm.urdf: its region is analysis.region.joints, sampled (docs/planar-chain.md)");
      }
    }
  }
  read_range(s, "q1", r.q1, false);
  const bool q2_given = s.has("q2");
  read_range(s, "q2", r.q2, false, Default::text("the elbow branch of initial.q: [0, pi] or [-pi, 0]"));
  const Default n_default(std::array<double, 2>{double(r.n[0]), double(r.n[1])});
  s.note("n", "pair of whole numbers", n_default);
  const std::string points = s.rule("n", "must be a whole number of points in [1, 100000]");
  const std::string too_many = s.rule("n", "more than 1e8 points");
  if (auto v = s.pair("n", n_default)) {
    for (int i = 0; i < 2; ++i) {
      const double n = (*v)[i];
      if (n != std::floor(n) || n < 1 || n > 100000) {
        s.problem("n[" + std::to_string(i) + "]", format_shortest(n), points);
      } else {
        r.n[i] = static_cast<int>(n);
      }
    }
    if (static_cast<double>(r.n[0]) * r.n[1] > 1e8) s.problem("n", show(s.get("n")), too_many);
  }
  read_urdf_region(s, sc);
  const auto min_det = s.number("min_det", Default::text("analysis.singular_det"), {kNonNegative});
  r.min_det = min_det.value_or(sc.simulation.singular_det);
  // Its default, analysis.singular_det, is judged too: a bad one is reported here as well.
  if (!min_det && !kNonNegative.ok(r.min_det)) s.problem("min_det", format_shortest(r.min_det), kNonNegative.text);
  s.finish();
  return q2_given;
}

// analysis.worst_case: the family of disturbances of the lower-bound search.
void read_worst_case(Section& analysis, WorstCaseOptions& o) {
  Section s(analysis.get("worst_case"), analysis.key_path("worst_case"), analysis.problems(),
            {{"frequency_range", "Hz", "the probes' frequencies, log-spaced, ends included"},
             {"frequencies", kNoUnit, "the number of probe frequencies"},
             {"target_amplitude", "m", "a sine target's amplitude along Y_w"},
             {"force_amplitude", "N", "a sine force's amplitude along X_w, then Y_w"},
             {"cycles", kNoUnit, "each probe lasts max(min_duration, cycles / f)"},
             {"min_duration", "s", "a probe's shortest duration"}},
            false);
  read_range(s, "frequency_range", o.frequency_range, true);
  o.frequencies = whole_number(s, "frequencies", o.frequencies, 1, 10000);
  o.target_amplitude = s.number("target_amplitude", o.target_amplitude, {kPositive});
  o.force_amplitude = s.number("force_amplitude", o.force_amplitude, {kPositive});
  o.cycles = s.number("cycles", o.cycles, {kPositive});
  o.min_duration = s.number("min_duration", o.min_duration, {kPositive});
  s.finish();
}


}  // namespace

// analysis.margins: the map and the ranges of `visforce margins`; kept only when given, so that a
// scenario without it dumps as before.
void read_margins(Section& analysis, Scenario& sc) {
  Section s(analysis.get("margins"), analysis.key_path("margins"), analysis.problems(),
            {{"rates", "Hz", "the map's camera rates, log-spaced, rounded to whole Hz"},
             {"n_rates", kNoUnit, "the map's number of camera rates"},
             {"latencies", "s", "the map's camera latencies, evenly spaced"},
             {"n_latencies", kNoUnit, "the map's number of latencies"},
             {"max_latency", "s", "the delay margins are searched up to it"},
             {"control_rates", "Hz", "the candidates of the control-rate margin"}},
            false);
  if (!s.present()) return;
  MarginsOptions o;
  read_range(s, "rates", o.rates, true);
  o.n_rates = whole_number(s, "n_rates", o.n_rates, 1, 1000);
  const std::string latency_rule = s.rule("latencies", "[0] must be >= 0");
  read_range(s, "latencies", o.latencies, false);
  if (o.latencies[0] < 0) s.problem("latencies[0]", format_shortest(o.latencies[0]), latency_rule.substr(4));
  o.n_latencies = whole_number(s, "n_latencies", o.n_latencies, 1, 1000);
  o.max_latency =
      s.number("max_latency", o.max_latency, {{[](double v) { return v > 0 && v <= 10; }, "must be in (0, 10] s"}});
  s.note("control_rates", "non-empty list of numbers", Default(o.control_rates));
  const std::string non_empty = s.rule("control_rates", "must be a non-empty list of rates in Hz");
  const std::string each_rate = s.rule("control_rates", "[i] must be a finite rate > 0 Hz");
  const YAML::Node rates = s.get("control_rates");
  if (rates.IsDefined() && !rates.IsNull()) {
    if (!rates.IsSequence() || rates.size() == 0) {
      s.problem("control_rates", show(rates), non_empty);
    } else {
      o.control_rates.clear();
      for (std::size_t i = 0; i < rates.size(); ++i) {
        const std::string key = "control_rates[" + std::to_string(i) + "]";
        double v = 0;
        if (!rates[i].IsScalar() || !YAML::convert<double>::decode(rates[i], v) || !std::isfinite(v) || !(v > 0)) {
          s.problems().push_back(s.key_path(key) + " = " + show(rates[i]) + ": " + each_rate.substr(4));
        } else {
          o.control_rates.push_back(v);
        }
      }
    }
  }
  s.finish();
  sc.margins = o;
}

bool read_analysis(Section& top, Scenario& sc) {
  Section s(top.get("analysis"), "analysis", top.problems(),
            {{"eps_xi", kNoUnit, "the diagonal of eps_xi, the output weight of xi (Theorem 2)"},
             {"eps_s", kNoUnit, "the diagonal of eps_s, the output weight of s (Theorem 2)"},
             {"gamma", kNoUnit, "gamma of Theorem 2, certified by certify"},
             {"rho_max", kNoUnit, "tune keeps only gains whose sampled loop has rho <= rho_max"},
             {"singular_det", "m^2", "|det J_p| below it is an event"},
             {"region", kNoUnit, "where certify checks Theorem 2: a grid of joint space, ends included"},
             {"worst_case", kNoUnit, "the family of disturbances of certify's worst-case search"},
             {"margins", kNoUnit, "the map and the ranges of visforce margins (absent: their defaults, not dumped)"}},
            false);
  if (sc.urdf_arm) {
    // One weight per joint of the URDF arm; unless given, ones, as the two-link default.
    sc.urdf_arm->eps_xi = Eigen::VectorXd::Ones(sc.urdf_arm->dof);
    if (auto v = joint_list(s, "eps_xi", *sc.urdf_arm, false, {kPositive})) sc.urdf_arm->eps_xi = *v;
  } else if (auto v = s.pair("eps_xi", sc.weights.eps_xi, {kPositive})) {
    sc.weights.eps_xi = vec(*v);
  }
  if (auto v = s.pair("eps_s", sc.weights.eps_s, {kPositive})) sc.weights.eps_s = vec(*v);
  if (auto v = s.number("gamma", Default::text("none: certify finds whether some gamma exists"), {kPositive})) {
    sc.gamma = *v;
  }
  // Kept only when given, like analysis.margins, so that a scenario without it dumps as before.
  if (auto v = s.number("rho_max", Default::text("none: tune uses its own bound (TuneOptions::rho_max)"),
                        {{[](double x) { return x > 0 && x < 1; },
                          "must be in (0, 1): the sampled loop's spectral radius bound of tune"}})) {
    sc.rho_max = *v;
  }
  s.rule("singular_det", "must be > 0");  // SimulationOptions' own rule, reported below
  sc.simulation.singular_det = s.number("singular_det", sc.simulation.singular_det);
  report_option_problems(s, sc.simulation, {"singular_det"});
  const bool q2_given = read_region(s, sc);
  read_worst_case(s, sc.worst_case);
  read_margins(s, sc);
  s.finish();
  return q2_given;
}

}  // namespace visforce::scenario_io
