// The report's section "Where the paper is loose, and what visforce does": the loose ends of
// docs/paper-notes.md, quoted.
#include "report/report_doc.hpp"

namespace visforce::report_detail {
namespace {

/// The section "Where the paper and the physics disagree, and other loose ends" of paper-notes.md,
/// verbatim (without its heading), or "" when the file or the section is missing.
std::string loose_ends(const std::filesystem::path& notes) {
  const std::string s = slurp(notes);
  const std::string heading = "## Where the paper and the physics disagree";
  const auto a = s.find(heading);
  if (a == std::string::npos) return "";
  const auto body = s.find('\n', a);
  auto b = s.find("\n## ", body);
  std::string text = s.substr(body + 1, b == std::string::npos ? std::string::npos : b - body - 1);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

void loose_ends_section(const std::filesystem::path& notes, std::vector<Block>& doc) {
  const std::string ends = loose_ends(notes);
  add_heading(doc, 2, "Where the paper is loose, and what visforce does");
  if (ends.empty()) {
    add_paragraph(doc, "(docs/paper-notes.md was not found; its list of loose ends is not repeated here.)");
    return;
  }
  add_paragraph(doc, "Quoted from `docs/paper-notes.md`:");
  doc.push_back({Block::markdown, 0, ends, {}, "", ""});
}

}  // namespace visforce::report_detail
