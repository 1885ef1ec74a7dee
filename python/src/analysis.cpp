// visforce.certify, visforce.margins and visforce.tune: the analysis layer's calls with the GIL
// released, their JSON trees (the files `visforce certify|margins|tune` write) as Python objects.
// The options are checked in visforce/_analysis.py, which names the Python arguments.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "progress.hpp"
#include "visforce/analysis/certify.hpp"
#include "visforce/analysis/worst_case.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_certify.hpp"
#include "visforce/io/chain_output.hpp"
#endif
#include "visforce/analysis/chain_margins.hpp"
#include "visforce/analysis/margins.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/analysis/spatial_margins.hpp"
#include "visforce/io/spatial_output.hpp"
#endif
#include "visforce/analysis/tune.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce::python {
namespace {

py::array_t<double> array_of(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

std::string number_text(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

// margins_map.csv's columns: one row per (rate, latency), rates outer; rho NaN where the cell has
// no period (the file's empty field).
py::dict map_columns(const MarginsMap& map) {
  const std::size_t nl = map.latencies.size();
  std::vector<double> rate(map.rho.size()), latency(map.rho.size()), rho(map.rho.size());
  for (std::size_t i = 0; i < map.rho.size(); ++i) {
    rate[i] = map.rates[i / nl];
    latency[i] = map.latencies[i % nl];
    rho[i] = std::isfinite(map.rho[i]) ? map.rho[i] : NAN;
  }
  py::dict d;
  d["camera_rate"] = array_of(rate);
  d["latency"] = array_of(latency);
  d["rho"] = array_of(rho);
  return d;
}

// (margins.json's tree, margins_map.csv's columns) of `compute(each)`, which returns the tree and the
// map, with the GIL released while it runs and `progress` told of each cell.
template <class Compute>
py::tuple margins_result(const py::object& progress, const Compute& compute) {
  MarginsMap map;
  nlohmann::ordered_json j;
  PythonProgress told(progress);
  {
    py::gil_scoped_release free;
    ProgressCallback each;
    if (told.given()) each = [&told](const WorkProgress& p) { told(p.done, p.total); };
    std::tie(j, map) = compute(each);
  }
  told.raise_if_failed();
  return py::make_tuple(to_python(j), map_columns(map));
}

// tradeoff.csv's columns (K_xi1..K_xin, K_p1..K_pn on n joints); delay_margin NaN where the margin
// has no value, frontier as bool.
py::dict tradeoff_columns(const std::vector<TunePoint>& points, Eigen::Index joints) {
  std::vector<std::string> names;
  for (const char* gain : {"K_xi", "K_p"}) {
    for (Eigen::Index i = 1; i <= joints; ++i) names.push_back(gain + std::to_string(i));
  }
  for (const char* name : {"K_Fc1", "K_Fc2", "gamma", "rho", "delay_margin"}) names.emplace_back(name);
  std::vector<std::vector<double>> c(names.size(), std::vector<double>(points.size()));
  py::array_t<bool> frontier(static_cast<py::ssize_t>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const TunePoint& p = points[i];
    std::vector<double> row(p.K_xi.begin(), p.K_xi.end());
    row.insert(row.end(), p.K_p.begin(), p.K_p.end());
    row.insert(row.end(), {p.K_Fc[0], p.K_Fc[1], p.gamma, p.rho, p.delay_margin.value ? *p.delay_margin.value : NAN});
    for (std::size_t k = 0; k < names.size(); ++k) c[k][i] = row[k];
    frontier.mutable_data()[i] = p.frontier;
  }
  py::dict d;
  for (std::size_t k = 0; k < names.size(); ++k) d[names[k].c_str()] = array_of(c[k]);
  d["frontier"] = frontier;
  return d;
}

// certificate.json of a URDF arm (arm.urdf), as `visforce certify` writes it: the chain's certificate
// and, unless skipped, the worst-case search of each loop.
nlohmann::ordered_json certify_urdf_arm(const Scenario& sc, const CertifyOptions& o) {
#if VISFORCE_HAS_URDF
  ChainCertifyOptions co;
  co.gamma_w = o.gamma_w;
  ChainCertificate c = certify_chain(sc, co);
  if (o.worst_case) {
    c.known.worst_case = worst_case_search(sc, TargetVelocity::known, sc.worst_case, o.progress);
    c.unknown.worst_case = worst_case_search(sc, TargetVelocity::unknown, sc.worst_case, o.progress);
  }
  return chain_certificate_json(c);
#else
  (void)o;
  require_closed_form_arm(sc, "visforce.certify");
  return {};
#endif
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def(
      "_certify",
      [](const Scenario& sc, bool worst_case, std::optional<double> gamma_w, const py::object& progress) {
        nlohmann::ordered_json j;
        PythonProgress told(progress);
        {
          py::gil_scoped_release free;
          CertifyOptions o;
          o.worst_case = worst_case;
          o.gamma_w = gamma_w;
          if (told.given()) o.progress = [&told](const WorkProgress& p) { told(p.done, p.total); };
          j = sc.urdf_arm ? certify_urdf_arm(sc, o) : certificate_json(certify(sc, o));
        }
        told.raise_if_failed();
        return to_python(j);
      },
      py::arg("scenario"), py::arg("worst_case") = true, py::arg("gamma_w") = py::none(),
      py::arg("progress") = py::none(),
      "certificate.json's tree of `visforce certify`; use visforce.certify.");

  m.def(
      "_margins",
      [](const Scenario& sc, const py::object& progress) {
        return margins_result(progress, [&sc](const ProgressCallback& each) {
#if VISFORCE_HAS_URDF
          if (sc.urdf_arm) {
            const ChainMarginsReport r = chain_margins(sc, each);
            return std::pair(margins_json(sc, r, scenario_to_json(sc)), r.map);
          }
#endif
          const MarginsReport r = margins(sc, each);
          return std::pair(margins_json(sc, r, scenario_to_json(sc)), r.map);
        });
      },
      py::arg("scenario"), py::arg("progress") = py::none(), "(margins.json's tree, margins_map.csv's columns); use visforce.margins.");
#if VISFORCE_HAS_URDF
  m.def(
      "_margins",
      [](const SpatialScenario& sc, const py::object& progress) {
        return margins_result(progress, [&sc](const ProgressCallback& each) {
          const SpatialMarginsReport r = spatial_margins(sc, each);
          return std::pair(margins_json(sc, r, spatial_scenario_to_json(sc)), r.map);
        });
      },
      py::arg("scenario"), py::arg("progress") = py::none(),
      "A three-dimensional scenario's (margins.json's tree, margins_map.csv's columns); use visforce.margins.");
#endif

  m.def(
      "_tune",
      [](const Scenario& sc, const std::string& loop, const std::string& objective, std::optional<std::array<double, 2>> K_xi_bounds,
         std::optional<std::array<double, 2>> K_p_bounds, std::optional<std::array<double, 2>> K_Fc_bounds, bool tune_K_Fc,
         double target_latency, const py::object& progress) {
        TuneOptions t;
        t.loop = loop == "known" ? TargetVelocity::known : TargetVelocity::unknown;
        t.objective = objective == "gamma" ? TuneObjective::gamma : TuneObjective::delay_margin;
        // A bound not given keeps TuneOptions' default, as on the command line.
        if (K_xi_bounds) t.K_xi_bounds = *K_xi_bounds;
        if (K_p_bounds) t.K_p_bounds = *K_p_bounds;
        if (K_Fc_bounds) t.K_Fc_bounds = *K_Fc_bounds;
        t.tune_K_Fc = tune_K_Fc;
        t.target_latency = target_latency;
        if (t.objective == TuneObjective::delay_margin && sc.sensing) {
          // The scenario's side of the rule, which visforce/_analysis.py cannot see; named as in Python.
          const double max_latency = sc.margins.value_or(MarginsOptions{}).max_latency;
          if (!(target_latency <= max_latency)) {
            throw std::invalid_argument("target_latency = " + number_text(target_latency) +
                                        ": must lie in (0, analysis.margins.max_latency = " + number_text(max_latency) +
                                        "]");
          }
        }
        std::optional<TuneResult> r;
        nlohmann::ordered_json j;
        PythonProgress told(progress);
        if (told.given()) t.progress = [&told](const WorkProgress& p) { told(p.done, p.total); };
        {
          py::gil_scoped_release free;
          r.emplace(tune(sc, t));
          j = tune_json(sc, t, *r);
        }
        told.raise_if_failed();
        // tradeoff.csv is written for a scenario with `sensing` only.
        py::object tradeoff = sc.sensing ? py::object(tradeoff_columns(r->tradeoff, r->K_xi.size())) : py::object(py::none());
        return py::make_tuple(to_python(j), r->tuned, tradeoff);
      },
      py::arg("scenario"), py::arg("loop"), py::arg("objective"), py::arg("K_xi_bounds"), py::arg("K_p_bounds"),
      py::arg("K_Fc_bounds"), py::arg("tune_K_Fc"), py::arg("target_latency"), py::arg("progress") = py::none(),
      "(tune.json's tree, the tuned Scenario, tradeoff.csv's columns or None); use visforce.tune.");
}

}  // namespace visforce::python
