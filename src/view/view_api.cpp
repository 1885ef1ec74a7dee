// The viewer's API: each request's overrides on the scenario file's text, through the same loader,
// run, margins and certificate as the command line.
#include "visforce/view/view_api.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <new>
#include <stdexcept>

#include "visforce/analysis/certify.hpp"
#include "visforce/analysis/margins.hpp"
#include "visforce/core/number_text.hpp"
#include "visforce/io/machine_lacks.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"
#include "visforce/view/view_request.hpp"

namespace visforce::view {
namespace {

using json = nlohmann::ordered_json;

Reply json_reply(int status, const json& body) { return {status, "application/json", body.dump()}; }

Reply problems_reply(const std::vector<std::string>& problems) {
  return json_reply(400, json{{"problems", problems}});
}

// Holds one of the API's slots of work for its lifetime.
class WorkSlot {
 public:
  explicit WorkSlot(std::counting_semaphore<64>& s) : s_(s) { s_.acquire(); }
  ~WorkSlot() { s_.release(); }
  WorkSlot(const WorkSlot&) = delete;
  WorkSlot& operator=(const WorkSlot&) = delete;

 private:
  std::counting_semaphore<64>& s_;
};

// Runs `work` and maps what it throws to the answers of docs/viewer.md: 400 for bad input (the
// validator's lines), 503 when the machine lacks what the scenario needs or memory ran out, 500 else.
template <class Work>
Reply answer(Work&& work) {
  try {
    return work();
  } catch (const ScenarioError& e) {
    return problems_reply(e.problems());
  } catch (const std::invalid_argument& e) {
    return problems_reply({e.what()});
  } catch (const MachineLacks& e) {
    return json_reply(503, json{{"error", e.what()}});
  } catch (const std::bad_alloc&) {
    return json_reply(503, json{{"error", "out of memory: lower the output rate or the duration"}});
  } catch (const std::exception& e) {
    return json_reply(500, json{{"error", std::string("internal error: ") + e.what()}});
  }
}

}  // namespace

ViewApi::ViewApi(const std::filesystem::path& scenario_file, const std::vector<std::string>& overrides,
                 ViewLimits limits)
    : ViewApi(
          [&] {
            if (names_spatial_task(scenario_file.string())) {
              throw std::invalid_argument(scenario_file.string() +
                                          ": a three-dimensional scenario: visforce view draws planar scenarios so far");
            }
            return load_scenario_file(scenario_file.string(), overrides);  // every problem, as validate
          }(),
          limits) {}

ViewApi::ViewApi(const Scenario& sc, ViewLimits limits)
    : limits_(limits), work_(std::clamp(limits.max_concurrent_work, 1, 64)) {
  if (sc.urdf_arm) throw std::invalid_argument(sc.name + ": arm.urdf: visforce view draws the two-link arm so far");
  // The resolved scenario (its bases, --set and the defaults): the text every request overrides.
  base_ = scenario_to_yaml(sc);
}

std::pair<std::string, std::string> ViewApi::resolved_yaml(std::string_view body) const {
  const Scenario sc = load_scenario_text(base_, request_overrides(body, limits_));
  return {sc.name, scenario_to_yaml(sc)};
}

Reply ViewApi::scenario() const {
  return answer([&] {
    const Scenario sc = load_scenario_text(base_);
    const json tree = scenario_to_json(sc);
    return json_reply(200, json{{"name", sc.name},
                                {"yaml", scenario_to_yaml(sc)},
                                {"scenario", tree},
                                {"controls", controls(tree)},
                                {"limits", {{"max_duration", limits_.max_duration},
                                            {"max_payload_bytes", limits_.max_payload_bytes}}}});
  });
}

Reply ViewApi::validate(std::string_view body) const {
  return answer([&] {
    const Scenario sc = load_scenario_text(base_, request_overrides(body, limits_));
    check_run_limits(sc, limits_);
    return json_reply(200, json{{"name", sc.name}, {"yaml", scenario_to_yaml(sc)}});
  });
}

Reply ViewApi::run(std::string_view body) const {
  return answer([&] {
    const Scenario sc = load_scenario_text(base_, request_overrides(body, limits_));
    check_run_limits(sc, limits_);
    WorkSlot slot(work_);
    const auto start = std::chrono::steady_clock::now();
    const RunResult run = run_scenario(sc);
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const std::vector<std::string> names = trajectory_columns(run.simulation);
    const std::size_t rows = run.simulation.samples.size();
    std::vector<double> values(names.size() * rows), row(names.size());
    for (std::size_t k = 0; k < rows; ++k) {
      trajectory_row(run.simulation, run.simulation.samples[k], row.data());
      for (std::size_t c = 0; c < names.size(); ++c) values[c * rows + k] = row[c];
    }
    json header{{"name", sc.name},
                {"columns", names},
                {"rows", rows},
                {"status", to_string(run.status())},
                {"wall_ms", wall_ms},
                {"summary", run.summary},
                {"yaml", scenario_to_yaml(sc)}};
    return Reply{200, "application/octet-stream", run_payload(header, values)};
  });
}

Reply ViewApi::margins(std::string_view body) const {
  return answer([&] {
    const Scenario sc = load_scenario_text(base_, request_overrides(body, limits_));
    if (!sc.sensing) return json_reply(200, json{{"sampled", false}});
    require_analytic_plant(sc, "the margins");
    WorkSlot slot(work_);
    const SampledLinearisation lin = linearise_sampled_loop(sc);
    const Monodromy m = monodromy(lin, *sc.sensing);
    const double max_latency = sc.margins ? sc.margins->max_latency : MarginsOptions{}.max_latency;
    const Margin camera = camera_delay_margin(lin, *sc.sensing, max_latency);
    json out{{"sampled", true},
             {"rho", m.rho},
             {"decay_rate", m.decay_rate},
             {"period", m.period.period},
             {"stable", m.rho < 1.0}};
    if (camera.value) {
      out["camera_delay_margin"] = *camera.value;
    } else {
      out["camera_delay_margin"] = nullptr;
      out["camera_delay_margin_reason"] = camera.reason;
    }
    out["max_latency"] = max_latency;
    return json_reply(200, out);
  });
}

Reply ViewApi::map(std::string_view body) const {
  return answer([&] {
    const Scenario sc = load_scenario_text(base_, request_overrides(body, limits_));
    if (!sc.sensing) return json_reply(200, json{{"sampled", false}});
    require_analytic_plant(sc, "the stability map");
    WorkSlot slot(work_);
    const SampledLinearisation lin = linearise_sampled_loop(sc);
    const MarginsMap m = margins_map(lin, *sc.sensing, sc.margins.value_or(MarginsOptions{}));
    json rho = json::array();
    for (std::size_t i = 0; i < m.rates.size(); ++i) {
      json row = json::array();
      for (std::size_t j = 0; j < m.latencies.size(); ++j) {
        const double r = m.rho[i * m.latencies.size() + j];
        row.push_back(std::isfinite(r) ? json(r) : json(nullptr));
      }
      rho.push_back(row);
    }
    return json_reply(200, json{{"sampled", true},
                                {"rates", m.rates},
                                {"latencies", m.latencies},
                                {"rho", rho},
                                {"rate", sc.sensing->camera.rate},
                                {"latency", sc.sensing->camera.latency}});
  });
}

Reply ViewApi::certify(std::string_view body) const {
  return answer([&] {
    const Scenario sc = load_scenario_text(base_, request_overrides(body, limits_));
    WorkSlot slot(work_);
    CertifyOptions options;
    options.worst_case = false;
    options.estimated = false;
    const Certificate c = visforce::certify(sc, options);
    return json_reply(200, json{{"holds", certificate_holds(c)}, {"certificate", certificate_json(c)}});
  });
}

std::string run_payload(const nlohmann::ordered_json& header, const std::vector<double>& column_major) {
  static_assert(std::endian::native == std::endian::little, "the payload's numbers are little-endian");
  std::string head = header.dump();
  const std::size_t prefix = kRunPayloadMagic.size() + 4;
  head.append((8 - (prefix + head.size()) % 8) % 8, ' ');
  const auto length = static_cast<std::uint32_t>(head.size());
  std::string out;
  out.reserve(prefix + head.size() + column_major.size() * 8);
  out.append(kRunPayloadMagic);
  char len[4];
  std::memcpy(len, &length, 4);
  out.append(len, 4);
  out += head;
  out.append(reinterpret_cast<const char*>(column_major.data()), column_major.size() * sizeof(double));
  return out;
}

}  // namespace visforce::view
