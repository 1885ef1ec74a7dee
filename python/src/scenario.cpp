// visforce.Scenario: a validated scenario, loaded with the command line's reader and its rules.
#include <filesystem>
#include <sstream>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce::python {
namespace {

// The value at a key path such as "wall.stiffness", "arm.masses[1]" or "controller.K_p[0]" of the
// resolved scenario's tree; KeyError naming the first step that is not there, and what is.
nlohmann::ordered_json at_key(const Scenario& sc, const std::string& key) {
  nlohmann::ordered_json node = scenario_to_json(sc);
  std::string path;
  std::stringstream steps(key);
  std::string step;
  auto fail = [&](const std::string& what) {
    std::string known;
    if (node.is_object()) {
      for (const auto& [k, v] : node.items()) known += (known.empty() ? "" : ", ") + k;
    }
    throw py::key_error(key + ": " + what + (known.empty() ? "" : " (known at " + (path.empty() ? "the top" : path) + ": " + known + ")"));
  };
  while (std::getline(steps, step, '.')) {
    std::string name = step;
    std::vector<long> indices;
    const auto open = step.find('[');
    if (open != std::string::npos) {
      name = step.substr(0, open);
      std::string rest = step.substr(open);
      while (!rest.empty()) {
        const auto close = rest.find(']');
        if (rest[0] != '[' || close == std::string::npos) fail("'" + step + "' is not NAME or NAME[INDEX]");
        try {
          std::size_t used = 0;
          const std::string digits = rest.substr(1, close - 1);
          indices.push_back(std::stol(digits, &used));
          if (used != digits.size()) throw std::invalid_argument(digits);
        } catch (const std::exception&) {
          fail("'" + step + "': the index must be an integer");
        }
        rest = rest.substr(close + 1);
      }
    }
    if (!node.is_object() || !node.contains(name)) fail("no key '" + name + "'");
    node = nlohmann::ordered_json(node[name]);
    path += (path.empty() ? "" : ".") + name;
    for (const long i : indices) {
      if (!node.is_array() || i < 0 || static_cast<std::size_t>(i) >= node.size()) {
        fail("index " + std::to_string(i) + " outside " + path + " (" + std::to_string(node.is_array() ? node.size() : 0) + " elements)");
      }
      node = nlohmann::ordered_json(node[static_cast<std::size_t>(i)]);
      // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::to_string(i).
      path += '[';
      path += std::to_string(i);
      path += ']';
    }
  }
  return node;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", R"doc(
A closed-loop experiment: the plant, the controller, the initial state, how to simulate and what to
certify, validated exactly as `visforce run` validates a scenario file (docs/scenario-format.md).

Immutable: with_overrides() returns a new scenario. Build one with Scenario.load(path) or
Scenario.from_yaml(text); a bad key or value raises ScenarioError listing every problem.
)doc")
      .def_static(
          "load",
          [](const std::filesystem::path& path, const py::object& overrides) {
            return load_scenario_file(path.string(), override_strings(overrides));
          },
          py::arg("path"), py::arg("overrides") = py::none(),
          R"doc(Reads the scenario file at `path` (str or os.PathLike) and applies `overrides` before validation.

overrides: {key: value}, e.g. {"controller.K_p": [5, 2.5], "simulation.plant": "mujoco"}, with keys
as for `visforce run --set` (arm.masses[1] sets one element); a str value is YAML text, anything
else is written as YAML (floats exactly, nan as .nan). A list of "KEY=VALUE" strings is taken too.
Raises ScenarioError (a ValueError) naming every bad key and value.)doc")
      .def_static(
          "from_yaml",
          [](const std::string& text, const py::object& overrides) {
            // A relative base is relative to the current directory, as every relative path in Python.
            return load_scenario_text(text, override_strings(overrides), std::filesystem::current_path());
          },
          py::arg("text"), py::arg("overrides") = py::none(),
          "A scenario from YAML text, with optional overrides as for load(); a `base:` in it is relative to the "
          "current directory (or absolute). Raises ScenarioError.")
      .def("to_yaml", &scenario_to_yaml,
           "The resolved scenario (every default filled in) as YAML that from_yaml() reads back to the same scenario.")
      .def(
          "to_dict", [](const Scenario& sc) { return to_python(scenario_to_json(sc)); },
          "The resolved scenario as a dict, in the order of the file format.")
      .def(
          "with_overrides",
          [](const Scenario& sc, const py::object& overrides) {
            return load_scenario_text(scenario_to_yaml(sc), override_strings(overrides));
          },
          py::arg("overrides"), "A new scenario: this one with `overrides` applied (as for load()) and validated again.")
      .def(
          "__getitem__", [](const Scenario& sc, const std::string& key) { return to_python(at_key(sc, key)); },
          py::arg("key"),
          "The resolved value at a key path, e.g. sc[\"wall.stiffness\"] or sc[\"arm.masses[1]\"]; KeyError when absent.")
      .def(
          "__contains__",
          [](const Scenario& sc, const std::string& key) {
            try {
              (void)at_key(sc, key);
              return true;
            } catch (const py::key_error&) {
              return false;
            }
          },
          py::arg("key"))
      .def_property_readonly(
          "name", [](const Scenario& sc) { return sc.name; }, "The scenario's name (the default output folder's).")
      .def(
          "__eq__",
          [](const Scenario& a, const py::object& b) {
            return py::isinstance<Scenario>(b) && scenario_to_yaml(a) == scenario_to_yaml(b.cast<const Scenario&>());
          },
          py::arg("other"), "Equal when both resolve to the same YAML.")
      .def("__hash__", [](const Scenario& sc) { return py::hash(py::str(scenario_to_yaml(sc))); })
      .def("__repr__", [](const Scenario& sc) { return "<visforce.Scenario '" + sc.name + "'>"; })
      .def(py::pickle([](const Scenario& sc) { return scenario_to_yaml(sc); },
                      [](const std::string& text) { return load_scenario_text(text); }));
}

}  // namespace visforce::python
