#include "io/overrides.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <sstream>
#include <vector>

namespace visforce::scenario_io {
namespace {

struct PathStep {
  std::string key;
  std::optional<std::size_t> index;
};

// One step of a key path: name or name[index], the name an identifier.
std::optional<PathStep> parse_step(const std::string& part) {
  const std::size_t bracket = part.find('[');
  PathStep p{part.substr(0, bracket), std::nullopt};
  const auto ident = [](unsigned char c) { return std::isalnum(c) || c == '_'; };
  if (p.key.empty() || std::isdigit(static_cast<unsigned char>(p.key[0])) ||
      !std::all_of(p.key.begin(), p.key.end(), ident)) {
    return std::nullopt;
  }
  if (bracket == std::string::npos) return p;
  const std::string index = part.substr(bracket + 1);
  if (index.size() < 2 || index.back() != ']' || index.size() > 10) return std::nullopt;
  const std::string number = index.substr(0, index.size() - 1);
  if (!std::all_of(number.begin(), number.end(), [](unsigned char c) { return std::isdigit(c); })) return std::nullopt;
  p.index = std::stoul(number);
  return p;
}

std::optional<std::vector<PathStep>> parse_path(const std::string& path) {
  std::vector<PathStep> steps;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    const auto p = parse_step(part);
    if (!p) return std::nullopt;
    steps.push_back(*p);
  }
  if (steps.empty() || path.back() == '.') return std::nullopt;
  return steps;
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& assignment, Problems& problems) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) {
    problems.push_back("--set " + assignment + ": must have the form KEY=VALUE");
    return;
  }
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const auto steps = parse_path(key);
  if (!steps) {
    problems.push_back("--set " + key + ": not a key path (e.g. controller.K_p or arm.masses[1])");
    return;
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    problems.push_back("--set " + key + " = " + text + ": not valid YAML (" + e.msg + ")");
    return;
  }
  // An empty (or null) value reads as "absent": it would silently remove the key or fall back to
  // its default.
  if (!value.IsDefined() || value.IsNull()) {
    problems.push_back("--set " + key + " = \"" + text + "\": empty value: must be given (--set cannot remove a key)");
    return;
  }
  YAML::Node cur = root;
  for (std::size_t i = 0; i < steps->size(); ++i) {
    const PathStep& st = (*steps)[i];
    const bool last = i + 1 == steps->size();
    if (!cur.IsMap() && !cur.IsNull()) {
      problems.push_back("--set " + key + ": " + st.key + " lies under a value, not a map");
      return;
    }
    if (st.index) {
      YAML::Node seq = cur[st.key];
      if (!seq.IsSequence() || *st.index >= seq.size()) {
        problems.push_back("--set " + key + ": " + st.key + " has no element " + std::to_string(*st.index) +
                           " to set");
        return;
      }
      if (last) {
        seq[*st.index] = value;
        return;
      }
      cur.reset(seq[*st.index]);
    } else {
      if (last) {
        cur[st.key] = value;
        return;
      }
      if (!cur[st.key].IsDefined() || cur[st.key].IsNull()) cur[st.key] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = cur[st.key];
      cur.reset(next);
    }
  }
}

}  // namespace visforce::scenario_io
