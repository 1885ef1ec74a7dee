// `visforce certify`.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "visforce/sim/scenario.hpp"
#include "progress.hpp"
#include "visforce/analysis/certify.hpp"
#include "visforce/analysis/gamma_map.hpp"
#include "visforce/analysis/worst_case.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/analysis/spatial_certify.hpp"
#include "visforce/chain/chain_certify.hpp"
#include "visforce/io/chain_output.hpp"
#include "visforce/io/spatial_output.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#endif

namespace visforce::cli {
namespace {

// A URDF arm's certificate (chain/chain_certify.hpp): the known and unknown loops along their runs and
// over a seeded sample of the joints' limits, the estimated loop's two-channel certificate at
// `gamma_w`, and the worst-case search.
int certify_urdf_arm(const Scenario& sc, const std::filesystem::path& dir, bool worst_case,
                     std::optional<double> gamma_w) {
#if VISFORCE_HAS_URDF
  ChainCertifyOptions co;
  co.gamma_w = gamma_w;
  ChainCertificate c = certify_chain(sc, co);
  if (worst_case) {
    ProgressLine line("certify: worst-case search", "probes");
    ProgressCallback progress;
    if (line.shown()) progress = [&line](const WorkProgress& p) { line.update(p.done, p.total); };
    c.known.worst_case = worst_case_search(sc, TargetVelocity::known, sc.worst_case, progress);
    c.unknown.worst_case = worst_case_search(sc, TargetVelocity::unknown, sc.worst_case, progress);
    line.finish();
  }
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "certificate.json", chain_certificate_json(c).dump(2) + "\n");
  const bool holds = chain_certificate_holds(c);
  std::cout << chain_certificate_table(c) << (holds ? "certificate holds" : "certificate does NOT hold")
            << " (known loop on the URDF arm: K > 0, P(gamma) >= 0 along the run and over " << c.region_samples
            << " sampled configurations of analysis.region.joints)\n"
            << "-> " << (dir / "certificate.json").string() << "\n";
  return holds ? kOk : kDoesNotHold;
#else
  (void)dir;
  (void)worst_case;
  (void)gamma_w;
  require_closed_form_arm(sc, "visforce certify");
  return kBadInput;
#endif
}

#if VISFORCE_HAS_URDF
// A three-dimensional scenario's certificate (analysis/spatial_certify.hpp). It has no worst-case
// search and no estimated loop: --gamma-w is refused, --no-worst-case changes nothing.
int certify_spatial_scenario(const ScenarioOptions& o, std::optional<double> gamma_w) {
  const SpatialScenario sc = load_spatial_scenario_file(o.file, o.sets);
  if (o.dumped(sc)) return kOk;
  if (gamma_w) throw BadInput("--gamma-w: a three-dimensional scenario has no estimated loop to certify");
  const std::filesystem::path dir = o.output_dir(sc.name);
  const SpatialCertificate c = certify_spatial(sc);
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "certificate.json", spatial_certificate_json(c).dump(2) + "\n");
  const bool holds = c.holds();
  std::cout << spatial_certificate_table(c) << (holds ? "certificate holds" : "certificate does NOT hold")
            << " (known loop in three dimensions: Lemma 1 along the run, P(gamma) >= 0 along it and wherever "
            << c.search.starts << " seeded searches of the joint box looked)\n"
            << "-> " << (dir / "certificate.json").string() << "\n";
  return holds ? kOk : kDoesNotHold;
}
#endif

}  // namespace

Command add_certify(CLI::App& app) {
  struct Options : ScenarioOptions {
    bool no_worst_case = false;
    std::optional<double> gamma_w;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "certify", "certify Theorems 1 and 2 for the known and unknown loops and the estimated loop's two-channel "
                 "inequality, write certificate.json");
  o->add_to(cmd);
  cmd->footer("Example: visforce certify scenarios/paper_l2_gain_a.yaml --out out/cert\nExit status: 0 the certificate holds; 4 it does not (certificate.json written); 2 bad input; 1 a file (docs/command-line.md)");
  cmd->add_flag("--no-worst-case", o->no_worst_case, "skip the worst-case search");
  cmd->add_option("--gamma-w", o->gamma_w,
                  "the estimated loop's gamma_w, > 0 (default 1.01 x the known loop's gamma_min over the region)");
  return {cmd, [o] {
            if (o->gamma_w && !(std::isfinite(*o->gamma_w) && *o->gamma_w > 0)) {
              std::ostringstream v;
              v << *o->gamma_w;
              throw BadInput("--gamma-w = " + v.str() + ": must be finite and > 0");
            }
#if VISFORCE_HAS_URDF
            if (names_spatial_task(o->file)) return certify_spatial_scenario(*o, o->gamma_w);
#endif
            const Scenario sc = load_scenario_file(o->file, o->sets);
            if (o->dumped(sc)) return kOk;
            const std::filesystem::path dir = o->output_dir(sc.name);
            if (sc.urdf_arm) return certify_urdf_arm(sc, dir, !o->no_worst_case, o->gamma_w);
            CertifyOptions co;
            co.worst_case = !o->no_worst_case;
            co.gamma_w = o->gamma_w;
            ProgressLine line("certify: worst-case search", "probes");
            if (line.shown()) co.progress = [&line](const WorkProgress& p) { line.update(p.done, p.total); };
            const Certificate c = certify(sc, co);
            line.finish();
            std::filesystem::create_directories(dir);
            write_file_atomically(dir / "certificate.json", certificate_json(c).dump(2) + "\n");
            // γ_min(q) over the region, for each loop
            write_file_atomically(dir / "gamma_map_known.csv", gamma_map_csv(sc, TargetVelocity::known));
            write_file_atomically(dir / "gamma_map_unknown.csv", gamma_map_csv(sc, TargetVelocity::unknown));
            const bool holds = certificate_holds(c);
            std::cout << certificate_table(c)
                      << (holds ? "certificate holds" : "certificate does NOT hold")
                      << " (known loop (21): K > 0, P(gamma) >= 0 along the run and over the region)\n"
                      << "-> " << (dir / "certificate.json").string() << "\n";
            return holds ? kOk : kDoesNotHold;
          }};
}

}  // namespace visforce::cli
