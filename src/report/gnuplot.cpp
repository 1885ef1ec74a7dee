#include "report/gnuplot.hpp"

#include <stdexcept>

#include "report/child_process.hpp"
#include "visforce/io/output.hpp"

namespace visforce {

std::string extension(FigureFormat f) {
  switch (f) {
    case FigureFormat::png: return "png";
    case FigureFormat::svg: return "svg";
    case FigureFormat::gif: return "gif";
  }
  return "png";
}

FigureFormat parse_figure_format(const std::string& name) {
  if (name == "png") return FigureFormat::png;
  if (name == "svg") return FigureFormat::svg;
  if (name == "gif") return FigureFormat::gif;
  throw std::invalid_argument("--format " + name + ": must be png or svg");
}

std::string enhanced_literal(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '_' || ch == '^' || ch == '{' || ch == '}' || ch == '@' || ch == '&' || ch == '~' || ch == '\\') {
      out += '\\';
    }
    out += ch;
  }
  return out;
}

std::string gnuplot_text(const std::string& text) { return gnuplot_label(enhanced_literal(text)); }

std::string gnuplot_label(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (ch == '\n') {
      out += "\\n";
      continue;
    }
    out += ch;
  }
  return out + "\"";
}

std::string gnuplot_preamble(const std::string& name, const FigureStyle& s, const std::string& what,
                             FigureFormat default_format) {
  const std::string size = std::to_string(s.width) + "," + std::to_string(s.height);
  const std::string font = "\"DejaVu Sans," + std::to_string(s.font_size) + "\"";
  std::string g;
  g += "# " + what + "\n";
  g += "# Written by visforce plot. Restyle freely and run it again in this folder (it draws ../" + name + ".*):\n";
  if (default_format == FigureFormat::gif) {  // an animation: every other terminal keeps one frame
    g += "#   gnuplot " + name + ".gp                  (GIF)\n";
  } else {
    g += "#   gnuplot " + name + ".gp                  (PNG)\n";
    g += "#   gnuplot -e \"fmt='svg'\" " + name + ".gp   (SVG)\n";
  }
  g += "if (!exists(\"fmt\")) fmt = \"" + extension(default_format) + "\"\n";
  g += "if (!exists(\"out\")) out = \"../" + name + ".\" . fmt\n";
  g += "set encoding utf8\n";
  g += "if (fmt eq \"svg\") {\n  set terminal svg size " + size + " dynamic enhanced font " + font +
       " linewidth 1.2 background rgb \"white\"\n";
  g += "} else { if (fmt eq \"gif\") {\n  set terminal gif animate delay 4 loop 0 optimize size " + size +
       " enhanced font " + font + "\n";
  g += "} else {\n  set terminal pngcairo size " + size + " enhanced font " + font +
       " linewidth 1.2 background rgb \"white\"\n} }\n";
  g += "set output out\n";
  // Okabe-Ito: distinguishable with every common colour-vision deficiency.
  g += "set style line 1 lc rgb \"#0072B2\" lw 2 dt 1\n";
  g += "set style line 2 lc rgb \"#D55E00\" lw 2 dt 1\n";
  g += "set style line 3 lc rgb \"#009E73\" lw 2 dt 1\n";
  g += "set style line 4 lc rgb \"#CC79A7\" lw 2 dt 1\n";
  g += "set style line 5 lc rgb \"#0072B2\" lw 2 dt (8,5)\n";
  g += "set style line 6 lc rgb \"#D55E00\" lw 2 dt (8,5)\n";
  g += "set style line 7 lc rgb \"#009E73\" lw 2 dt (8,5)\n";
  g += "set style line 8 lc rgb \"#CC79A7\" lw 2 dt (8,5)\n";
  g += "set style line 9 lc rgb \"#555555\" lw 1.5 dt (4,4)\n";
  g += "set grid lc rgb \"#d0d0d0\" lw 1 dt 1\n";
  g += "set key box opaque samplen 3 spacing 1.2\n";
  g += "set border lw 1\n";
  g += "set datafile commentschars \"#\"\n";
  return g;
}

std::vector<std::filesystem::path> render_figure(const std::filesystem::path& dir, const std::string& name,
                                                 const std::string& script,
                                                 const std::vector<FigureFormat>& formats) {
  const std::filesystem::path scripts = dir / kScriptFolder;
  write_file_atomically(scripts / (name + ".gp"), script);
  std::vector<std::filesystem::path> written;
  for (const FigureFormat f : formats) {
    const std::string ext = extension(f);
    // gnuplot draws to its standard output, read here and written as every other file is (a
    // temporary name and a rename): a full disk is then a FileError naming the figure, where
    // gnuplot itself would leave a cut file and exit 0. The figure's bytes are the same.
    std::string image;
    const std::string vars = "fmt='" + ext + "'; out='/dev/stdout'";
    const int status = run_child_process("gnuplot", {"-e", vars, name + ".gp"}, scripts, &image);
    if (status != 0 || image.empty()) {
      throw std::runtime_error("gnuplot failed on " + (scripts / (name + ".gp")).string() + " (exit status " +
                               std::to_string(status) + ")");
    }
    const std::filesystem::path figure = dir / (name + "." + ext);
    write_file_atomically(figure, image);
    written.push_back(figure);
  }
  return written;
}

}  // namespace visforce
