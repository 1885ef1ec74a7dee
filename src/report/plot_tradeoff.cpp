// tradeoff: a tune folder's certified γ (Theorem 2, the continuous loop) against the sampled loop's
// exact camera delay margin, over the points of tradeoff.csv, with the frontier joined.
#include <algorithm>
#include <optional>
#include <stdexcept>

#include "report/plot_detail.hpp"

namespace visforce {

bool is_tune_folder(const std::filesystem::path& dir) { return std::filesystem::exists(dir / "tradeoff.csv"); }

TuneData load_tune(const std::filesystem::path& dir) {
  for (const char* f : {"tune.json", "tradeoff.csv"}) {
    if (!std::filesystem::exists(dir / f)) {
      throw std::invalid_argument(dir.string() + ": no " + f + " (is it a folder written by visforce tune with sensing?)");
    }
  }
  TuneData t;
  t.dir = dir;
  t.folder = std::filesystem::absolute(dir).lexically_normal().filename().string();
  if (t.folder.empty()) t.folder = std::filesystem::absolute(dir).lexically_normal().parent_path().filename().string();
  t.tune = read_json(dir / "tune.json");
  t.tradeoff = read_csv(dir / "tradeoff.csv");
  return t;
}

namespace plot_detail {
namespace {

std::optional<double> number(const nlohmann::json& j, const char* a, const char* b) {
  if (!j.contains(a) || !j[a].contains(b) || !j[a][b].is_number()) return std::nullopt;
  return j[a][b].get<double>();
}

}  // namespace

void plot_tradeoff(const std::vector<TuneData>& tunes, const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  std::string plot;
  std::optional<double> bound;
  int colour = 1;
  for (const TuneData& t : tunes) {
    const CsvTable& c = t.tradeoff;
    const std::string file = (t.dir / "tradeoff.csv").string();
    for (const char* key : {"gamma", "delay_margin", "frontier"}) {
      if (std::find(c.header.begin(), c.header.end(), key) == c.header.end()) {
        throw std::invalid_argument("tradeoff: " + file + " has no column " + key);
      }
    }
    const std::size_t cg = c.column("gamma"), cm = c.column("delay_margin"), cf = c.column("frontier");
    std::string all = "# delay_margin_ms gamma: the points of " + t.folder + "/tradeoff.csv with a margin\n";
    std::string front = "# delay_margin_ms gamma: the frontier (no point with a lower gamma has a longer margin)\n";
    std::size_t without = 0;
    for (std::size_t k = 0; k < c.rows(); ++k) {
      const auto g = c.number(k, cg), m = c.number(k, cm);
      if (!g || !m) {
        ++without;
        continue;
      }
      const std::string row = format_exact(1000 * *m) + " " + format_exact(*g) + "\n";
      all += row;
      if (c.text[k][cf] == "1") front += row;
    }
    const std::string base = "tradeoff__" + safe_file_name(t.folder);
    const std::string fa = write_data(o.out_dir, base + ".dat", all, w);
    const std::string ff = write_data(o.out_dir, base + "__frontier.dat", front, w);
    std::string marks = "# delay_margin_ms gamma: the given gains, then the tuned\n";
    for (const char* which : {"before", "after"}) {
      const auto g = number(t.tune, which, "gamma_region"), m = number(t.tune, which, "camera_delay_margin");
      marks += g && m ? format_exact(1000 * *m) + " " + format_exact(*g) + "\n" : "\n";
    }
    const std::string fm = write_data(o.out_dir, base + "__given_tuned.dat", marks, w);
    if (t.tune.contains("gamma_bound") && t.tune["gamma_bound"].is_number()) bound = t.tune["gamma_bound"].get<double>();
    const std::string ls = std::to_string(colour);
    const std::string name = enhanced_literal(t.folder);
    std::string points = name + ": evaluated points";
    if (without) points += " (" + std::to_string(without) + " without a margin left out)";
    plot += (plot.empty() ? "plot " : ", \\\n     ") + std::string("\"") + fa + "\" using 1:2 with points ls " + ls +
            " pt 6 ps 0.9 title " + gnuplot_label(points);
    plot += ", \\\n     \"" + ff + "\" using 1:2 with linespoints ls " + ls + " lw 2 pt 7 ps 1.2 title " +
            gnuplot_label(name + ": frontier");
    plot += ", \\\n     \"" + fm + "\" every ::0::0 using 1:2 with points lc rgb \"black\" pt 4 ps 2 lw 2 title " +
            gnuplot_label(name + ": given gains");
    plot += ", \\\n     \"" + fm + "\" every ::1::1 using 1:2 with points lc rgb \"black\" pt 3 ps 2.5 lw 2 title " +
            gnuplot_label(name + ": tuned gains");
    colour = colour % 8 + 1;
  }
  if (bound) {
    plot += ", \\\n     " + format_exact(*bound) + " with lines lc rgb \"#888888\" dt 2 lw 2 title " +
            gnuplot_label("analysis.gamma = " + format_short(*bound, 4) + " (the bound of the search)");
  }
  std::string g = gnuplot_preamble("tradeoff", FigureStyle{1000, 820, 13},
                                   "Certified γ of the continuous loop against the sampled loop's camera delay margin");
  g += "set xlabel \"camera delay margin at the scenario's rates, exact [ms]\"\n";
  // Log scale: given gains far outside the bound (Gain A's implementable loop certifies 336) stay
  // on the figure without flattening the frontier near the bound.
  g += "set ylabel \"certified γ over the region (Theorem 2, continuous loop; log scale)\"\nset logscale y\n";
  g += "set title \"Tuned gains: a longer delay margin against a higher certified γ\"\n";
  g += "set key outside bottom center vertical maxrows 5 Left reverse font \",10\"\nset bmargin 12\n";
  g += plot + "\n";
  render(o.out_dir, "tradeoff", g, o.formats, w);
}

}  // namespace plot_detail
}  // namespace visforce
