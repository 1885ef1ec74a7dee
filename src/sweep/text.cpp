#include "sweep/text.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace visforce::sweep_detail {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be read (no such file, or no permission)");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void append_field(std::string& out, std::string_view v) {
  const bool quote = v.find_first_of(",\"\n\r") != std::string_view::npos;
  if (!quote) {
    out.append(v);
    return;
  }
  out += '"';
  for (char c : v) {
    if (c == '"') {
      out += "\"\"";
    } else if (c == '\n' || c == '\r') {
      out += ' ';
    } else {
      out += c;
    }
  }
  out += '"';
}

std::string_view csv_field(std::string_view line, std::size_t k) {
  std::size_t field = 0, start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    const bool end = i == line.size() || line[i] == '\n';
    if (!end && line[i] == '"') quoted = !quoted;  // a doubled quote toggles twice
    if (end || (!quoted && line[i] == ',')) {
      if (field == k) return line.substr(start, i - start);
      if (end) break;
      ++field;
      start = i + 1;
    }
  }
  return {};
}

std::size_t csv_field_count(std::string_view line) {
  std::size_t fields = 1;
  bool quoted = false, field_start = true, closed = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c != '"') continue;
      if (i + 1 < line.size() && line[i + 1] == '"') {
        ++i;  // a doubled quote inside the field
      } else {
        quoted = false;
        closed = true;
      }
    } else if (c == ',') {
      ++fields;
      field_start = true;
      closed = false;
      continue;
    } else if (c == '"') {
      if (!field_start) return 0;
      quoted = true;
    } else if (closed) {
      return 0;  // text after a field's closing quote
    }
    field_start = false;
  }
  return quoted ? 0 : fields;
}

bool row_index(std::string_view line, std::size_t& index) {
  const auto comma = line.find(',');
  if (comma == std::string_view::npos || comma == 0) return false;
  const auto [p, ec] = std::from_chars(line.data(), line.data() + comma, index);
  return ec == std::errc() && p == line.data() + comma;
}

}  // namespace visforce::sweep_detail
