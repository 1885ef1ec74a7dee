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
#include "visforce/config.hpp"
#if VISFORCE_HAS_VISION
#include "visforce/vision/scene_renderer.hpp"
#endif

namespace visforce::view {
namespace {

using json = nlohmann::ordered_json;

// Invalid UTF-8 (a value echoed in a message) is replaced, never thrown from the reply's own writing.
Reply json_reply(int status, const json& body) {
  return {status, "application/json", body.dump(-1, ' ', false, json::error_handler_t::replace)};
}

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

// A rendered camera's frames as camera.csv's columns, each a list (null where camera.csv is empty).
json camera_frames_json(const std::vector<CameraFrameRecord>& frames) {
  json j = json::array(), t = json::array(), found = json::array(), u = json::array(), v = json::array(),
       fy = json::array(), fy_model = json::array(), q1 = json::array(), q2 = json::array(), xo = json::array(),
       yo = json::array();
  for (const CameraFrameRecord& f : frames) {
    j.push_back(f.j);
    t.push_back(f.t);
    found.push_back(f.capture.found ? 1 : 0);
    u.push_back(f.capture.found ? json(f.capture.pixel[0]) : json(nullptr));
    v.push_back(f.capture.found ? json(f.capture.pixel[1]) : json(nullptr));
    fy.push_back(f.capture.found ? json(f.capture.f[1]) : json(nullptr));
    fy_model.push_back(f.f_model[1]);
    q1.push_back(f.q[0]);
    q2.push_back(f.q[1]);
    xo.push_back(f.p_wo[0]);
    yo.push_back(f.p_wo[1]);
  }
  return json{{"j", j},   {"t", t},   {"found", found}, {"u", u},   {"v", v}, {"fy", fy},
              {"fy_model", fy_model}, {"q1", q1},       {"q2", q2}, {"xo", xo}, {"yo", yo}};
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

bool ViewApi::superseded(const std::string& session, std::uint64_t generation, bool register_it) const {
  if (session.empty()) return false;
  const std::lock_guard<std::mutex> lock(latest_mutex_);
  auto [it, inserted] = latest_.try_emplace(session, generation);
  if (register_it && !inserted && it->second < generation) it->second = generation;
  const bool later = it->second > generation;
  // Bounded: the sessions of a long day forgotten at once (a stale page then just runs).
  if (latest_.size() > 4096) latest_.clear();
  return later;
}

Reply ViewApi::run(std::string_view body) const {
  return answer([&] {
    // The page's session and generation (cancelling a queued run), apart from the overrides.
    std::string session;
    std::uint64_t generation = 0;
    std::string rest(body);
    if (body.size() <= limits_.max_request_bytes) {
      json request = json::parse(body.begin(), body.end(), nullptr, false);
      if (request.is_object() && (request.contains("session") || request.contains("generation"))) {
        const json s = request.value("session", json());
        const json g = request.value("generation", json());
        if (!s.is_string() || s.get<std::string>().empty() || s.get<std::string>().size() > 64 ||
            !g.is_number_unsigned()) {
          throw ScenarioError({"request.session, request.generation: must be a string of 1 to 64 characters and a "
                               "whole number >= 0, together"});
        }
        session = s.get<std::string>();
        generation = g.get<std::uint64_t>();
        request.erase("session");
        request.erase("generation");
        rest = request.dump();
      }
    }
    const Scenario sc = load_scenario_text(base_, request_overrides(rest, limits_));
    check_run_limits(sc, limits_);
    const auto stale = [&] {
      return json_reply(409, json{{"error", "superseded by a later request of the same page"}});
    };
    if (superseded(session, generation, true)) return stale();
    WorkSlot slot(work_);
    if (superseded(session, generation, false)) return stale();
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
    if (!run.simulation.camera_frames.empty()) header["camera_frames"] = camera_frames_json(run.simulation.camera_frames);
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

Reply ViewApi::frame(std::string_view body) const {
  return answer([&] {
    json request = json::parse(body.begin(), body.end(), nullptr, false);
    if (request.is_discarded() || !request.is_object()) {
      throw ScenarioError({"request: must be a JSON object such as {\"q\": [1.5, -1.5], \"p_wo\": [0.3, 0.3]}"});
    }
    std::vector<std::string> problems;
    const auto pair = [&](const char* key) {
      Vec2 out = Vec2::Zero();
      const bool ok = request.contains(key) && request[key].is_array() && request[key].size() == 2 &&
                      request[key][0].is_number() && request[key][1].is_number() &&
                      std::isfinite(request[key][0].get<double>()) && std::isfinite(request[key][1].get<double>());
      if (ok) {
        out << request[key][0].get<double>(), request[key][1].get<double>();
      } else {
        problems.push_back(std::string("request.") + key + ": must be a list of two finite numbers");
      }
      request.erase(key);
      return out;
    };
    const Vec2 q = pair("q"), p_wo = pair("p_wo");
    if (!problems.empty()) throw ScenarioError(problems);
    const Scenario sc = load_scenario_text(base_, request_overrides(request.dump(), limits_));
#if VISFORCE_HAS_VISION
    WorkSlot slot(work_);
    SceneRenderer renderer(sc);
    const RgbImage& image = renderer.render(q, p_wo);
    std::string out = "VFFRAME1";
    const std::uint32_t size[2] = {static_cast<std::uint32_t>(image.width), static_cast<std::uint32_t>(image.height)};
    out.append(reinterpret_cast<const char*>(size), sizeof size);
    out.append(reinterpret_cast<const char*>(image.data.data()), image.data.size());
    return Reply{200, "application/octet-stream", std::move(out)};
#else
    (void)sc;
    return json_reply(503, json{{"error", "a rendered frame needs visforce built with VISFORCE_WITH_VISION=ON"}});
#endif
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
  std::string head = header.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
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
