// scenario_schema(): every key the validator knows, with what its reader records of it, found by
// running the validator; and the schema as JSON and Markdown.
#include "visforce/io/scenario_schema.hpp"

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/section.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace {

// The child `name` of `node`; "key[]" is the first item of the list at key (made a list of one map
// when it is not a list).
YAML::Node child(YAML::Node node, const std::string& name) {
  if (name.size() < 2 || name.compare(name.size() - 2, 2, "[]") != 0) return node[name];
  YAML::Node list = node[name.substr(0, name.size() - 2)];
  if (!list.IsSequence() || list.size() == 0) {
    list = YAML::Node(YAML::NodeType::Sequence);
    list.push_back(YAML::Node(YAML::NodeType::Map));
  }
  return list[0];
}

// The node at the dotted `path` of `root`, made (with its parents) when absent.
YAML::Node node_at(YAML::Node root, const std::string& path) {
  YAML::Node node = root;
  std::string::size_type start = 0;
  for (std::string::size_type dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1) {
    node.reset(child(node, path.substr(start, dot - start)));
  }
  return child(node, path.substr(start));
}

void read(const YAML::Node& tree) {
  try {
    load_scenario_text(YAML::Dump(tree));
  } catch (const std::exception&) {
    // The problems an empty map causes (not a number, a required key missing) are what they are:
    // only the records are kept.
  }
}

std::vector<std::string> choices_of(const SchemaEntry& e) {
  std::vector<std::string> out;
  const std::string head = "one of ";
  if (e.type.rfind(head, 0) != 0) return out;
  const std::string list = e.type.substr(head.size());
  std::string::size_type start = 0;
  for (std::string::size_type bar; (bar = list.find(" | ", start)) != std::string::npos; start = bar + 3) {
    out.push_back(list.substr(start, bar - start));
  }
  out.push_back(list.substr(start));
  return out;
}

std::size_t size_of(const std::vector<SchemaEntry>& records) {
  std::size_t n = records.size();
  for (const SchemaEntry& e : records) n += e.rules.size() + (e.type.empty() ? 0 : 1);
  return n;
}

// The tree order: each key after its section, siblings in their section's order (the order a
// section declares its keys in, which is the order they were first recorded in).
void sort_as_tree(std::vector<SchemaEntry>& records) {
  std::vector<std::string> discovered;
  for (const SchemaEntry& e : records) discovered.push_back(e.path);
  const auto rank = [&](const std::string& path) {
    std::vector<std::ptrdiff_t> out;
    for (std::string::size_type dot = path.find('.');; dot = path.find('.', dot + 1)) {
      const std::string prefix = path.substr(0, dot);
      out.push_back(std::find(discovered.begin(), discovered.end(), prefix) - discovered.begin());
      if (dot == std::string::npos) break;
    }
    return out;
  };
  std::stable_sort(records.begin(), records.end(),
                   [&](const SchemaEntry& a, const SchemaEntry& b) { return rank(a.path) < rank(b.path); });
}

std::string parent_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

// A table cell: '|' ends a cell and '<' may open HTML, so both are escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '|') out += "\\|";
    else if (ch == '<') out += "&lt;";
    else out += ch;
  }
  return out;
}

}  // namespace

// A section's keys are known only once the reader has been given the section, so the skeleton grows
// to a fixed point: every key recorded so far is set to an empty map and the file read again; a key
// that is a section then records its own keys. Keys read under one value of a choice alone (a line
// target's velocity, the rendered camera's rules) are met by reading the skeleton once more with each
// value of each choice.
std::vector<SchemaEntry> scenario_schema() {
  std::vector<SchemaEntry> records;
  YAML::Node skeleton(YAML::NodeType::Map);
  std::vector<std::string> in_skeleton;
  for (std::size_t before = 0, after = 1; before != after;) {
    before = size_of(records);
    {
      scenario_io::SchemaRecorder recorder(records);
      read(skeleton);
      const std::vector<SchemaEntry> known = records;
      for (const SchemaEntry& e : known) {
        for (const std::string& value : choices_of(e)) {
          YAML::Node variant = YAML::Clone(skeleton);
          node_at(variant, e.path) = value;
          read(variant);
        }
      }
    }
    for (const SchemaEntry& e : records) {
      if (std::find(in_skeleton.begin(), in_skeleton.end(), e.path) != in_skeleton.end()) continue;
      in_skeleton.push_back(e.path);
      YAML::Node value(YAML::NodeType::Map);
      // A list of sections ("key[]" holds its items' keys) is a list of one empty map.
      if (e.type == scenario_io::kListOfSections) {
        value = YAML::Node(YAML::NodeType::Sequence);
        value.push_back(YAML::Node(YAML::NodeType::Map));
      }
      node_at(skeleton, e.path) = value;
    }
    after = size_of(records);
  }
  sort_as_tree(records);
  return records;
}

std::vector<std::string> scenario_keys() {
  std::vector<std::string> keys;
  for (const SchemaEntry& e : scenario_schema()) keys.push_back(e.path);
  return keys;
}

nlohmann::ordered_json schema_to_json(const std::vector<SchemaEntry>& schema) {
  nlohmann::ordered_json keys = nlohmann::ordered_json::array();
  for (const SchemaEntry& e : schema) {
    keys.push_back({{"path", e.path},
                    {"type", e.type},
                    {"unit", e.unit.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(e.unit)},
                    {"default", e.default_text},
                    {"default_value", e.default_value},
                    {"rules", e.rules},
                    {"description", e.description}});
  }
  return {{"keys", keys}};
}

std::string schema_to_markdown(const std::vector<SchemaEntry>& schema) {
  std::vector<std::string> sections{""};
  for (const SchemaEntry& e : schema) {
    if (e.type == "section") sections.push_back(e.path);
  }
  std::string out;
  for (const std::string& section : sections) {
    out += section.empty() ? "### The top level\n\n" : "### `" + section + "`\n\n";
    out += "| key | type | unit | default | rules | description |\n|---|---|---|---|---|---|\n";
    for (const SchemaEntry& e : schema) {
      if (parent_of(e.path) != section) continue;
      std::string rules;
      for (const std::string& r : e.rules) rules += (rules.empty() ? "" : "; ") + r;
      const std::string name = section.empty() ? e.path : e.path.substr(section.size() + 1);
      // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "`" + std::string.
      std::string shown_default = cell(e.default_text);
      if (!e.default_value.is_null()) {
        shown_default.insert(0, 1, '`');
        shown_default += '`';
      }
      out += "| `" + name + "` | " + cell(e.type) + " | " + cell(e.unit) + " | " + shown_default + " | " +
             cell(rules) + " | " + cell(e.description) + " |\n";
    }
    out += "\n";
  }
  return out;
}

}  // namespace visforce
