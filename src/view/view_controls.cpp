// The page's controls: the numbers of a scenario a user tunes, with the ranges a slider spans.
#include <cmath>
#include <string>

#include "visforce/view/view_api.hpp"

namespace visforce::view {
namespace {

using json = nlohmann::ordered_json;

// How a number's slider spans: around its value (a gain: a decade either side, on a log scale),
// or over a fixed physical range (a latency, a noise).
enum class Span { decade, fixed_linear, fixed_log, around_linear };

struct Candidate {
  const char* key;    ///< the tree's path, dots between sections
  const char* label;
  const char* unit;
  Span span;
  double lo = 0, hi = 0;  ///< the fixed range, or the fallback of a value-relative one at 0
};

// In the order the page lists them: the law's gains, the task, the target, the sampled loop.
const Candidate kCandidates[] = {
    {"controller.K_p", "K_p, (19)", "", Span::decade},
    {"controller.K_xi", "K_ξ, (19)", "", Span::decade},
    {"controller.K_Fc", "K_Fc, (18)", "", Span::decade},
    {"controller.desired_force", "desired force F_d", "N", Span::around_linear, 0, 50},
    {"controller.desired_image", "desired image c_d", "px", Span::fixed_linear, -300, 300},
    {"wall.stiffness", "wall stiffness k_e", "N/m", Span::decade},
    {"target.velocity", "target velocity", "m/s", Span::fixed_linear, -0.2, 0.2},
    {"target.amplitude", "target amplitude", "m", Span::fixed_linear, 0, 0.1},
    {"target.frequency", "target frequency", "Hz", Span::fixed_log, 0.01, 20},
    {"simulation.duration", "duration", "s", Span::fixed_linear, 0.5, 20},
    {"sensing.control_rate", "control rate", "Hz", Span::fixed_log, 50, 8000},
    {"sensing.camera.rate", "camera rate", "Hz", Span::fixed_log, 5, 1000},
    {"sensing.camera.latency", "camera latency", "s", Span::fixed_linear, 0, 0.2},
    {"sensing.camera.noise", "camera noise σ", "px", Span::fixed_linear, 0, 5},
    {"sensing.camera.dropout", "camera dropout", "", Span::fixed_linear, 0, 0.5},
    {"sensing.force_sensor.latency", "force sensor latency", "s", Span::fixed_linear, 0, 0.05},
    {"sensing.force_sensor.noise", "force sensor noise σ", "N", Span::fixed_linear, 0, 2},
    {"controller.observer.process_noise", "observer process noise", "", Span::decade},
    {"controller.observer.measurement_noise", "observer measurement noise", "m", Span::decade},
};

const json* at_path(const json& tree, const std::string& path) {
  const json* node = &tree;
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t dot = path.find('.', begin);
    const std::string part = path.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &(*node)[part];
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return node;
}

json control(const Candidate& c, const std::string& key, double value, const std::string& label) {
  double lo = c.lo, hi = c.hi;
  bool log = c.span == Span::fixed_log;
  if (c.span == Span::decade && value > 0) {
    lo = value / 10;
    hi = value * 10;
    log = true;
  } else if (c.span == Span::decade) {
    lo = 0;
    hi = 1;
  } else if (c.span == Span::around_linear && value > 0) {
    lo = 0;
    hi = 3 * value;
  }
  // The value stays reachable: a range widened to hold it.
  lo = std::min(lo, value);
  hi = std::max(hi, value);
  return json{{"key", key},   {"label", label}, {"unit", c.unit}, {"value", value},
              {"min", lo},    {"max", hi},      {"scale", log ? "log" : "linear"}};
}

}  // namespace

nlohmann::ordered_json controls(const nlohmann::ordered_json& tree) {
  json out = json::array();
  for (const Candidate& c : kCandidates) {
    const json* node = at_path(tree, c.key);
    if (node == nullptr) continue;
    if (node->is_number()) {
      const double v = node->get<double>();
      if (std::isfinite(v)) out.push_back(control(c, c.key, v, c.label));
    } else if (node->is_array()) {
      for (std::size_t i = 0; i < node->size(); ++i) {
        if (!(*node)[i].is_number()) continue;
        const double v = (*node)[i].get<double>();
        if (!std::isfinite(v)) continue;
        // Appended, not added: GCC 12 warns falsely (-Wrestrict) on a std::string built with +.
        std::string key = c.key, label = c.label;
        key.append("[").append(std::to_string(i)).append("]");
        label.append(" ").append(std::to_string(i + 1));
        out.push_back(control(c, key, v, label));
      }
    }
  }
  return out;
}

}  // namespace visforce::view
