#pragma once
// Drives gnuplot: a figure is a script kept next to its output (so a user can restyle it and run
// `gnuplot NAME.gp` again) plus the data files the script reads, all in one folder.
#include <filesystem>
#include <string>
#include <vector>

namespace visforce {

/// An output format of a figure: the gnuplot terminal behind it and the file's extension.
enum class FigureFormat { png, svg, gif };
std::string extension(FigureFormat format);
/// "png", "svg" or "gif"; throws std::invalid_argument naming the value otherwise.
FigureFormat parse_figure_format(const std::string& name);

/// The size and text of one figure, the same for every figure so that they look alike.
struct FigureStyle {
  int width = 1000;   ///< [px] of the PNG; the SVG has the same size
  int height = 650;   ///< [px]
  int font_size = 13; ///< [pt]
};

/// The common head of every script: picks the terminal from the variable `fmt` (png, svg or gif,
/// default png) and the output file from `out` (default NAME.fmt), and defines the line styles
/// 1..8 (a colour-blind-safe palette) used by every figure.
std::string gnuplot_preamble(const std::string& name, const FigureStyle& style, const std::string& what);

/// A string as a double-quoted gnuplot literal, with enhanced-text control characters escaped, so
/// that run names such as paper_l2_gain_a print as they are.
std::string gnuplot_text(const std::string& text);

/// `text` with the enhanced-text control characters (_ ^ { } @ & ~ \\) escaped, to be embedded in a
/// gnuplot_label.
std::string enhanced_literal(const std::string& text);

/// A string as a double-quoted gnuplot literal in enhanced text: only quotes and backslashes are
/// escaped, so "ξ_1" prints ξ with a subscript 1.
std::string gnuplot_label(const std::string& text);

/// A file name made only of letters, digits, '_', '-' and '.', for data files named after runs.
std::string safe_file_name(const std::string& text);

/// Writes `dir/NAME.gp` and renders it once per format with gnuplot started as a child process
/// (no shell) in `dir`: gnuplot writes to a temporary name, which is renamed to NAME.EXT only when
/// gnuplot exits with status 0 and the file is not empty. Throws std::runtime_error with gnuplot's
/// exit status otherwise. Returns the files written.
std::vector<std::filesystem::path> render_figure(const std::filesystem::path& dir, const std::string& name,
                                                 const std::string& script,
                                                 const std::vector<FigureFormat>& formats);

/// Runs `program` with `args` in the folder `cwd` and waits for it; returns its exit status
/// (128 + signal if it was killed). Throws if it cannot be started.
int run_child_process(const std::string& program, const std::vector<std::string>& args,
                      const std::filesystem::path& cwd);

}  // namespace visforce
