// `visforce tune`.
#include <array>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/analysis/tune.hpp"

namespace visforce::cli {
namespace {

// "[lo,hi]" or "lo,hi" -> {lo, hi}; false when it is neither.
bool parse_bounds(const std::string& text, std::array<double, 2>& out) {
  std::string t;
  for (char ch : text) {
    if (ch != '[' && ch != ']' && ch != ' ') t += ch;
  }
  char* end = nullptr;
  const double lo = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != ',') return false;
  const char* rest = end + 1;
  const double hi = std::strtod(rest, &end);
  if (end == rest || *end != '\0') return false;
  out = {lo, hi};
  return true;
}

nlohmann::ordered_json gains(const Vec2& K_xi, const Vec2& K_p, const std::optional<double>& gamma) {
  return {{"K_xi", {K_xi[0], K_xi[1]}},
          {"K_p", {K_p[0], K_p[1]}},
          {"gamma_region", gamma ? nlohmann::ordered_json(*gamma) : nlohmann::ordered_json()}};
}

}  // namespace

Command add_tune(CLI::App& app) {
  struct Options : ScenarioOptions {
    std::string loop = to_string(TargetVelocity::unknown);
    std::vector<std::string> bounds;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("tune", "choose K_xi and K_p that minimise the certified gamma over the region");
  o->add_to(cmd);
  cmd->add_option("--loop", o->loop, "known | unknown (default unknown, the implementable loop)");
  cmd->add_option("--bounds", o->bounds, "bounds on each gain, e.g. --bounds K_xi=[0.1,100] K_p=[0.1,100]")
      ->take_all();
  return {cmd, [o] {
            const auto loop = parse_enum<TargetVelocity>(o->loop);
            if (!loop) throw BadInput("--loop = " + o->loop + ": must be one of " + enum_choices<TargetVelocity>());
            TuneOptions t;
            t.loop = *loop;
            for (const std::string& b : o->bounds) {
              const auto eq = b.find('=');
              const std::string key = b.substr(0, eq);
              std::array<double, 2> range{};
              if (eq == std::string::npos || (key != "K_xi" && key != "K_p") || !parse_bounds(b.substr(eq + 1), range)) {
                throw BadInput("--bounds " + b + ": must read K_xi=[lo,hi] or K_p=[lo,hi]");
              }
              (key == "K_xi" ? t.K_xi_bounds : t.K_p_bounds) = range;
            }
            const Scenario sc = load_scenario_file(o->file, o->sets);
            const TuneResult r = tune(sc, t);
            const std::filesystem::path dir = o->output_dir(r.tuned.name);
            nlohmann::ordered_json j;
            j["scenario"] = sc.name;
            j["loop"] = o->loop;
            j["bounds"] = {{"K_xi", t.K_xi_bounds}, {"K_p", t.K_p_bounds}};
            j["before"] = gains(r.K_xi_before, r.K_p_before, r.gamma_before);
            j["after"] = gains(r.K_xi, r.K_p, r.gamma_after);
            j["evaluations"] = r.evaluations;
            const std::filesystem::path yaml = dir / (r.tuned.name + ".yaml");
            std::filesystem::create_directories(dir);
            write_file_atomically(dir / "tune.json", j.dump(2) + "\n");
            write_file_atomically(yaml, scenario_to_yaml(r.tuned));
            auto g = [](const std::optional<double>& v) {
              return v ? std::to_string(*v) : std::string("none (not certifiable)");
            };
            std::cout << sc.name << ", " << o->loop << " loop, gamma over the region: " << g(r.gamma_before)
                      << " -> " << g(r.gamma_after) << "\n  K_xi = [" << r.K_xi[0] << ", " << r.K_xi[1]
                      << "], K_p = [" << r.K_p[0] << ", " << r.K_p[1] << "]  (" << r.evaluations
                      << " evaluations)\n-> " << yaml.string() << "\n";
            return kOk;
          }};
}

}  // namespace visforce::cli
