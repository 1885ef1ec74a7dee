// The report as Markdown and HTML.
#include <sstream>

#include "report/report_doc.hpp"

namespace visforce::report_detail {
namespace {

std::string escape_html(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// Inline Markdown (**bold**, `code`) to HTML, after escaping.
std::string inline_html(const std::string& s) {
  const std::string e = escape_html(s);
  std::string out;
  bool bold = false, code = false;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!code && e.compare(i, 2, "**") == 0) {
      out += bold ? "</b>" : "<b>";
      bold = !bold;
      ++i;
    } else if (e[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      out += e[i];
    }
  }
  if (bold) out += "</b>";
  if (code) out += "</code>";
  return out;
}

}  // namespace

std::string render_markdown(const std::vector<Block>& blocks) {
  std::ostringstream os;
  for (const Block& b : blocks) {
    switch (b.kind) {
      case Block::heading: os << std::string(static_cast<std::size_t>(b.level), '#') << ' ' << b.text << "\n\n"; break;
      case Block::paragraph: os << b.text << "\n\n"; break;
      case Block::markdown: os << b.text << "\n\n"; break;
      case Block::list: {
        std::istringstream is(b.text);
        for (std::string line; std::getline(is, line);) os << "- " << line << '\n';
        os << '\n';
        break;
      }
      case Block::figure:
        os << "![" << b.text << "](" << b.image << ")\n\n*" << b.text << "*";
        if (!b.alternative.empty()) os << " ([" << b.alternative << "](" << b.alternative << "))";
        os << "\n\n";
        break;
      case Block::table:
        for (std::size_t r = 0; r < b.rows.size(); ++r) {
          os << '|';
          for (const std::string& c : b.rows[r]) os << ' ' << c << " |";
          os << '\n';
          if (r == 0) {
            os << '|';
            for (std::size_t c = 0; c < b.rows[0].size(); ++c) os << "---|";
            os << '\n';
          }
        }
        os << '\n';
        break;
    }
  }
  return os.str();
}

std::string render_html(const std::vector<Block>& blocks, const std::string& title) {
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << escape_html(title)
     << "</title>\n<style>\n"
        "body { font-family: 'DejaVu Sans', sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em; "
        "line-height: 1.45; color: #222; }\n"
        "table { border-collapse: collapse; margin: 1em 0; }\n"
        "th, td { border: 1px solid #bbb; padding: 0.3em 0.6em; text-align: left; vertical-align: top; }\n"
        "th { background: #f0f0f0; }\n"
        "figure { margin: 1.5em 0; }\nfigure img { max-width: 100%; border: 1px solid #ddd; }\n"
        "figcaption { font-style: italic; margin-top: 0.4em; }\ncode { background: #f4f4f4; padding: 0 0.2em; }\n"
        "</style>\n</head>\n<body>\n";
  for (const Block& b : blocks) {
    switch (b.kind) {
      case Block::heading:
        os << "<h" << b.level << ">" << inline_html(b.text) << "</h" << b.level << ">\n";
        break;
      case Block::paragraph: os << "<p>" << inline_html(b.text) << "</p>\n"; break;
      case Block::markdown: {
        // Numbered items and paragraphs of Markdown, as docs/paper-notes.md writes them.
        std::istringstream is(b.text);
        std::string line, item;
        os << "<div class=\"notes\">\n";
        auto flush = [&] {
          if (!item.empty()) os << "<p>" << inline_html(item) << "</p>\n";
          item.clear();
        };
        while (std::getline(is, line)) {
          if (line.empty()) {
            flush();
            continue;
          }
          const bool starts_item = !line.empty() && line[0] >= '0' && line[0] <= '9';
          if (starts_item) flush();
          if (!item.empty()) item += ' ';
          item += line.substr(line.find_first_not_of(' '));
        }
        flush();
        os << "</div>\n";
        break;
      }
      case Block::list: {
        std::istringstream is(b.text);
        os << "<ul>\n";
        for (std::string line; std::getline(is, line);) os << "<li>" << inline_html(line) << "</li>\n";
        os << "</ul>\n";
        break;
      }
      case Block::figure:
        os << "<figure>\n<img src=\"" << escape_html(b.image) << "\" alt=\"" << escape_html(b.text) << "\">\n<figcaption>"
           << inline_html(b.text);
        if (!b.alternative.empty()) {
          os << " (<a href=\"" << escape_html(b.alternative) << "\">" << escape_html(b.alternative) << "</a>)";
        }
        os << "</figcaption>\n</figure>\n";
        break;
      case Block::table:
        os << "<table>\n";
        for (std::size_t r = 0; r < b.rows.size(); ++r) {
          os << "<tr>";
          for (const std::string& c : b.rows[r]) os << (r ? "<td>" : "<th>") << inline_html(c) << (r ? "</td>" : "</th>");
          os << "</tr>\n";
        }
        os << "</table>\n";
        break;
    }
  }
  os << "</body>\n</html>\n";
  return os.str();
}

}  // namespace visforce::report_detail
