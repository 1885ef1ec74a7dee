#pragma once
// `base:` in a scenario file: the scenario file it inherits from, loaded (with its own base, to any
// depth up to kMaxBaseDepth) and merged under the file's own keys (docs/scenario-format.md).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace visforce::scenario_io {

/// The most files a chain of bases may hold beyond the first: deeper is almost surely a mistake.
inline constexpr std::size_t kMaxBaseDepth = 16;

/// Where a tree came from, for resolving its `base` and naming it in messages.
struct BaseOrigin {
  std::string shown;                               ///< the file as the user named it, or "the scenario text"
  std::optional<std::filesystem::path> file;       ///< the file the tree was read from; nullopt for a text
  std::optional<std::filesystem::path> directory;  ///< a relative base is resolved here; nullopt: no base allowed
};

/// `root` with its chain of bases merged in, without `base`: maps merge key by key (the file's own
/// value wins), any other value replaces the base's, null removes the base's key, and `name` is
/// never inherited. `root` itself when it is not a map or names no base. Throws ScenarioError
/// naming the key `base`, its value and the rule.
YAML::Node resolve_bases(const YAML::Node& root, const BaseOrigin& origin);

/// `own` merged over `base`: the rule of resolve_bases for one value.
YAML::Node merge_over(const YAML::Node& base, const YAML::Node& own);

/// The tree `read` returns with its bases merged in and `overrides` ("KEY=VALUE", as --set) applied;
/// `has_base`: whether the tree named a base. Throws ScenarioError for text that is not YAML, a bad
/// base or override.
YAML::Node merged_tree(const std::function<YAML::Node()>& read, const BaseOrigin& origin,
                       const std::vector<std::string>& overrides, bool& has_base);
/// The file's text; throws ScenarioError naming it when it cannot be read.
std::string read_file_text(const std::string& path);
/// A file's origin: relative bases resolved against its folder.
BaseOrigin file_origin(const std::string& path);

/// The tree as YAML text that YAML::Load reads back to the same tree (a quoted scalar stays quoted).
std::string tree_to_yaml(const YAML::Node& root);

}  // namespace visforce::scenario_io
