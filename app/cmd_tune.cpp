// `visforce tune`.
#include <array>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "visforce/sim/scenario.hpp"
#include "progress.hpp"
#include "visforce/core/number_text.hpp"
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

// The report lines' numbers: the library's printer, 6 significant digits.
std::string short_number(double v) { return format_short(v); }

std::string ms(const std::optional<Margin>& m) {
  if (!m) return "-";
  if (m->value) return format_short(*m->value * 1e3) + " ms";
  return "none (" + m->reason + ")";
}

// "[a, b, ...]" with the stream's default six digits, as the two-link arm's lines always were.
std::string entries(const Eigen::VectorXd& v) {
  std::ostringstream out;
  out << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out << (i ? ", " : "") << v[i];
  out << "]";
  return out.str();
}

}  // namespace

Command add_tune(CLI::App& app) {
  struct Options : ScenarioOptions {
    std::string loop = to_string(TargetVelocity::unknown);
    std::vector<std::string> bounds;
    std::string objective = "gamma";
    bool tune_K_Fc = false;
    double target_latency = TuneOptions{}.target_latency;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "tune", "choose K_xi and K_p that minimise the certified gamma over the region, or maximise the camera delay margin");
  o->add_to(cmd);
  cmd->get_option("--out")->description("output folder (default out/<scenario name>_tuned)");
  cmd->footer("Example: visforce tune scenarios/camera_30hz.yaml --bounds K_p=[0.1,10] --out out/tune\nExit status: 0 done; 2 bad input; 1 a file (docs/command-line.md)");
  cmd->add_option("--loop", o->loop, "known | unknown (default unknown, the implementable loop)");
  cmd->add_option("--bounds", o->bounds, "bounds on each gain, e.g. --bounds K_xi=[0.1,100] K_p=[0.1,100]")
      ->take_all();
  cmd->add_option("--objective", o->objective,
                  "gamma (default) | delay_margin: the sampled loop's camera delay margin, certified gamma <= analysis.gamma");
  cmd->add_flag("--tune-K_Fc", o->tune_K_Fc, "tune K_Fc too (bounds K_Fc=[lo,hi], default [0.001,10])");
  cmd->add_option("--target-latency", o->target_latency,
                  "delay_margin: the surrogate's first target latency [s] (default 0.1), raised while reached");
  return {cmd, [o] {
            const auto loop = parse_enum<TargetVelocity>(o->loop);
            if (!loop) throw BadInput("--loop = " + o->loop + ": must be one of " + enum_choices<TargetVelocity>());
            TuneOptions t;
            t.loop = *loop;
            if (o->objective != "gamma" && o->objective != "delay_margin") {
              throw BadInput("--objective = " + o->objective + ": must be one of gamma, delay_margin");
            }
            t.objective = o->objective == "gamma" ? TuneObjective::gamma : TuneObjective::delay_margin;
            t.tune_K_Fc = o->tune_K_Fc;
            t.target_latency = o->target_latency;
            for (const std::string& b : o->bounds) {
              const auto eq = b.find('=');
              const std::string key = b.substr(0, eq);
              std::array<double, 2> range{};
              if (eq == std::string::npos || (key != "K_xi" && key != "K_p" && key != "K_Fc") || !parse_bounds(b.substr(eq + 1), range)) {
                throw BadInput("--bounds " + b + ": must read K_xi=[lo,hi], K_p=[lo,hi] or K_Fc=[lo,hi]");
              }
              (key == "K_xi" ? t.K_xi_bounds : key == "K_p" ? t.K_p_bounds : t.K_Fc_bounds) = range;
            }
            const Scenario sc = load_scenario_file(o->file, o->sets);
            if (o->dumped(sc)) return kOk;
            const auto start = std::chrono::steady_clock::now();
            ProgressLine line("tune", "evaluations");
            if (line.shown()) t.progress = [&line](const WorkProgress& p) { line.update(p.done, p.total); };
            const TuneResult r = tune(sc, t);
            line.finish();
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const bool sampled = sc.sensing.has_value();
            const std::filesystem::path dir = o->output_dir(r.tuned.name);
            const nlohmann::ordered_json j = tune_json(sc, t, r);
            const std::filesystem::path yaml = dir / (r.tuned.name + ".yaml");
            std::filesystem::create_directories(dir);
            write_file_atomically(dir / "tune.json", j.dump(2) + "\n");
            write_file_atomically(yaml, scenario_to_yaml(r.tuned));
            if (sampled) write_file_atomically(dir / "tradeoff.csv", tradeoff_csv(r));
            auto g = [](const std::optional<double>& v) {
              return v ? format_short(*v) : std::string("none (not certifiable)");
            };
            std::cout << sc.name << ", " << o->loop << " loop, gamma over the region: " << g(r.gamma_before)
                      << " -> " << g(r.gamma_after) << "\n  K_xi = " << entries(r.K_xi)
                      << ", K_p = " << entries(r.K_p) << "  (" << r.evaluations
                      << " evaluations)\n";
            if (sampled || t.objective != TuneObjective::gamma) {
              std::cout << "  K_Fc = [" << r.K_Fc[0] << ", " << r.K_Fc[1] << "]"
                        << (t.tune_K_Fc ? "" : " (fixed)") << "\n  gamma is Theorem 2's certificate of the continuous loop"
                        << (sc.gamma && t.objective == TuneObjective::delay_margin
                                ? ", kept <= analysis.gamma = " + format_short(*sc.gamma)
                                : std::string())
                        << "\n  sampled loop at its rates and latency: rho " << (r.rho_before ? short_number(*r.rho_before) : "-")
                        << " -> " << (r.rho_after ? short_number(*r.rho_after) : "-")
                        << "\n  camera delay margin (exact): " << ms(r.margin_before) << " -> " << ms(r.margin_after) << "\n";
              if (!r.feasible) {
                std::cout << "  no gains within the bounds reached "
                          << (t.objective == TuneObjective::delay_margin ? "gamma <= analysis.gamma with " : "")
                          << "rho <= analysis.rho_max = " << short_number(r.rho_max)
                          << ": the gains above are the least infeasible found, not an answer\n";
              }
              if (sampled) {
                const bool gamma_objective = t.objective == TuneObjective::gamma;
                auto value = [&](const std::optional<double>& v) {
                  if (!v) return std::string("none");
                  return gamma_objective ? short_number(*v) : short_number(*v * 1e3) + " ms";
                };
                std::cout << "  candidates keep rho <= analysis.rho_max = " << short_number(r.rho_max) << "; "
                          << (gamma_objective ? "gamma" : "delay margin") << " without that margin "
                          << value(r.objective_unconstrained) << ", with it " << value(r.objective_after);
                if (r.objective_unconstrained && r.objective_after && *r.objective_unconstrained > 0) {
                  std::cout << " (x" << short_number(*r.objective_after / *r.objective_unconstrained) << ")";
                }
                std::cout << "\n";
              }
              if (r.continuous_optimum_cut) {
                std::cout << "  the "
                          << (t.objective == TuneObjective::gamma ? "continuous optimum" : "optimum with rho < 1")
                          << " (K_xi = " << entries(r.K_xi_continuous) << ", K_p = " << entries(r.K_p_continuous)
                          << ") was cut: its sampled loop has rho = " << r.rho_continuous << " > "
                          << short_number(r.rho_max) << "\n";
              }
              std::cout << "  " << seconds << " s\n";
              if (sampled) std::cout << "-> " << (dir / "tradeoff.csv").string() << "\n";
            }
            std::cout << "-> " << yaml.string() << "\n";
            return kOk;
          }};
}

}  // namespace visforce::cli
