#pragma once
// The report as a list of blocks, rendered as Markdown and as HTML (src/report/report_render.cpp).
#include <string>
#include <vector>

namespace visforce::report_detail {

struct Block {
  enum Kind { heading, paragraph, table, figure, markdown } kind = paragraph;
  int level = 2;                              ///< heading
  std::string text;                           ///< heading, paragraph, markdown; figure: the caption
  std::vector<std::vector<std::string>> rows; ///< table: the header first
  std::string image, alternative;             ///< figure: the file shown and one linked (e.g. the SVG)
};

std::string render_markdown(const std::vector<Block>& blocks);
std::string render_html(const std::vector<Block>& blocks, const std::string& title);

}  // namespace visforce::report_detail
