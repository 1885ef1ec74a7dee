#pragma once
// Drives gnuplot: a figure is a script plus the data files it reads, kept in the subfolder gnuplot/
// of the figure's folder (so that a user can restyle it and run `gnuplot NAME.gp` there again),
// and the figure it draws one folder up.
#include <filesystem>
#include <string>
#include <vector>

#include "visforce/report/plot.hpp"

namespace visforce {

/// The subfolder of a figure folder that holds the scripts and their data files.
inline constexpr const char* kScriptFolder = "gnuplot";

/// "png", "svg" or "gif": the file extension of a format.
std::string extension(FigureFormat format);

/// The size and text of one figure, the same for every figure so that they look alike.
struct FigureStyle {
  int width = 1000;   ///< [px] of the PNG; the SVG has the same size
  int height = 650;   ///< [px]
  int font_size = 13; ///< [pt]
};

/// The common head of every script: picks the terminal from the variable `fmt` (png, svg or gif,
/// default `default_format`, so that `gnuplot NAME.gp` alone redraws the figure) and the output
/// file from `out` (default ../NAME.fmt, the figure folder), and defines the line styles 1..8 (a
/// colour-blind-safe palette) used by every figure.
std::string gnuplot_preamble(const std::string& name, const FigureStyle& style, const std::string& what,
                             FigureFormat default_format = FigureFormat::png);

/// A string as a double-quoted gnuplot literal, with enhanced-text control characters escaped, so
/// that run names such as paper_l2_gain_a print as they are.
std::string gnuplot_text(const std::string& text);

/// `text` with the enhanced-text control characters (_ ^ { } @ & ~ \\) escaped, to be embedded in a
/// gnuplot_label.
std::string enhanced_literal(const std::string& text);

/// A string as a double-quoted gnuplot literal in enhanced text: only quotes and backslashes are
/// escaped, so "ξ_1" prints ξ with a subscript 1.
std::string gnuplot_label(const std::string& text);

/// Writes `dir/gnuplot/NAME.gp` and renders it once per format with gnuplot started as a child
/// process (no shell) in `dir/gnuplot`: gnuplot draws to its standard output, which is written to
/// `dir/NAME.EXT` (a temporary name and a rename) only when gnuplot exits with status 0 and drew
/// something. Throws std::runtime_error with gnuplot's exit status otherwise, FileError naming the
/// figure when it cannot be written. Returns the figure files written.
std::vector<std::filesystem::path> render_figure(const std::filesystem::path& dir, const std::string& name,
                                                 const std::string& script,
                                                 const std::vector<FigureFormat>& formats);

}  // namespace visforce
