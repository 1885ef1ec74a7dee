// `base:` in a scenario file: the chain of bases read and merged before anything is validated, so
// that every message, the overrides and the dump see the resolved scenario.
#include "io/scenario_base.hpp"

#include <fstream>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include "io/section.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce::scenario_io {
namespace {

namespace fs = std::filesystem;

// One file of a chain of bases: as shown in messages, and as compared to find a cycle.
struct Link {
  std::string shown;
  fs::path identity;  // empty for a text, which no base can name
};

fs::path identity_of(const fs::path& file) {
  std::error_code ec;
  fs::path id = fs::weakly_canonical(file, ec);
  if (ec) id = fs::absolute(file, ec).lexically_normal();
  return id;
}

std::string chain_text(const std::vector<Link>& chain, const std::string& last) {
  std::string out;
  for (const auto& l : chain) out += l.shown + " -> ";
  return out + last;
}

// "base = VALUE (in FILE, the base of PARENT, ...)": the key, its value and the file that says it.
std::string head(const YAML::Node& value, const std::vector<Link>& chain) {
  std::string out = "base = " + show(value) + " (in " + chain.back().shown;
  for (std::size_t i = chain.size() - 1; i-- > 0;) out += ", the base of " + chain[i].shown;
  return out + ")";
}

[[noreturn]] void refuse(const std::string& message) { throw ScenarioError({message}); }

// The map without the entries of `key`.
YAML::Node without(const YAML::Node& map, const std::string& key) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : map) {
    if (!(kv.first.IsScalar() && kv.first.Scalar() == key)) out.force_insert(kv.first, kv.second);
  }
  return out;
}

YAML::Node read_base(const fs::path& file, const std::string& at) {
  std::error_code ec;
  std::ifstream in(file, std::ios::binary);
  if (!in || fs::is_directory(file, ec)) {
    refuse(at + ": " + file.string() + " cannot be read (no such file, or no permission)");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node tree;
  try {
    tree = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    refuse(at + ": " + file.string() + " is not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) +
           ")");
  }
  if (!tree.IsDefined() || tree.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!tree.IsMap()) refuse(at + ": " + file.string() + " = " + show(tree) + ": must be a scenario, a map of keys");
  return tree;
}

YAML::Node resolve(const YAML::Node& root, const std::optional<fs::path>& directory, std::vector<Link>& chain) {
  if (!root.IsMap()) return root;
  std::size_t given = 0;
  for (const auto& kv : root) given += kv.first.IsScalar() && kv.first.Scalar() == "base";
  if (given == 0) return root;
  const YAML::Node value = root["base"];
  const std::string at = head(value, chain);
  if (given > 1) refuse(at + ": given more than once (each key may appear only once)");
  // Null is "not given", as for every key of the format.
  if (value.IsNull()) return without(root, "base");
  if (!value.IsScalar() || value.Scalar().empty()) {
    refuse(at + ": must be a string, the path of the scenario file to inherit from (relative to the folder of "
                "the file that names it, or absolute)");
  }
  if (!directory) {
    refuse(at + ": a scenario given as text has no folder to resolve a base against; load it from a file");
  }
  if (chain.size() > kMaxBaseDepth) {
    refuse(at + ": more than " + std::to_string(kMaxBaseDepth) + " bases deep (" + chain_text(chain, "...") +
           "); a chain of bases may hold at most " + std::to_string(kMaxBaseDepth) + " files beyond the first");
  }
  fs::path file = value.Scalar();
  if (file.is_relative()) file = *directory / file;
  file = file.lexically_normal();
  const Link link{file.string(), identity_of(file)};
  for (const auto& l : chain) {
    if (l.identity == link.identity) {
      refuse(at + ": a cycle of bases: " + chain_text(chain, link.shown) + " (a scenario cannot inherit from itself)");
    }
  }
  const YAML::Node tree = read_base(file, at);
  chain.push_back(link);
  const YAML::Node inherited = resolve(tree, file.parent_path(), chain);
  chain.pop_back();
  // Each file names its own output folder: a name inherited would write over the base's outputs.
  return merge_over(without(inherited, "name"), without(root, "base"));
}

void emit(YAML::Emitter& e, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      e << YAML::BeginMap;
      for (const auto& kv : n) {
        e << YAML::Key;
        emit(e, kv.first);
        e << YAML::Value;
        emit(e, kv.second);
      }
      e << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      e << YAML::BeginSeq;
      for (const auto& v : n) emit(e, v);
      e << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      // A quoted scalar is a string even when it reads as a number: the readers tell the two apart.
      if (n.Tag() == "!") {
        e << YAML::DoubleQuoted << n.Scalar();
      } else {
        if (!n.Tag().empty() && n.Tag() != "?") e << YAML::VerbatimTag(n.Tag());
        e << n.Scalar();
      }
      break;
    default:
      e << YAML::Null;
  }
}

}  // namespace

YAML::Node merge_over(const YAML::Node& base, const YAML::Node& own) {
  if (!base.IsMap() || !own.IsMap()) return own;
  YAML::Node out(YAML::NodeType::Map);
  std::set<std::string> seen, merged;
  // The base's keys in its order, each with the file's own value when it has one; then the keys
  // only the file has. A key given twice stays twice, for the reader to report.
  for (const auto& kv : base) {
    if (kv.first.IsScalar() && seen.insert(kv.first.Scalar()).second) {
      const YAML::Node mine = own[kv.first.Scalar()];
      if (mine.IsDefined()) {
        merged.insert(kv.first.Scalar());
        if (!mine.IsNull()) out.force_insert(kv.first, merge_over(kv.second, mine));
        continue;
      }
    }
    out.force_insert(kv.first, kv.second);
  }
  for (const auto& kv : own) {
    if (kv.first.IsScalar() && merged.erase(kv.first.Scalar())) continue;
    out.force_insert(kv.first, kv.second);
  }
  return out;
}

YAML::Node resolve_bases(const YAML::Node& root, const BaseOrigin& origin) {
  std::vector<Link> chain{{origin.shown, origin.file ? identity_of(*origin.file) : fs::path()}};
  return resolve(root, origin.directory, chain);
}

std::string tree_to_yaml(const YAML::Node& root) {
  YAML::Emitter e;
  emit(e, root);
  return std::string(e.c_str()) + "\n";
}

}  // namespace visforce::scenario_io
